// SPDX-License-Identifier: MIT
// The coupled stepper end to end on small scenes: terminal settling against the closure's
// analytic value, stiff drag, momentum conservation of the two-way exchange, and the
// type-level guarantees that what a scene leaves out does not exist.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <utility>

#include "lesdem/coupling/coupler.hpp"
#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/drag/schiller_naumann.hpp"
#include "lesdem/coupling/drag/stokes.hpp"
#include "lesdem/coupling/drag/terminal_velocity.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/force/viscous_stress.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/equations/volume_averaged.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

using namespace lesdem;
namespace cp = lesdem::coupling;

using UniformGrid = grid::ChannelGrid<grid::UniformStretching>;
using StillFluid = fluid::ChannelFlow<UniformGrid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient>;
using HertzGrains = dem::System<dem::contact::HertzMindlin>;

namespace {
StillFluid still_fluid(double lx = 0.02, double ly = 0.04, double lz = 0.02, int nx = 8, int ny = 16, int nz = 8) {
  return StillFluid(UniformGrid(lx, ly, lz, nx, ny, nz), fluid::FluidProperties{1000.0, 1e-6},
                    fluid::sgs::None{}, fluid::forcing::ConstantPressureGradient{.acceleration = 0.0});
}
HertzGrains box_grains(double lx, double ly, double lz, Vec3 g = Vec3(0, -9.81, 0)) {
  dem::SystemConfig cfg;
  cfg.domain.lo = Vec3::Zero();
  cfg.domain.hi = Vec3(lx, ly, lz);
  cfg.domain.periodic = {true, false, true};
  cfg.gravity = g;
  cfg.allow_unsafe_dt = true;  // no contacts in these scenes
  return HertzGrains(dem::contact::HertzMindlin{}, cfg);
}
template <class S>
double fluid_momentum(const S& fl, int comp) {
  const auto& g = fl.grid();
  const auto& f = comp == 0 ? fl.u() : comp == 1 ? fl.v() : fl.w();
  double s = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < (comp == 1 ? g.ny() + 1 : g.ny()); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double h = comp == 1 ? (j == 0 || j == g.ny() ? 0.0 : g.dyc(j)) : g.dy(j);
        s += f(i, j, k) * g.dx() * h * g.dz();
      }
  return fl.properties().density * s;
}
double grain_momentum(const HertzGrains& gr, int comp) {
  double s = 0;
  for (std::size_t i = 0; i < gr.size(); ++i)
    s += gr.particles().get<dem::field::Mass>(i) * gr.particles().get<dem::field::Velocity>(i)[comp];
  return s;
}
// The stiff two-way cases' cloud: 512 grains of 0.48 mm filling two rows of 2 mm cells
// (x, z in [0, 4 mm], y in [6, 10] mm), all moving at 0.01 m/s along x.
void add_dense_cloud(HertzGrains& g) {
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 8; ++c)
        g.add_grain(Vec3(2.5e-4 + 5e-4 * a, 0.006 + 2.5e-4 + 5e-4 * b, 2.5e-4 + 5e-4 * c), 2.4e-4, 2500.0, Vec3(0.01, 0.0, 0.0));
}
}  // namespace

using SettlingForces = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::PressureGradient>;

