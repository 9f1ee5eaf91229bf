// SPDX-License-Identifier: MIT
// The scene advisor on the paper's two cases (Alvarez & Franklin 2020, Sec. III).
#include <catch2/catch.hpp>

#include "lesdem/stepper/scene_advisor.hpp"

TEST_CASE("scene advisor reproduces the paper's dimensionless groups", "[coupling][advisor]") {
  lesdem::SceneDescription sc;  // defaults are the paper's grains in water
  sc.friction_velocity = 0.0168;
  sc.min_cell_size = 5.42e-5;
  sc.grid_bound_void_fraction = true;
  sc.has_added_mass = true;
  const auto a = lesdem::advise(sc);
  CHECK(a.density_ratio == Approx(2.5));
  CHECK(a.galileo == Approx(42.9).epsilon(0.005));
  CHECK(a.impact_number == Approx(74.3).epsilon(0.005));
  CHECK(a.shields == Approx(0.0384).epsilon(0.01));  // the paper's theta = 0.04
  CHECK(a.drag_length == Approx(1.25e-3));
  CHECK(a.diameter_over_min_cell == Approx(9.2).epsilon(0.01));
  CHECK_FALSE(a.warnings.empty());  // grid-bound void fraction with cells 9x thinner than grains
  sc.friction_velocity = 0.0202;
  sc.grid_bound_void_fraction = false;
  const auto b = lesdem::advise(sc);
  CHECK(b.shields == Approx(0.0555).epsilon(0.01));  // the paper's theta = 0.06
  CHECK(b.warnings.empty());
  CHECK(b.str().find("Ga = 42.9") != std::string::npos);
}

TEST_CASE("scene advisor rejects invalid input clearly", "[coupling][advisor]") {
  lesdem::SceneDescription sc;
  sc.grain_diameter = -1e-3;
  CHECK_THROWS_WITH(lesdem::advise(sc), Catch::Contains("grain_diameter") && Catch::Contains("-0.001"));
  sc.grain_diameter = 5e-4;
  sc.viscosity = 0.0;
  CHECK_THROWS_AS(lesdem::advise(sc), lesdem::Error);
}

#include "lesdem/presets.hpp"

namespace {
// The paper's grid in a small box (two-sided grading, first cell 5.42e-5 m) with a floor:
// a scene of type Scene whose grains are added by the test.
const lesdem::presets::PaperGrid& box_grid() {
  static const lesdem::presets::PaperGrid g(0.02, 0.05, 0.02, 8, 150, 8, lesdem::grid::GeometricStretching{19.0});
  return g;
}
template <class Scene>
Scene box_scene() {
  using namespace lesdem;
  auto fluid = [] {
    return presets::PaperFluid(box_grid(), fluid::FluidProperties{1000.0, 1e-6}, fluid::sgs::Wale{}, fluid::forcing::ConstantFlowRate{0.0});
  };
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(0.02, 0.05, 0.02);
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {dem::PlaneWall::floor(0.0)};
  return Scene(fluid, presets::PaperGrains(dem::contact::HertzMindlin{}, cfg, dem::rolling::ConstantTorque{0.05}), {},
               StepperConfig{.dem_dt = 5e-6});
}
}  // namespace

TEST_CASE("advise(scene) reads its flags from the scene's type and its sizes from its state", "[coupling][advisor]") {
  using namespace lesdem;
  const presets::PaperGrid& g = box_grid();
  auto sim = box_scene<presets::PaperBarchan>();
  CHECK_THROWS_WITH(advise(sim, 0.0168), Catch::Contains("grains") && Catch::Contains("add the grains first"));
  for (int q = 0; q < 4; ++q) sim.grains().add_grain(Vec3(0.004 * (q + 1), 0.01, 0.01), 2.5e-4, 2500.0);
  const SceneDescription sc = describe_scene(sim, 0.0168);
  CHECK(sc.grain_diameter == Approx(5e-4));
  CHECK(sc.grain_density == Approx(2500.0));
  CHECK(sc.has_added_mass);                  // from PaperForces, not copied by the caller
  CHECK_FALSE(sc.has_lift);
  CHECK_FALSE(sc.grid_bound_void_fraction);  // voidfraction::Kernel
  CHECK(sc.min_cell_size == Approx(g.dy(0)));
  CHECK(sc.max_cell_size == Approx(std::max({g.dx(), g.dz(), g.dy(75)})));
  const SceneAdvice a = advise(sim, 0.0168);
  CHECK(a.galileo == Approx(42.9).epsilon(0.005));
  CHECK(a.shields == Approx(0.0384).epsilon(0.01));
  CHECK(a.warnings.empty());  // added mass present, kernel spreading: nothing unsafe
  // One policy changed in the type changes the advice: without added mass at s = 2.5, a warning.
  using NoAddedMass = CoupledStepper<presets::PaperFluid, presets::PaperGrains,
                                     coupling::TwoWay<coupling::voidfraction::Kernel,
                                                      coupling::Forces<coupling::force::Drag<coupling::drag::Gidaspow>,
                                                                       coupling::force::PressureGradient>>>;
  auto bare = box_scene<NoAddedMass>();
  bare.grains().add_grain(Vec3(0.01, 0.01, 0.01), 2.5e-4, 2500.0);
  const SceneAdvice b = advise(bare, 0.0168);
  REQUIRE(b.warnings.size() == 1);
  CHECK(b.warnings[0].find("AddedMass") != std::string::npos);
}

TEST_CASE("advise(scene) warns when a coupled scene has no PressureGradient: its grains get no buoyancy",
          "[coupling][advisor]") {
  using namespace lesdem;
  using DragOnly = CoupledStepper<presets::PaperFluid, presets::PaperGrains,
                                  coupling::TwoWay<coupling::voidfraction::Kernel,
                                                   coupling::Forces<coupling::force::Drag<coupling::drag::Gidaspow>,
                                                                    coupling::force::AddedMass>>>;
  auto sim = box_scene<DragOnly>();
  sim.grains().add_grain(Vec3(0.01, 0.01, 0.01), 2.5e-4, 2500.0);
  CHECK_FALSE(describe_scene(sim, 0.0168).has_pressure_gradient);
  const SceneAdvice a = advise(sim, 0.0168);
  REQUIRE(a.warnings.size() == 1);  // added mass present: the missing buoyancy is the only unsafe choice
  CHECK(a.warnings[0].find("PressureGradient") != std::string::npos);
  CHECK(a.warnings[0].find("full weight") != std::string::npos);
  CHECK(a.warnings[0].find("1.67x") != std::string::npos);  // s / (s - 1) at s = 2.5
  CHECK(a.str().find("WARNING: the scene has no coupling::force::PressureGradient") != std::string::npos);
  // a hand-written description is not warned unless it says so
  SceneDescription sc;
  sc.has_added_mass = true;
  CHECK(advise(sc).warnings.empty());
  sc.has_pressure_gradient = false;
  CHECK(advise(sc).warnings.size() == 1);
}