TEST_CASE("a single bead reaches the closure's terminal velocity within 1%", "[coupling][stepper][settling]") {
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, SettlingForces>>;
  Scene sim([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
  sim.grains().add_grain(Vec3(0.01, 0.035, 0.01), 2.5e-4, 2500.0);
  sim.run_until(0.25);
  const double vt = -sim.grains().particles().get<dem::field::Velocity>(0)[1];
  const double ref = cp::drag::terminal_velocity(cp::drag::SchillerNaumann{}, 5e-4, 2500.0, 1000.0, 1e-6, 9.81);
  CHECK(vt == Approx(ref).epsilon(0.01));
  CHECK(sim.fluid().max_velocity() == 0.0);  // one-way: the fluid never hears of it
}

TEST_CASE("stiff drag (response time dt_fluid / 100) is stable and relaxes to the exact Stokes velocity",
          "[coupling][stepper][stability]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::PressureGradient>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, F>>;
  const double d = 2e-5, rho_p = 2500.0;
  const double tau = rho_p * d * d / (18.0 * 1e-3);  // 5.6e-5 s
  const double dt = 100.0 * tau;
  Scene sim([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = dt / 4, .fluid_dt = dt});
  sim.grains().add_grain(Vec3(0.01, 0.03, 0.01), 0.5 * d, rho_p, Vec3(0.05, 0.0, 0.0));
  double vmax = 0;
  for (int s = 0; s < 20; ++s) {
    sim.step();
    vmax = std::max(vmax, sim.grains().particles().get<dem::field::Velocity>(0).norm());
  }
  const Vec3 v = sim.grains().particles().get<dem::field::Velocity>(0);
  const double ws = (rho_p - 1000.0) * 9.81 * d * d / (18.0 * 1e-3);
  CHECK(vmax <= 0.05 + 1e-12);                   // no overshoot: monotone relaxation
  CHECK(-v.y() == Approx(ws).epsilon(1e-9));     // exact terminal velocity
  CHECK(std::abs(v.x()) < 1e-12);                // initial slip gone
}

TEST_CASE("two-way exchange conserves streamwise and spanwise momentum to round-off", "[coupling][stepper][momentum]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  Scene sim([] { return still_fluid(0.02, 0.04, 0.02, 10, 40, 10); }, box_grains(0.02, 0.04, 0.02, Vec3::Zero()), {},
            StepperConfig{.dem_dt = 2e-4, .fluid_dt = 1e-3});
  // A dense cloud in the channel centre moving through still water.
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      for (int c = 0; c < 6; ++c)
        sim.grains().add_grain(Vec3(0.008 + 6e-4 * a, 0.0185 + 6e-4 * b, 0.008 + 6e-4 * c), 2.5e-4, 2500.0,
                               Vec3(0.2, 0.0, 0.1));
  const double px0 = grain_momentum(sim.grains(), 0), pz0 = grain_momentum(sim.grains(), 2);
  sim.step();
  sim.step();
  const double dpg_x = grain_momentum(sim.grains(), 0) - px0, dpg_z = grain_momentum(sim.grains(), 2) - pz0;
  REQUIRE(dpg_x < -1e-4 * px0);  // the grains did slow down
  CHECK(std::abs(dpg_x + fluid_momentum(sim.fluid(), 0)) <= 1e-10 * std::abs(dpg_x));
  CHECK(std::abs(dpg_z + fluid_momentum(sim.fluid(), 2)) <= 1e-10 * std::abs(dpg_z));
}

TEST_CASE("stiff two-way drag in a dense cloud relaxes without overshoot and conserves momentum",
          "[coupling][stepper][stability]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Centre, F>>;
  // 2 mm cells; 512 grains of 0.48 mm filling two rows of cells: solid fraction 0.47, grain to
  // fluid mass ratio 2.2 there. Stokes response 1/k = 0.032 s; k dt_fluid = 6: an explicit
  // exchange would amplify the slip by |1 - (1 - e^-6)(1 + 2.2)| = 2.2 per step.
  Scene sim([] { return still_fluid(0.004, 0.016, 0.004, 2, 8, 2); }, box_grains(0.004, 0.016, 0.004, Vec3::Zero()), {},
            StepperConfig{.dem_dt = 5e-3, .fluid_dt = 0.2});
  add_dense_cloud(sim.grains());
  const double p0 = grain_momentum(sim.grains(), 0);
  sim.step();
  CHECK(std::abs(grain_momentum(sim.grains(), 0) + fluid_momentum(sim.fluid(), 0) - p0) <= 1e-10 * p0);
  double mean_prev = 0.01;
  for (int s = 0; s < 10; ++s) {
    const double mean = grain_momentum(sim.grains(), 0) / (sim.grains().size() * sim.grains().particles().get<dem::field::Mass>(0));
    REQUIRE(std::isfinite(mean));
    CHECK(mean <= mean_prev * (1 + 1e-12));  // monotone: no overshoot, no oscillation
    mean_prev = mean;
    double lo = 1e30, hi = -1e30;
    for (std::size_t i = 0; i < sim.grains().size(); ++i) {
      const double vx = sim.grains().particles().get<dem::field::Velocity>(i)[0];
      lo = std::min(lo, vx), hi = std::max(hi, vx);
    }
    CHECK(lo >= -1e-12);  // bounded by the initial extremes (0 and 0.01 m/s)
    CHECK(hi <= 0.01 + 1e-12);
    CHECK(sim.fluid().max_velocity() <= 0.01 + 1e-12);
    sim.step();
  }
}

TEST_CASE("Stokes-regime start-up with added mass follows the analytic exponential", "[coupling][stepper][added_mass]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, F>>;
  const double d = 1e-4, rho_p = 2500.0, rho_f = 1000.0, mu = 1e-3;
  const double V = M_PI * d * d * d / 6, m = rho_p * V;
  const double tau = (m + 0.5 * rho_f * V) / (3 * M_PI * mu * d);  // response time with added mass
  const double vt = (m - rho_f * V) * 9.81 / (3 * M_PI * mu * d);
  Scene sim([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), {},
            StepperConfig{.dem_dt = tau / 400, .fluid_dt = tau / 40});
  sim.grains().add_grain(Vec3(0.01, 0.03, 0.01), 0.5 * d, rho_p);
  sim.run_until(tau);
  const double t = sim.time();
  const double v = -sim.grains().particles().get<dem::field::Velocity>(0)[1];
  CHECK(v == Approx(vt * (1 - std::exp(-t / tau))).epsilon(2e-3));
  // Without the added mass the same grain would be at vt (1 - e^{-1.5 t / tau}): clearly different.
  CHECK(std::abs(v - vt * (1 - std::exp(-1.5 * t / tau))) > 0.05 * vt);
}

TEST_CASE("a resting grain layer in still water stays at rest and leaves the water still", "[coupling][stepper][rest]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>, cp::force::PressureGradient, cp::force::ViscousStress>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  // A 4 x 4 layer of grains on the floor (a plane wall at y = 0), buoyancy from the fluid.
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(0.004, 0.016, 0.004);
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {dem::PlaneWall::floor(0.0)};
  Scene sim([] { return still_fluid(0.004, 0.016, 0.004, 4, 16, 4); }, HertzGrains(dem::contact::HertzMindlin{}, cfg), {},
            StepperConfig{.dem_dt = 5e-6, .fluid_dt = 5e-4});
  // Buoyant weight of a grain and its Hertz equilibrium overlap on the wall (E* = E/(1-nu^2) for
  // a rigid-like wall of the same material: E* = E / (2 (1 - nu^2))).
  const double r = 2.5e-4, E = 5e6, nu = 0.45, Es = E / (2 * (1 - nu * nu));
  const double W = 1500.0 * 4.0 / 3.0 * M_PI * r * r * r * 9.81;
  const double delta = std::pow(3 * W / (4 * Es * std::sqrt(r)), 2.0 / 3.0);
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 4; ++c) sim.grains().add_grain(Vec3(5e-4 + 1e-3 * a, r - delta, 5e-4 + 1e-3 * c), r, 2500.0);
  sim.run_until(0.02);
  CHECK(sim.grains().max_speed() < 1e-4);           // at rest (settling speed would be 7e-2 m/s)
  CHECK(sim.fluid().max_velocity() < 1e-5);         // buoyancy is not returned: no circulation
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    CHECK(sim.grains().particles().get<dem::field::Position>(i)[1] == Approx(r - delta).margin(0.02 * r));
}

TEST_CASE("what a scene leaves out does not exist", "[coupling][stepper][static]") {
  using PureDem = CoupledStepper<NoFluid, HertzGrains, NoCoupling>;
  using PureLes = CoupledStepper<StillFluid, NoGrains, NoCoupling>;
  STATIC_REQUIRE(std::is_empty_v<PureDem::engine_type>);
  STATIC_REQUIRE(std::is_empty_v<NoFluid>);
  STATIC_REQUIRE(sizeof(PureDem) < sizeof(HertzGrains) + 256);  // no fluid, no coupling storage
  STATIC_REQUIRE(sizeof(PureLes) < sizeof(StillFluid) + 256);
  // The coupling stores only the derived fluid fields its forces read.
  using G = UniformGrid;
  STATIC_REQUIRE(cp::FluidSampler<cp::Forces<cp::force::Drag<cp::drag::Stokes>>, G>::stored_fields == 0);
  STATIC_REQUIRE(cp::FluidSampler<cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::PressureGradient>, G>::stored_fields == 1);
  STATIC_REQUIRE(cp::FluidSampler<cp::Forces<cp::force::AddedMass>, G>::stored_fields == 2);
  STATIC_REQUIRE(sizeof(cp::FluidSampler<cp::Forces<cp::force::Drag<cp::drag::Stokes>>, G>) <
                 sizeof(cp::FluidSampler<cp::Forces<cp::force::ViscousStress>, G>));
  STATIC_REQUIRE(cp::Forces<cp::force::PressureGradient, cp::force::ViscousStress>::any_returns == false);
  STATIC_REQUIRE(cp::Forces<cp::force::AddedMass>::needs<cp::field::MaterialDerivative>);
  STATIC_REQUIRE(!cp::Forces<cp::force::Drag<cp::drag::Stokes>>::needs<cp::field::PressureGradient>);
  STATIC_REQUIRE(cp::FluidForce<cp::force::Drag<cp::drag::Gidaspow>>);
}

TEST_CASE("coupled stepper rejects a sub-cycling ratio below one", "[coupling][stepper]") {
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, SettlingForces>>;
  CHECK_THROWS_WITH(Scene([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = 1e-3, .fluid_dt = 1e-4}),
                    Catch::Contains("sub-cycling ratio") && Catch::Contains(">= 1"));
  CHECK_THROWS_AS(Scene([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = -1.0}), Error);
}

TEST_CASE("coupled stepper refuses grains larger than the domain and a void-fraction minimum outside (0, 1)",
          "[coupling][stepper]") {
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, SettlingForces>>;
  Scene sim([] { return still_fluid(0.02, 0.04, 0.02); }, box_grains(0.02, 0.04, 0.02), {},
            StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
  sim.grains().add_grain(Vec3(0.01, 0.02, 0.01), 0.015, 2500.0);  // d = 3 cm > lx = 2 cm
  CHECK_THROWS_WITH(sim.step(), Catch::Contains("largest grain diameter") && Catch::Contains("0.03"));
  using AM = cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::AddedMass>;
  using SceneK = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, AM>>;
  cp::TwoWay<cp::voidfraction::Kernel, AM> badk;
  badk.void_fraction.smoothing = 20.0;
  CHECK_THROWS_WITH(SceneK([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), badk, StepperConfig{}),
                    Catch::Contains("Kernel.smoothing") && Catch::Contains("20"));
  cp::TwoWay<cp::voidfraction::Kernel, AM> badm;
  badm.forces.get<cp::force::AddedMass>().coefficient = -1.0;
  CHECK_THROWS_WITH(SceneK([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), badm, StepperConfig{}),
                    Catch::Contains("AddedMass.coefficient"));
  cp::OneWay<cp::voidfraction::Centre, SettlingForces> bad;
  bad.min_void_fraction = 1.2;
  CHECK_THROWS_WITH(Scene([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), bad, StepperConfig{}),
                    Catch::Contains("min_void_fraction") && Catch::Contains("(0, 1)"));
}

#include "lesdem/presets.hpp"

TEST_CASE("the named presets compose and leave out what they do not name", "[coupling][static]") {
  using namespace lesdem::presets;
  STATIC_REQUIRE(PaperBarchan::has_fluid && PaperBarchan::has_grains && PaperBarchan::has_coupling);
  STATIC_REQUIRE(!PaperLes::has_grains && !PaperLes::has_coupling);
  STATIC_REQUIRE(std::is_empty_v<PaperDem::engine_type>);
  STATIC_REQUIRE(PaperForces::needs<cp::field::MaterialDerivative> && PaperForces::has_drag);
  STATIC_REQUIRE(!PaperForces::needs<cp::field::Vorticity>);  // no lift: no vorticity field
}

#include "lesdem/io/checkpoint.hpp"

TEST_CASE("the coupler's carried state round-trips through a checkpoint", "[coupling][checkpoint]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::AddedMass>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::OneWay<cp::voidfraction::Centre, F>>;
  auto make = [] {
    StillFluid f = still_fluid();
    f.set_laminar(0.01);
    return f;
  };
  Scene a(make, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
  a.grains().add_grain(Vec3(0.01, 0.02, 0.01), 5e-5, 2500.0);
  a.step();
  a.step();
  const auto path = std::filesystem::temp_directory_path() / "lesdem_coupler.ckpt";
  {
    io::CheckpointWriter w;
    a.coupling().save(w);
    w.write(path);
  }
  Scene b(make, box_grains(0.02, 0.04, 0.02), {}, StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
  b.coupling().load(io::CheckpointReader(path));
  io::CheckpointWriter wa, wb;
  a.coupling().save(wa);
  b.coupling().save(wb);
  const std::filesystem::path pa = std::filesystem::temp_directory_path() / "lesdem_coupler_a.ckpt", pb = pa.string() + "b";
  wa.write(pa), wb.write(pb);
  io::CheckpointReader ra(pa), rb(pb);
  const auto ua = ra.get_vector<double>("coupling.sampler.prev_u"), ub = rb.get_vector<double>("coupling.sampler.prev_u");
  CHECK(ua == ub);
  CHECK(ra.get_double("coupling.last_dt") == rb.get_double("coupling.last_dt"));
  CHECK(rb.get_int64("coupling.sampler.has_prev") == 1);
  std::filesystem::remove(path), std::filesystem::remove(pa), std::filesystem::remove(pb);
}

TEST_CASE("a whole scene restarts bit-identically from its checkpoint; another scene type is refused by name",
          "[coupling][stepper][checkpoint]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const StepperConfig cfg{.dem_dt = 1e-4, .fluid_dt = 0.0, .cfl = 0.5, .max_fluid_dt = 1e-3};
  auto make = [] {
    StillFluid f = still_fluid();
    f.set_laminar(0.01);
    return f;
  };
  auto scene = [&](Scene& s) {
    for (int q = 0; q < 12; ++q) s.grains().add_grain(Vec3(0.002 + 0.0015 * q, 0.02 + 0.001 * (q % 3), 0.01), 2.5e-4, 2500.0);
  };
  Scene a(make, box_grains(0.02, 0.04, 0.02), {}, cfg);
  scene(a);
  for (int s = 0; s < 3; ++s) a.step();
  const auto path = std::filesystem::temp_directory_path() / "lesdem_scene.ckpt";
  io::save_checkpoint(path, a);
  for (int s = 0; s < 4; ++s) a.step();
  Scene b(make, box_grains(0.02, 0.04, 0.02), {}, cfg);  // built empty: the grains come from the file
  io::load_checkpoint(path, b);
  CHECK(b.steps() == 3);
  for (int s = 0; s < 4; ++s) b.step();
  CHECK(a.time() == b.time());
  CHECK(a.grains().time() == b.grains().time());
  CHECK(a.steps() == b.steps());
  CHECK(a.last_dt() == b.last_dt());
  CHECK(std::memcmp(a.fluid().u().data(), b.fluid().u().data(), a.fluid().u().size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.fluid().v().data(), b.fluid().v().data(), a.fluid().v().size() * sizeof(double)) == 0);
  const auto& pa = a.grains().particles();
  const auto& pb = b.grains().particles();
  REQUIRE(pa.size() == pb.size());
  CHECK(std::memcmp(pa.data<dem::field::Position>(), pb.data<dem::field::Position>(), 3 * pa.size() * sizeof(double)) == 0);
  CHECK(std::memcmp(pa.data<dem::field::Velocity>(), pb.data<dem::field::Velocity>(), 3 * pa.size() * sizeof(double)) == 0);
  // The same parts with one policy changed (no added mass) are another scene: refused, naming both types.
  using Other = CoupledStepper<StillFluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::PressureGradient>>>;
  Other c(make, box_grains(0.02, 0.04, 0.02), {}, cfg);
  CHECK_THROWS_AS(io::load_checkpoint(path, c), lesdem::Error);
  CHECK_THROWS_WITH(io::load_checkpoint(path, c), Catch::Contains("scene type") && Catch::Contains("AddedMass") &&
                                                      Catch::Contains(path.string()));
  CHECK(c.steps() == 0);
  // A file that is not a whole-scene checkpoint (a fluid's own) is refused as such.
  io::save_checkpoint(path, a.fluid());
  CHECK_THROWS_WITH(io::load_checkpoint(path, b), Catch::Contains("not a whole-scene checkpoint"));
  std::filesystem::remove(path);
}

TEST_CASE("rebinding one policy of a scene keeps the others", "[coupling][static]") {
  using namespace lesdem::presets;
  using Linear = PaperBarchan::with_contact<dem::contact::LinearSpringDashpot>;
  STATIC_REQUIRE(std::is_same_v<Linear::grains_type::contact_type, dem::contact::LinearSpringDashpot>);
  STATIC_REQUIRE(std::is_same_v<Linear::fluid_type, PaperBarchan::fluid_type>);
  STATIC_REQUIRE(std::is_same_v<Linear::coupling_type, PaperBarchan::coupling_type>);
  using Smag = PaperBarchan::with_sgs<fluid::sgs::Smagorinsky>;
  STATIC_REQUIRE(std::is_same_v<Smag::fluid_type::sgs_type, fluid::sgs::Smagorinsky>);
  STATIC_REQUIRE(std::is_same_v<Smag::fluid_type::forcing_type, fluid::forcing::ConstantFlowRate>);
  using One = PaperBarchan::with_coupling<cp::OneWay<cp::voidfraction::Kernel, PaperForces>>;
  STATIC_REQUIRE(!One::coupling_type::two_way);
  using Averaged = PaperBarchan::with_equations<fluid::equations::VolumeAveraged>;
  STATIC_REQUIRE(Averaged::fluid_type::volume_averaged);
  STATIC_REQUIRE(std::is_same_v<Averaged::fluid_type::sgs_type, PaperBarchan::fluid_type::sgs_type>);
  STATIC_REQUIRE(!PaperBarchan::fluid_type::volume_averaged);
  using Lift = PaperBarchan::with_force<cp::force::SaffmanMeiLift>;
  using LiftForces = Lift::coupling_type::forces_type;
  STATIC_REQUIRE(LiftForces::has<cp::force::SaffmanMeiLift>);
  STATIC_REQUIRE(LiftForces::size == PaperForces::size + 1);
  STATIC_REQUIRE(LiftForces::needs<cp::field::Vorticity>);
  STATIC_REQUIRE(!PaperForces::needs<cp::field::Vorticity>);
  STATIC_REQUIRE(LiftForces::has<cp::force::AddedMass> && LiftForces::has_drag);
  STATIC_REQUIRE(Lift::coupling_type::two_way);
  STATIC_REQUIRE(std::is_same_v<Lift::fluid_type, PaperBarchan::fluid_type>);
  using OneLift = One::with_force<cp::force::SaffmanMeiLift>;
  STATIC_REQUIRE(!OneLift::coupling_type::two_way && OneLift::coupling_type::forces_type::has<cp::force::SaffmanMeiLift>);
}

namespace {
// A fixed simple-cubic bed (8 x 8 x 8 grains of 0.5 mm at 0.55 mm spacing, immovable) filling
// the channel, water held at a bulk (interstitial) velocity u: the driving pressure gradient
// once steady, Pa/m, and the bed's mean void fraction.
template <class Equations>
std::pair<double, double> fixed_bed_pressure_gradient(double u) {
  using Fluid = fluid::ChannelFlow<UniformGrid, fluid::sgs::None, fluid::forcing::ConstantFlowRate,
                                   fluid::time::LowStorageRK3<fluid::time::ExplicitDiffusion>, fluid::poisson::DefaultFft, Equations>;
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>>;
  using Scene = CoupledStepper<Fluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double a = 0.55e-3, l = 8 * a;
  Scene sim([&] { return Fluid(UniformGrid(l, l, l, 8, 16, 8), fluid::FluidProperties{1000.0, 1e-6}, {}, {.bulk_velocity = u}); },
            box_grains(l, l, l, Vec3::Zero()), {}, StepperConfig{.dem_dt = 2e-4, .fluid_dt = 2e-4});
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) sim.grains().add_grain(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), 2.5e-4, 1e12);
  sim.fluid().set_laminar(u);
  sim.run_until(0.05);
  const double phi = 512 * 4.18879020478639098 * std::pow(2.5e-4, 3) / (l * l * l);
  return {1000.0 * sim.fluid().driving_acceleration(), 1.0 - phi};
}
}  // namespace

TEST_CASE("a fixed bed's pressure drop is Ergun's in the superficial velocity with the volume-averaged equations",
          "[coupling][stepper][volume_averaged]") {
  // Gidaspow's dense branch is Ergun written for the volume-averaged equations: there the
  // steady balance eps dp/dx = beta u gives Ergun's law in U_s = eps u; the incompressible
  // equations balance dp/dx = beta u, eps times less (docs/coupling.md).
  const double u = 1e-3, mu = 1e-3, d = 5e-4;
  const auto [averaged, eps] = fixed_bed_pressure_gradient<fluid::equations::VolumeAveraged>(u);
  const double plain = fixed_bed_pressure_gradient<fluid::equations::Incompressible>(u).first;
  const double phi = 1 - eps, us = eps * u;
  const double ergun = 150 * mu * phi * phi * us / (eps * eps * eps * d * d) + 1.75 * 1000.0 * phi * us * us / (eps * eps * eps * d);
  INFO("eps " << eps << ": dp/dx volume-averaged " << averaged << ", incompressible " << plain << ", Ergun " << ergun << " Pa/m");
  CHECK(averaged == Approx(ergun).epsilon(0.05));
  CHECK(plain == Approx(eps * ergun).epsilon(0.05));
}

TEST_CASE("volume-averaged stepper: water flows back through a rising cloud as much as the grains displace",
          "[coupling][stepper][volume_averaged]") {
  // A closed channel (walls below and above): what the grains carry up through a horizontal
  // plane, the water must carry down. The cloud is a lattice with one layer per cell height,
  // rising by exactly one layer in 20 steps: through a plane inside it pass exactly one
  // layer's grain volume and, back, as much water. The stepper hands the coupler's eps and
  // the interval between two of them to the fluid (d eps/dt is one interval late, so the
  // water's count starts one step after the grains').
  using Fluid = fluid::ChannelFlow<UniformGrid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient,
                                   fluid::time::LowStorageRK3<fluid::time::ExplicitDiffusion>, fluid::poisson::DefaultFft,
                                   fluid::equations::VolumeAveraged>;
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>>;
  using Scene = CoupledStepper<Fluid, HertzGrains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double vp = 0.05, dt = 1e-3;  // m/s upwards (too heavy to be slowed), 20 steps per 1 mm layer
  Scene sim([] { return Fluid(UniformGrid(0.02, 0.04, 0.02, 10, 40, 10), fluid::FluidProperties{1000.0, 1e-6}, {},
                              fluid::forcing::ConstantPressureGradient{0.0}); },
            box_grains(0.02, 0.04, 0.02, Vec3::Zero()), {}, StepperConfig{.dem_dt = dt, .fluid_dt = dt});
  const double r = 2.5e-4;
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 12; ++c)
        sim.grains().add_grain(Vec3(0.0014 + 1.5e-3 * a, 0.0155 + 1e-3 * b, 0.0014 + 1.5e-3 * c), r, 1e12, Vec3(0.0, vp, 0.0));
  const auto& g = sim.fluid().grid();
  const int j = 19;  // the face at y = 19 mm, inside the cloud (15.5-22.5 mm, then 16.5-23.5 mm)
  auto water_flux = [&] {
    const auto& ey = sim.fluid().face_void_fraction(fluid::Staggering::face_y);
    double q = 0.0;
    for (int k = 0; k < g.nz(); ++k)
      for (int i = 0; i < g.nx(); ++i) q += ey(i, j, k) * sim.fluid().v()(i, j, k) * g.dx() * g.dz();
    return q;
  };
  sim.step();
  double water = 0.0;
  for (int s = 0; s < 20; ++s) {
    sim.step();
    water += water_flux() * dt;
  }
  const double layer = 144 * 4.18879020478639098 * r * r * r;
  INFO("water volume through y = " << g.yf(j) << ": " << water << " m^3, one layer of grains " << layer << " m^3");
  CHECK(water == Approx(-layer).epsilon(0.02));
}

TEST_CASE("the coupler follows the DEM's re-sorting and removal: each grain keeps its own coupling state",
          "[coupling][stepper][reorder]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::AddedMass>;
  using Policy = cp::TwoWay<cp::voidfraction::Kernel, F>;
  const StillFluid fluid = still_fluid(0.02, 0.04, 0.02, 10, 40, 10);
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(0.02, 0.04, 0.02);
  cfg.domain.periodic = {false, false, true};
  cfg.gravity = Vec3::Zero();
  cfg.allow_unsafe_dt = true;             // no contacts: grains spaced apart
  cfg.resort_interval = 1;                // a Morton re-sort after every step
  cfg.outflow = dem::Outflow{true, 0, 0.015};
  HertzGrains gr(dem::contact::HertzMindlin{}, cfg);
  // Radii differ grain by grain, so each grain's effective mass (m + added mass) is its own;
  // the column at x ~ 0.01497 crosses the outflow face (0.015) in the first step.
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b)
      gr.add_grain(Vec3(0.01497 - 1.5e-3 * a + 1e-6 * b, 0.004 + 4e-3 * b, 0.0195 - 2.3e-3 * a), 1e-4 * (1.0 + 0.01 * (8 * a + b)),
                   2500.0, Vec3(0.5, 0.0, 0.0));
  cp::Coupler<Policy, StillFluid, HertzGrains> coupler(Policy{}, fluid, gr);
  coupler.begin(fluid, gr, 1e-3, 1e-4);
  auto ext = coupler.external();
  std::map<std::uint64_t, double> m_eff;
  for (std::size_t i = 0; i < gr.size(); ++i) m_eff[gr.particles().get<dem::field::GlobalId>(i)] = ext.effective_mass(i);
  gr.step(1e-4, ext);
  REQUIRE(gr.reordered());
  coupler.after_substep(gr);
  CHECK(gr.size() == 56);  // the 8 grains of the first column left
  for (std::size_t i = 0; i < gr.size(); ++i) CHECK(ext.effective_mass(i) == m_eff.at(gr.particles().get<dem::field::GlobalId>(i)));
  // A grain added outside a step is not one the interval knows: refused, not mixed up.
  gr.add_grain(Vec3(0.005, 0.03, 0.005), 1e-4, 2500.0);
  CHECK_THROWS_AS(coupler.after_substep(gr), lesdem::Error);
}

#include "lesdem/coupling/fluid_sampler.hpp"
#include "lesdem/coupling/force/saffman_mei_lift.hpp"

TEST_CASE("the sampled vorticity of a shear flow is exact, and a resting grain in it is lifted away from the floor",
          "[coupling][lift]") {
  // u = gamma y (a viscous sublayer's profile): omega = (0, 0, -gamma) everywhere, to round-off
  // for the centred and the one-sided differences alike; the lift slip x omega points up (+y).
  const double gamma = 2.0;  // 1/s: gentle enough that Re_p stays on Mei's low branch (<= 40) across the channel
  StillFluid fl = still_fluid();
  const UniformGrid& g = fl.grid();
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) fl.u()(i, j, k) = gamma * g.yc(j);
  using LiftOnly = cp::Forces<cp::force::SaffmanMeiLift>;
  STATIC_REQUIRE(cp::FluidSampler<LiftOnly, UniformGrid>::stored_fields == 1);  // vorticity only
  cp::FluidSampler<LiftOnly, UniformGrid> sampler(g, Vec3(0, -9.81, 0));
  sampler.update(fl, 0.0);
  const LiftOnly forces;
  for (const double y : {0.5 * (g.yc(0) + g.yc(1)), 0.01, 0.5 * g.ly(), g.yc(g.ny() - 1) - 1e-4}) {
    const Vec3 x(0.0071, y, 0.0133);
    const cp::FluidSample s = sampler.sample(fl, x);
    CHECK(s.vorticity.z() == Approx(-gamma).epsilon(1e-10));
    CHECK(std::abs(s.vorticity.x()) < 1e-9 * gamma);
    CHECK(std::abs(s.vorticity.y()) < 1e-9 * gamma);
    CHECK(s.velocity.x() == Approx(gamma * y).epsilon(1e-10));
    const cp::GrainSample grain{Vec3::Zero(), 5e-4, 1.636e-7};
    const cp::GrainForcing f = forces.evaluate(s, grain);
    // The formula by hand: Re_p = u d / nu, beta = d gamma / (2 u), Mei's low-Re branch here.
    const double u = gamma * y, re = u * 5e-4 / 1e-6, beta = 0.5 * 5e-4 * gamma / u;
    REQUIRE(re <= 40.0);
    const double c = (1.0 - 0.3314 * std::sqrt(beta)) * std::exp(-0.1 * re) + 0.3314 * std::sqrt(beta);
    const double lift = 1.615 * 1000.0 * 25e-8 * std::sqrt(1e-6 / gamma) * c * u * gamma;
    CHECK(f.explicit_force.y() > 0.0);
    CHECK(f.explicit_force.y() == Approx(lift).epsilon(1e-9));
    CHECK(std::abs(f.explicit_force.x()) < 1e-12 * lift);
  }
}

TEST_CASE("held drag: grains relax to the interval's fluid velocity, the parcel response to the mixture's; both return "
          "exactly what the grains lose",
          "[coupling][stepper][drag_response]") {
  // The dense cloud of the stiff two-way case (solid fraction 0.47, grain to fluid mass ratio
  // 2.2, k dt_fluid = 6): with the fluid velocity held the grains relax towards the still
  // water, by e^-6 in one interval; with the parcel response they stop at the mixture
  // velocity v0 * 2.2 / 3.2. The held form returns the whole impulse at the interval's end,
  // so the water in the cloud's cells overshoots the grains' initial speed (the documented
  // limit of the held form with long intervals: CFDEM treats the fluid side implicitly).
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>>;
  using Policy = cp::TwoWay<cp::voidfraction::Centre, F>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, Policy>;
  auto run_one = [](cp::DragResponse response, double& fluid_max) {
    Policy pol;
    pol.drag_response = response;
    Scene sim([] { return still_fluid(0.004, 0.016, 0.004, 2, 8, 2); }, box_grains(0.004, 0.016, 0.004, Vec3::Zero()), pol,
              StepperConfig{.dem_dt = 5e-4, .fluid_dt = 0.2});
    add_dense_cloud(sim.grains());
    const double p0 = grain_momentum(sim.grains(), 0);
    sim.step();
    const double p1 = grain_momentum(sim.grains(), 0);
    CHECK(std::abs(p1 + fluid_momentum(sim.fluid(), 0) - p0) <= 1e-10 * p0);  // exact exchange
    fluid_max = sim.fluid().max_velocity();
    return p1 / p0;  // the grains' mean velocity over v0
  };
  double fluid_held = 0, fluid_parcel = 0;
  const double held = run_one(cp::DragResponse::held, fluid_held);
  const double parcel = run_one(cp::DragResponse::parcel, fluid_parcel);
  const double phi = 512 * 4.0 / 3.0 * M_PI * std::pow(2.4e-4, 3) / (4e-3 * 4e-3 * 4e-3);  // the cloud's two cell rows
  const double mass_ratio = 2500.0 * phi / (1000.0 * (1.0 - phi));
  INFO("held " << held << " parcel " << parcel << " fluid max " << fluid_held << " / " << fluid_parcel);
  // Stokes' k = 18 mu / (rho_p d^2) = 31.25 /s at d = 0.48 mm, k dt = 6.25: e^-6.25 = 0.0019,
  // and the implicit half kicks (k h = 0.008) relax slightly slower than the exponential.
  CHECK(held == Approx(std::exp(-6.25)).epsilon(0.05));
  CHECK(parcel == Approx(mass_ratio / (1.0 + mass_ratio)).epsilon(0.05));
  CHECK(fluid_parcel <= 0.01 * (1 + 1e-12));
  CHECK(fluid_held > 0.01);
  Policy bad;
  bad.drag_response = static_cast<cp::DragResponse>(7);
  CHECK_THROWS_WITH(Scene([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), bad, StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3}),
                    Catch::Contains("coupling.drag_response = 7") && Catch::Contains("held"));
}

TEST_CASE("added mass without its grain-acceleration part (CFDEM's virtual mass) leaves the response time m / (3 pi mu d)",
          "[coupling][stepper][added_mass]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Policy = cp::OneWay<cp::voidfraction::Centre, F>;
  using Scene = CoupledStepper<StillFluid, HertzGrains, Policy>;
  const double d = 1e-4, rho_p = 2500.0, rho_f = 1000.0, mu = 1e-3;
  const double V = M_PI * d * d * d / 6, m = rho_p * V;
  const double tau = m / (3 * M_PI * mu * d);  // no added inertia
  const double vt = (m - rho_f * V) * 9.81 / (3 * M_PI * mu * d);
  Policy pol;
  pol.forces.get<cp::force::AddedMass>().grain_acceleration = false;
  Scene sim([] { return still_fluid(); }, box_grains(0.02, 0.04, 0.02), pol, StepperConfig{.dem_dt = tau / 400, .fluid_dt = tau / 40});
  sim.grains().add_grain(Vec3(0.01, 0.03, 0.01), 0.5 * d, rho_p);
  sim.run_until(tau);
  const double t = sim.time();
  const double v = -sim.grains().particles().get<dem::field::Velocity>(0)[1];
  CHECK(v == Approx(vt * (1 - std::exp(-t / tau))).epsilon(2e-3));
}

TEST_CASE("drag velocity from the cells: a grain sees its void-fraction cells' centre velocities, not the interpolated one",
          "[coupling][drag_velocity]") {
  // u = y (1/s) on every u-face: trilinear interpolation gives the grain's own height, the
  // Centre cell gives the height of its cell's centre, a Divided grain the mean over its
  // 29 points' cells (between the two).
  using F = cp::Forces<cp::force::Drag<cp::drag::Stokes>>;
  auto fluid = still_fluid(0.02, 0.04, 0.02, 8, 16, 8);
  const auto& g = fluid.grid();
  for (int k = -1; k <= g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = -1; i <= g.nx(); ++i) fluid.u()(i, j, k) = g.yc(j);
  HertzGrains gr = box_grains(0.02, 0.04, 0.02, Vec3::Zero());
  const double y = 0.0124;  // in cell j = 4 (0.010-0.0125 m), near its top: its centre is at 0.01125
  gr.add_grain(Vec3(0.0101, y, 0.0101), 2.5e-4, 2500.0);
  auto target = [&](auto policy) {
    cp::Coupler<decltype(policy), StillFluid, HertzGrains> c(policy, fluid, gr);
    c.begin(fluid, gr, 1e-3, 1e-4);
    return c.external().drag_velocity(0).x();
  };
  cp::TwoWay<cp::voidfraction::Centre, F> centre;
  CHECK(target(centre) == Approx(y).epsilon(1e-12));  // interpolated: the grain's height
  centre.drag_velocity = cp::DragVelocity::cells;
  CHECK(target(centre) == Approx(g.yc(4)).epsilon(1e-12));  // its cell's centre
  cp::TwoWay<cp::voidfraction::Divided, F> divided;
  divided.drag_velocity = cp::DragVelocity::cells;
  const double ud = target(divided);
  CHECK(ud > g.yc(4));  // some of its points lie in the cell above
  CHECK(ud < y);
  centre.drag_velocity = static_cast<cp::DragVelocity>(5);
  CHECK_THROWS_WITH(target(centre), Catch::Contains("coupling.drag_velocity = 5"));
}
