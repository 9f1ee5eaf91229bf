// SPDX-License-Identifier: MIT
// The stability suite: each case states in one line what it proves. Cases already proved
// in an area suite are listed at the end with where they live.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/drag/schiller_naumann.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/divided.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/dem/time_step.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"
#include "lesdem/stepper/run.hpp"

using namespace lesdem;
namespace cp = lesdem::coupling;
using Grains = dem::System<dem::contact::HertzMindlin>;
using UGrid = grid::ChannelGrid<grid::UniformStretching>;
using GGrid = grid::ChannelGrid<grid::GeometricStretching>;
using StillFluid = fluid::ChannelFlow<UGrid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient>;
using PaperFluid = fluid::ChannelFlow<GGrid, fluid::sgs::None, fluid::forcing::ConstantFlowRate>;
using RateFluid = fluid::ChannelFlow<UGrid, fluid::sgs::None, fluid::forcing::ConstantFlowRate>;
using Drag2 = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>, cp::force::PressureGradient>;

namespace {
dem::SystemConfig box(Vec3 hi, bool floor, Vec3 g = Vec3(0, -9.81, 0)) {
  dem::SystemConfig c;
  c.domain.hi = hi;
  c.domain.periodic = {true, false, true};
  c.gravity = g;
  if (floor) c.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(hi.y())};
  return c;
}
double kinetic(const Grains& g) { return g.kinetic_energy(); }
}  // namespace

TEST_CASE("stiff contact: a 70 GPa glass impact at 1 m/s with dt = Hertz time / 30 rebounds with bounded energy",
          "[stability][dem]") {
  const double r = 2.5e-4, rho = 2500.0, E = 70e9, nu = 0.22, v0 = 1.0;
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double Es = E / (2 * (1 - nu * nu));  // two like grains
  const double th = dem::hertz_contact_time(0.5 * m, 0.5 * r, Es, 2 * v0);
  auto cfg = box(Vec3(0.01, 0.01, 0.01), false, Vec3::Zero());
  cfg.dt_safety = 1.0;
  Grains g(dem::contact::HertzMindlin{.youngs_modulus = E, .poisson_ratio = nu, .restitution = 0.9, .friction = 0.5}, cfg);
  g.add_grain(Vec3(0.005 - 1.01 * r, 0.005, 0.005), r, rho, Vec3(v0, 0, 0));
  g.add_grain(Vec3(0.005 + 1.01 * r, 0.005, 0.005), r, rho, Vec3(-v0, 0, 0));
  const double e0 = kinetic(g);
  const double dt = th / 30;
  REQUIRE(dt <= g.stable_dt());  // a step the system itself accepts (dt_safety = 1)
  for (int s = 0; s < 200; ++s) {
    g.step(dt);
    REQUIRE(kinetic(g) <= e0 * (1 + 1e-9));
  }
  const double e1 = kinetic(g);
  CHECK(std::sqrt(e1 / e0) == Approx(0.9).epsilon(0.03));  // restitution realised
  CHECK(g.particles().get<dem::field::Velocity>(0).x() < 0);  // separated
}

TEST_CASE("an unsafe DEM step is refused with a clear error, not run", "[stability][dem]") {
  Grains g(dem::contact::HertzMindlin{}, box(Vec3(0.01, 0.01, 0.01), false));
  g.add_grain(Vec3(0.005, 0.005, 0.005), 2.5e-4, 2500.0);
  CHECK_THROWS_WITH(g.step(10 * g.stable_dt()), Catch::Contains("dt"));
}

TEST_CASE("initial overlaps are resolved without an energy explosion (bounded by the stored elastic energy)",
          "[stability][dem]") {
  const double r = 2.5e-4, rho = 2500.0, E = 5e6, nu = 0.45, delta = 0.2 * 2 * r;  // 20% of a diameter
  const double Es = E / (2 * (1 - nu * nu)), Rs = 0.5 * r;
  const double stored = 8.0 / 15.0 * Es * std::sqrt(Rs) * std::pow(delta, 2.5);
  Grains g(dem::contact::HertzMindlin{.restitution = 0.5}, box(Vec3(0.01, 0.01, 0.01), false, Vec3::Zero()));
  g.add_grain(Vec3(0.005 - r + 0.5 * delta, 0.005, 0.005), r, rho);
  g.add_grain(Vec3(0.005 + r - 0.5 * delta, 0.005, 0.005), r, rho);
  double emax = 0;
  for (int s = 0; s < 2000; ++s) {
    g.step(2e-6);
    REQUIRE(std::isfinite(kinetic(g)));
    emax = std::max(emax, kinetic(g));
  }
  CHECK(emax <= stored * 1.02);
  const double gap = (g.particles().get<dem::field::Position>(1) - g.particles().get<dem::field::Position>(0)).norm();
  CHECK(gap > 2 * r);  // pushed apart
}

TEST_CASE("the overlap watchdog stops a run whose grains interpenetrate beyond the limit", "[stability][dem]") {
  using Pure = CoupledStepper<NoFluid, Grains>;
  const double r = 2.5e-4;
  Grains g(dem::contact::HertzMindlin{}, box(Vec3(0.01, 0.01, 0.01), false, Vec3::Zero()));
  g.add_grain(Vec3(0.005 - 0.9 * r, 0.005, 0.005), r, 2500.0);  // 10 % of a diameter overlap
  g.add_grain(Vec3(0.005 + 0.9 * r, 0.005, 0.005), r, 2500.0);
  Pure sim(NoFluid{}, std::move(g), {}, StepperConfig{.dem_dt = 2e-6});
  const RunResult res = run(sim, 1e-3, [](auto&, const std::string&) {}, Watchdog({.max_overlap_ratio = 0.05}));
  CHECK_FALSE(res.completed);
  CHECK(res.reason.find("overlap") != std::string::npos);
  CHECK(res.steps == 1);
}

TEST_CASE("zero flow and zero gravity: a coupled scene at rest stays exactly at rest", "[stability][coupling]") {
  using Scene = CoupledStepper<StillFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, Drag2>>;
  auto cfg = box(Vec3(0.004, 0.008, 0.004), true, Vec3::Zero());
  Scene sim([] { return StillFluid(UGrid(0.004, 0.008, 0.004, 4, 8, 4), {}, {}, {.acceleration = 0.0}); },
            Grains(dem::contact::HertzMindlin{}, cfg), {}, StepperConfig{.dem_dt = 5e-6, .fluid_dt = 5e-4});
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 4; ++c) sim.grains().add_grain(Vec3(5e-4 + 1e-3 * a, 0.004, 5e-4 + 1e-3 * c), 2.5e-4, 2500.0);
  for (int s = 0; s < 10; ++s) sim.step();
  CHECK(sim.grains().max_speed() == 0.0);
  CHECK(sim.fluid().max_velocity() == 0.0);
}

TEST_CASE("a packed bed in the paper's thinnest wall cells keeps eps above its minimum and the flow finite",
          "[stability][coupling]") {
  using Scene = CoupledStepper<PaperFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, Drag2>>;
  // The paper's wall grading (first cell 5.4e-5 m) in a small box: 3 layers of grains on the floor.
  auto make = [] {
    PaperFluid f(GGrid(0.008, 0.05, 0.004, 4, 150, 2, grid::GeometricStretching{.expansion_ratio = 19.0}), {}, {},
                 {.bulk_velocity = 0.2});
    f.set_laminar(0.2);
    return f;
  };
  Scene sim(make, Grains(dem::contact::HertzMindlin{}, box(Vec3(0.008, 0.05, 0.004), true)), {},
            StepperConfig{.dem_dt = 5e-6, .fluid_dt = 2e-4});
  const double a = 5.05e-4;
  for (int l = 0; l < 3; ++l)
    for (int i = 0; i < 15; ++i)
      for (int k = 0; k < 7; ++k) sim.grains().add_grain(Vec3((i + 0.5) * a, 2.5e-4 + l * a, (k + 0.5) * a), 2.5e-4, 2500.0);
  Watchdog dog;
  for (int s = 0; s < 10; ++s) {
    sim.step();
    dog(sim);
  }
  const auto& eps = sim.coupling().void_fraction();
  CHECK(*std::min_element(eps.eps.begin(), eps.eps.end()) >= eps.minimum);
  CHECK(eps.clamped_volume < 1e-3 * 315 * 6.54e-11);  // (almost) nothing clamped: the kernel spreads the bed
  CHECK(sim.fluid().max_velocity() < 1.0);
  CHECK(sim.grains().max_speed() < 0.2);
}

TEST_CASE("grains four times larger than the cells around them: finite, volume conserved, momentum returned",
          "[stability][coupling]") {
  using Scene = CoupledStepper<StillFluid, Grains, cp::TwoWay<cp::voidfraction::Divided, Drag2>>;
  // Cells of 0.5 mm, grains of 2 mm falling through still water.
  Scene sim([] { return StillFluid(UGrid(0.008, 0.016, 0.008, 16, 32, 16), {}, {}, {.acceleration = 0.0}); },
            Grains(dem::contact::HertzMindlin{}, box(Vec3(0.008, 0.016, 0.008), true)), {},
            StepperConfig{.dem_dt = 2e-5, .fluid_dt = 2e-4});
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 2; ++c) sim.grains().add_grain(Vec3(0.002 + 0.004 * a, 0.01, 0.002 + 0.004 * c), 1e-3, 2500.0);
  Watchdog dog;
  for (int s = 0; s < 40; ++s) {
    sim.step();
    dog(sim);
  }
  double solid = 0;
  const auto& vf = sim.coupling().void_fraction();
  for (std::size_t c = 0; c < vf.solid.size(); ++c) solid += vf.solid[c];
  CHECK(solid == Approx(4 * 4.0 / 3.0 * M_PI * 1e-9).epsilon(1e-12));
  CHECK(sim.grains().max_speed() < 0.5);
  CHECK(sim.fluid().max_velocity() < 0.5);
}

TEST_CASE("grains crossing the periodic boundary and leaving through the outflow every step stay finite and push the water along",
          "[stability][coupling]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>>;
  using Scene = CoupledStepper<StillFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  auto cfg = box(Vec3(0.01, 0.02, 0.01), false, Vec3::Zero());
  cfg.domain.periodic = {false, false, true};
  cfg.outflow = {.enabled = true, .axis = 0, .position = 0.01};
  cfg.allow_unsafe_dt = true;  // dilute stream: no contacts
  Scene sim([] { return StillFluid(UGrid(0.01, 0.02, 0.01, 10, 20, 10), {}, {}, {.acceleration = 0.0}); },
            Grains(dem::contact::HertzMindlin{}, cfg), {}, StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
  // A stream of fast grains: some cross z = 0 (periodic) and x = Lx (outflow) during every interval.
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 5; ++b)
      sim.grains().add_grain(Vec3(0.0095 - 1e-3 * a, 0.008 + 1e-3 * b, 0.0097), 2.5e-4, 2500.0, Vec3(0.8, 0.0, 0.3));
  double px = 0;
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    px += sim.grains().particles().get<dem::field::Mass>(i) * sim.grains().particles().get<dem::field::Velocity>(i)[0];
  Watchdog dog;
  for (int s = 0; s < 5; ++s) {
    sim.step();
    dog(sim);
  }
  REQUIRE(sim.grains().outflow().size() > 0);  // grains left during the intervals
  // The leavers' drag impulses reached the fluid too: it moves along, never faster than the
  // momentum the grains brought.
  double fx = 0;
  const auto& g = sim.fluid().grid();
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) fx += sim.fluid().u()(i, j, k) * g.dx() * g.dy(j) * g.dz() * 1000.0;
  double remaining = 0;
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    remaining += sim.grains().particles().get<dem::field::Mass>(i) * sim.grains().particles().get<dem::field::Velocity>(i)[0];
  CHECK(fx > 0.0);
  CHECK(fx + remaining < px);
}

TEST_CASE("fluid steps at the CFL limit stay bounded; a CFL above 1 is refused", "[stability][fluid]") {
  CHECK_THROWS_WITH((CoupledStepper<StillFluid, NoGrains>([] { return StillFluid(UGrid(0.02, 0.01, 0.01, 8, 8, 8), {}); },
                                                          NoGrains{}, {}, StepperConfig{.cfl = 1.5})),
                    Catch::Contains("stepper.cfl") && Catch::Contains("(0, 1]"));
  using Flow = fluid::ChannelFlow<UGrid, fluid::sgs::None, fluid::forcing::ConstantFlowRate>;
  CoupledStepper<Flow, NoGrains> sim([] {
    Flow f(UGrid(0.04, 0.02, 0.02, 16, 16, 8), {}, {}, {.bulk_velocity = 0.2});
    f.set_turbulent(0.2, 0.012);
    return f;
  }, NoGrains{}, {}, StepperConfig{.cfl = 1.0});
  const double u0 = sim.fluid().max_velocity();
  // The step is chosen from the state at its start; the CFL measured after it may exceed 1 slightly.
  Watchdog dog({.max_cfl = 1.1});
  for (int s = 0; s < 40; ++s) {
    sim.step();
    dog(sim);
  }
  CHECK(sim.fluid().max_velocity() < 2.0 * u0);
  CHECK(sim.fluid().bulk_velocity() == Approx(0.2).epsilon(1e-10));
}

TEST_CASE("a grain exactly on a periodic corner pushes its neighbour across both periodic faces: bounded energy, "
          "momentum kept, both back in the box", "[stability][dem]") {
  const double r = 2.5e-4, rho = 2500.0, E = 5e6, nu = 0.45, L = 0.004, y = 0.002;
  const double delta = 0.1 * 2 * r;                   // overlap, through the corner image only
  const double c = (2 * r - delta) / std::sqrt(2.0);  // along the x-z diagonal
  const double stored = 8.0 / 15.0 * (E / (2 * (1 - nu * nu))) * std::sqrt(0.5 * r) * std::pow(delta, 2.5);
  Grains g(dem::contact::HertzMindlin{.restitution = 0.5}, box(Vec3(L, 0.004, L), false, Vec3::Zero()));
  g.add_grain(Vec3(L, y, L), r, rho);          // exactly on the corner x = hi, z = hi (the image of the origin)
  g.add_grain(Vec3(L - c, y, L - c), r, rho);  // touches it only through the corner image
  double emax = 0;
  for (int s = 0; s < 600; ++s) {  // the contact ends within ~300 steps; they would meet again after ~1200
    g.step(2e-6);
    REQUIRE(std::isfinite(kinetic(g)));
    emax = std::max(emax, kinetic(g));
  }
  CHECK(emax > 0.1 * stored);        // the contact was seen across the corner
  CHECK(emax <= stored * 1.02);      // and released no more than it stored
  g.rebuild_neighbors();             // wraps both into [0, L)
  const auto& q = g.particles();
  const std::size_t ia = q.get<dem::field::GlobalId>(0) == 0 ? 0 : 1;  // re-sorts may have swapped them
  const Vec3 va = q.get<dem::field::Velocity>(ia), vb = q.get<dem::field::Velocity>(1 - ia);
  CHECK((va + vb).norm() <= 1e-12 * va.norm());  // equal masses: momentum conserved
  CHECK(va.x() == Approx(va.z()).epsilon(1e-9));  // pushed apart along the diagonal
  CHECK(va.y() == 0.0);
  CHECK(va.x() > 0.0);                            // the corner grain moves into the box from the origin
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3 x = q.get<dem::field::Position>(i);
    CHECK((x.x() >= 0.0 && x.x() < L && x.z() >= 0.0 && x.z() < L));
    CHECK(x.y() == y);
  }
  Vec3 d = q.get<dem::field::Position>(1) - q.get<dem::field::Position>(0);
  d.x() -= L * std::round(d.x() / L), d.z() -= L * std::round(d.z() / L);
  CHECK(d.norm() > 2 * r);  // separated (shortest image)
}

TEST_CASE("a grain touching two walls at once (floor and side wall, pushed into the corner) comes to rest in it "
          "with bounded overlaps; a grain squeezed between floor and lid stays put", "[stability][dem]") {
  const double r = 2.5e-4, rho = 2500.0;
  {
    dem::SystemConfig cfg;
    cfg.domain.hi = Vec3(0.004, 0.004, 0.004);
    cfg.domain.periodic = {false, false, true};
    cfg.gravity = Vec3(-9.81, -9.81, 0.0) / std::sqrt(2.0);  // into the corner
    cfg.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall{Vec3::Zero(), Vec3::UnitX(), Vec3::Zero()}};
    Grains g(dem::contact::HertzMindlin{}, cfg);
    g.add_grain(Vec3(0.95 * r, 0.95 * r, 0.002), r, rho);  // 5 % of its radius into each wall
    double worst = 0;
    for (int s = 0; s < 20000; ++s) {
      g.step(5e-6);
      REQUIRE(std::isfinite(kinetic(g)));
      if (s > 0) worst = std::max(worst, g.max_overlap_ratio());
    }
    const Vec3 x = g.particles().get<dem::field::Position>(0);
    CHECK(worst <= 0.025 + 1e-12);           // never deeper than where it started (5 % of r = 2.5 % of d)
    CHECK(g.max_speed() < 1e-4);             // at rest
    CHECK(x.x() == Approx(x.y()).epsilon(1e-6));  // symmetric: the same overlap with both walls
    CHECK(x.x() > 0.995 * r);                // the static overlap under its weight only
    CHECK(x.x() < r);                        // still touching both
    CHECK(x.z() == Approx(0.002).margin(1e-9));
  }
  {
    auto cfg = box(Vec3(0.004, 0.96 * 2 * r, 0.004), true, Vec3::Zero());  // a gap 4 % narrower than the grain
    Grains g(dem::contact::HertzMindlin{}, cfg);
    g.add_grain(Vec3(0.002, 0.96 * r, 0.002), r, rho);
    for (int s = 0; s < 4000; ++s) g.step(5e-6);
    const Vec3 x = g.particles().get<dem::field::Position>(0);
    CHECK(g.max_speed() < 1e-9);  // the two walls' forces cancel (to the round-off of the gap's midpoint)
    CHECK((x - Vec3(0.002, 0.96 * r, 0.002)).norm() < 1e-12);
  }
}

TEST_CASE("a fluid cell fully packed (eps at its floor) for 100 intervals: eps held at the minimum, flow and grains bounded",
          "[stability][coupling]") {
  using Flow = fluid::ChannelFlow<UGrid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient>;
  using Scene = CoupledStepper<Flow, Grains, cp::TwoWay<cp::voidfraction::Centre, Drag2>>;
  // 1 mm grains on the floor of 0.5 mm cells, each grain's whole volume (4x its cell) in its centre cell.
  const double r = 5e-4, a = 0.05;  // driving acceleration, m/s^2
  Scene sim([&] { return Flow(UGrid(0.004, 0.004, 0.004, 8, 8, 8), {}, {}, {.acceleration = a}); },
            Grains(dem::contact::HertzMindlin{}, box(Vec3(0.004, 0.004, 0.004), true)), {},
            StepperConfig{.dem_dt = 1e-5, .fluid_dt = 1e-3});
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) sim.grains().add_grain(Vec3((i + 0.5) * 2 * r, 1.001 * r, (k + 0.5) * 2 * r), r, 2500.0);
  Watchdog dog;
  for (int s = 0; s < 100; ++s) {
    sim.step();
    dog(sim);
    const auto& vf = sim.coupling().void_fraction();
    REQUIRE(*std::min_element(vf.eps.begin(), vf.eps.end()) == vf.minimum);  // packed cells sit at the floor
    REQUIRE(vf.clamped_volume > 0.0);
  }
  // The free fluid could not go faster than the drive alone over 0.1 s; the grains stay on the floor.
  CHECK(sim.fluid().max_velocity() < a * sim.time());
  CHECK(sim.grains().max_speed() < 0.01);
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    CHECK(sim.grains().particles().get<dem::field::Position>(i).y() == Approx(r).epsilon(0.01));
}

TEST_CASE("a CFL spike from a velocity burst: the adaptive step shrinks at once and stays bounded; with a fixed step "
          "the watchdog stops the run with the CFL named", "[stability][fluid]") {
  auto make = [] {
    StillFluid f(UGrid(0.04, 0.02, 0.02, 16, 16, 8), {});
    f.set_laminar(0.2);
    return f;
  };
  CoupledStepper<StillFluid, NoGrains> sim(make, NoGrains{}, {}, StepperConfig{.cfl = 0.5});
  for (int s = 0; s < 5; ++s) sim.step();
  const double dt_calm = sim.last_dt();
  sim.fluid().set_laminar(2.0);  // a burst: ten times the velocity, at once
  const double u_burst = sim.fluid().max_velocity();
  Watchdog dog({.max_cfl = 0.55});
  for (int s = 0; s < 20; ++s) {
    sim.step();
    dog(sim);  // throws (fails the case) if a step ran above CFL 0.55
    if (s == 0) CHECK(sim.last_dt() < 0.11 * dt_calm);
    REQUIRE(sim.fluid().max_velocity() <= u_burst * (1 + 1e-9));  // decays, never grows
  }
  CHECK(sim.fluid().max_divergence() < 1e-9);

  CoupledStepper<StillFluid, NoGrains> fixed(make, NoGrains{}, {}, StepperConfig{.fluid_dt = dt_calm});
  for (int s = 0; s < 5; ++s) fixed.step();
  fixed.fluid().set_laminar(2.0);
  const RunResult res = run(fixed, 1.0, [](auto&, const std::string&) {}, Watchdog{});
  CHECK_FALSE(res.completed);
  CHECK(res.reason.find("CFL") != std::string::npos);
  CHECK(res.steps == 6);  // stopped after the first step at the burst
}

TEST_CASE("the DEM step changed at every step (5 and 1.7 us alternating): total energy never grows, the heap settles",
          "[stability][dem]") {
  const double r = 2.5e-4, rho = 2500.0, g = 9.81;
  Grains gr(dem::contact::HertzMindlin{}, box(Vec3(0.004, 0.01, 0.004), true));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        gr.add_grain(Vec3(0.0014 + 2.4 * r * i + 1e-5 * j, 0.002 + 2.4 * r * j, 0.0014 + 2.4 * r * k), r, rho);
  auto energy = [&] {
    double e = gr.kinetic_energy();
    for (std::size_t i = 0; i < gr.size(); ++i)
      e += gr.particles().get<dem::field::Mass>(i) * g * gr.particles().get<dem::field::Position>(i).y();
    return e;
  };
  const double e0 = energy(), scale = e0;
  double worst = 0;
  for (int s = 0; s < 30000; ++s) {
    gr.step(s % 2 == 0 ? 5e-6 : 1.7e-6);
    REQUIRE(energy() <= e0 + 1e-9 * scale);
    worst = std::max(worst, gr.max_overlap_ratio());
  }
  CHECK(worst < 0.05);
  CHECK(gr.max_speed() < 0.01);
  for (std::size_t i = 0; i < gr.size(); ++i) CHECK(gr.particles().get<dem::field::Position>(i).y() < 0.002);  // fell
}

TEST_CASE("400 grains leaving through the outflow in one sub-step are all recorded and removed; "
          "the scene runs on empty", "[stability][coupling]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>>;
  using Scene = CoupledStepper<StillFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double L = 0.012, r = 1e-4, rho = 2500.0;
  auto cfg = box(Vec3(L, L, L), false, Vec3::Zero());
  cfg.domain.periodic = {false, false, true};
  cfg.outflow = {.enabled = true, .axis = 0, .position = 0.01};
  cfg.allow_unsafe_dt = true;  // no contacts: the grains never touch
  Scene sim([&] { return StillFluid(UGrid(L, L, L, 8, 8, 8), {}, {}, {.acceleration = 0.0}); },
            Grains(dem::contact::HertzMindlin{}, cfg), {}, StepperConfig{.dem_dt = 5e-6, .fluid_dt = 1e-4});
  // A 20 x 20 sheet 1 um before the face at 1 m/s (5 um per sub-step), and 3 grains at rest exactly on it.
  const double pitch = L / 20;
  for (int j = 0; j < 20; ++j)
    for (int k = 0; k < 20; ++k)
      sim.grains().add_grain(Vec3(0.01 - 1e-6, (j + 0.5) * pitch, (k + 0.5) * pitch), r, rho, Vec3(1.0, 0, 0));
  for (int k = 0; k < 3; ++k) sim.grains().add_grain(Vec3(0.01, pitch, (4 * k + 3) * pitch), r, rho);  // between rows
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  Watchdog dog;
  sim.step();
  dog(sim);
  const auto& out = sim.grains().outflow();
  REQUIRE(out.size() == 400);  // all of them, in the first sub-step of the interval
  CHECK(out.total_mass() == Approx(400 * m).epsilon(1e-12));
  CHECK(std::all_of(out.times.begin(), out.times.end(), [&](double t) { return t == out.times.front(); }));
  CHECK(out.times.front() == Approx(5e-6).epsilon(1e-12));
  CHECK(sim.grains().size() == 3);  // a centre exactly on the face has not crossed it
  for (int s = 0; s < 20; ++s) {
    sim.step();
    dog(sim);
  }
  // The three on the face leave too once the water the sheet set moving nudges them across:
  // every grain is either in the scene or recorded, once, with its mass.
  CHECK(sim.grains().size() + out.size() == 403);
  CHECK(out.total_mass() + static_cast<double>(sim.grains().size()) * m == Approx(403 * m).epsilon(1e-12));
  std::vector<std::uint64_t> ids = out.ids;
  std::sort(ids.begin(), ids.end());
  CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
  CHECK(sim.grains().max_speed() < 1e-3);   // the ones at rest only feel the water the sheet set moving
  CHECK(sim.fluid().max_velocity() < 1.0);  // never faster than the grains that pushed it
  CHECK(sim.fluid().max_velocity() > 0.0);
}

TEST_CASE("a thousand-to-one ratio of the largest to the smallest cell: laminar flow stays Poiseuille, divergence-free "
          "and at its flow rate", "[stability][fluid]") {
  using Flow = fluid::ChannelFlow<GGrid, fluid::sgs::None, fluid::forcing::ConstantFlowRate>;
  const double ub = 0.05;
  CoupledStepper<Flow, NoGrains> sim([&] {
    Flow f(GGrid(0.3, 0.02, 0.15, 8, 64, 4, grid::GeometricStretching{.expansion_ratio = 40.0}), {}, {},
           {.bulk_velocity = ub});
    f.set_laminar(ub);
    return f;
  }, NoGrains{}, {}, StepperConfig{.cfl = 0.5});
  const auto& g = sim.fluid().grid();
  double lo = 1e300, hi = 0;
  for (int j = 0; j < g.ny(); ++j) lo = std::min(lo, g.dy(j)), hi = std::max(hi, g.dy(j));
  hi = std::max({hi, g.dx(), g.dz()});
  REQUIRE(hi / lo >= 1000.0);
  Watchdog dog;
  for (int s = 0; s < 40; ++s) {
    sim.step();
    dog(sim);
  }
  CHECK(sim.fluid().bulk_velocity() == Approx(ub).epsilon(1e-10));
  CHECK(sim.fluid().max_velocity() <= 1.5 * ub * 1.01);
  CHECK(sim.fluid().max_divergence() * lo / ub < 1e-10);
  double worst = 0;  // against Poiseuille, cell by cell
  for (int j = 0; j < g.ny(); ++j) {
    const double e = g.yc(j) / (0.5 * g.ly()) - 1.0;
    worst = std::max(worst, std::abs(sim.fluid().u()(0, j, 0) - 1.5 * ub * (1 - e * e)));
  }
  CHECK(worst < 0.01 * ub);
}

namespace {
// The bed examples' hold (examples/common/example_support.hpp, scale_grain_inertia): mass and
// inertia times `factor`, the grains stopped.
void scale_inertia(Grains& g, double factor) {
  auto& pa = g.particles();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    pa.get<dem::field::Mass>(i) *= factor;
    pa.get<dem::field::Inertia>(i) *= factor;
    pa.get<dem::field::Velocity>(i).setZero();
    pa.get<dem::field::Omega>(i).setZero();
  }
}
std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("a flow switched on at once over a settled bed (with and without the hold): grains and water finite, "
          "no grain faster than the flow, the flow rate held", "[stability][coupling]") {
  using Scene = CoupledStepper<RateFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, Drag2>>;
  const double L = 0.008, H = 0.008, W = 0.004, r = 2.4e-4, rho = 2500.0, ub = 0.25;
  const Vec3 g(0, -9.81, 0);
  const bool hold = GENERATE(false, true);
  CAPTURE(hold);
  // Water at rest (flow rate held at 0), two layers of 0.48 mm glass grains, 16 x 8 each, settled.
  Scene sim([&] { return RateFluid(UGrid(L, H, W, 8, 16, 4), {}, {}, {}); },
            Grains(dem::contact::HertzMindlin{}, box(Vec3(L, H, W), true, g)), {},
            StepperConfig{.dem_dt = 5e-6, .fluid_dt = 2e-4});
  for (int l = 0; l < 2; ++l)
    for (int i = 0; i < 16; ++i)
      for (int k = 0; k < 8; ++k)
        sim.grains().add_grain(Vec3((i + 0.5 + 0.25 * l) * 5e-4, r + 1e-5 + l * 4.6e-4, (k + 0.5 + 0.25 * l) * 5e-4), r, rho);
  Watchdog dog;
  for (int s = 0; s < 150; ++s) {  // 0.03 s
    sim.step();
    dog(sim);
  }
  auto& gr = sim.grains();
  REQUIRE(gr.size() == 256);
  REQUIRE(gr.max_speed() < 2e-3);  // at rest; the water only stirred by their settling
  REQUIRE(sim.fluid().max_velocity() < 0.02 * ub);
  // The developed laminar flow, everywhere at once (through the bed too), its flow rate held.
  sim.fluid().set_laminar(ub);
  sim.fluid().set_target_bulk_velocity(ub);
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  double worst_grain = 0, worst_fluid = 0, worst_ke = 0;
  auto bounded = [&](int steps) {
    for (int s = 0; s < steps; ++s) {
      sim.step();
      dog(sim);
      worst_grain = std::max(worst_grain, gr.max_speed());
      worst_fluid = std::max(worst_fluid, sim.fluid().max_velocity());
      double ke = 0;  // translational, with the grains' true mass (not the hold's)
      for (std::size_t i = 0; i < gr.size(); ++i) ke += 0.5 * m * gr.particles().get<dem::field::Velocity>(i).squaredNorm();
      worst_ke = std::max(worst_ke, ke);
      REQUIRE(std::isfinite(sim.fluid().bulk_velocity()));
    }
  };
  if (hold) {  // frozen (mass x 1e5, gravity off) while the through-flow adjusts, then released at rest
    scale_inertia(gr, 1e5);
    gr.set_gravity(Vec3::Zero());
    std::vector<Vec3> x0;
    for (std::size_t i = 0; i < gr.size(); ++i) x0.push_back(gr.particles().get<dem::field::Position>(i));
    bounded(100);  // 0.02 s
    double moved = 0;
    for (std::size_t i = 0; i < gr.size(); ++i) moved = std::max(moved, (gr.particles().get<dem::field::Position>(i) - x0[i]).norm());
    CHECK(moved < 1e-3 * r);  // held in place
    CHECK(worst_grain < 1e-3);
    scale_inertia(gr, 1e-5);
    gr.set_gravity(g);
  }
  bounded(250);  // 0.05 s released
  CAPTURE(worst_grain, worst_fluid, worst_ke);
  CHECK(sim.fluid().bulk_velocity() == Approx(ub).epsilon(1e-8));
  CHECK(worst_fluid < 2.0 * ub);                  // laminar peak 1.5 ub; the bed only slows the water
  CHECK(worst_grain < worst_fluid);               // no grain faster than the water that drives it
  CHECK(worst_ke < 256 * 0.5 * m * ub * ub);      // below every grain at the bulk velocity
  CHECK(gr.size() == 256);
  double lowest = H, highest = 0;  // still in the channel, none through the floor
  for (std::size_t i = 0; i < gr.size(); ++i) {
    const double y = gr.particles().get<dem::field::Position>(i).y();
    lowest = std::min(lowest, y), highest = std::max(highest, y);
  }
  CHECK(lowest > 0.9 * r);
  CHECK(highest < 0.5 * H);
}

TEST_CASE("a restart at the end of a coupling interval that rebuilt the neighbour list and removed grains through "
          "the outflow continues bit-identically (the whole saved state equal byte for byte)", "[stability][coupling][checkpoint]") {
  // The whole-scene restart of tests/coupling is of sedimenting grains without contacts; this
  // one carries contact and wall histories, re-sorts, removals, the added mass's sampler and
  // an adaptive interval across the restart.
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Scene = CoupledStepper<RateFluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double L = 0.012, H = 0.006, W = 0.004, r = 2.4e-4, rho = 2500.0;
  auto cfg = box(Vec3(L, H, W), true);
  cfg.domain.periodic = {false, false, true};
  cfg.outflow = {.enabled = true, .axis = 0, .position = 0.0105};
  cfg.resort_interval = 50;
  // Adaptive fluid interval (CFL), a flow dragging a sliding, colliding sheet of grains into the outflow.
  const StepperConfig sc{.dem_dt = 5e-6, .fluid_dt = 0.0, .cfl = 0.5, .max_fluid_dt = 4e-4};
  auto make = [&] {
    RateFluid f(UGrid(L, H, W, 12, 12, 4), {}, {}, {.bulk_velocity = 0.15});
    f.set_laminar(0.15);
    return f;
  };
  Scene a(make, Grains(dem::contact::HertzMindlin{}, cfg), {}, sc);
  for (int l = 0; l < 2; ++l)
    for (int i = 0; i < 18; ++i)
      for (int k = 0; k < 8; ++k)
        a.grains().add_grain(Vec3(1e-3 + (i + 0.25 * l) * 5e-4, r + 2e-6 + l * 4.7e-4, (k + 0.5 + 0.25 * l) * 5e-4), r, rho,
                             Vec3(0.3 - 0.01 * i, 0.0, 0.0));
  // Step to the end of an interval in which the neighbour list was rebuilt and grains left.
  Watchdog dog;
  int at = -1;
  for (int s = 0; s < 400 && at < 0; ++s) {
    const auto rebuilds = a.grains().rebuild_count();
    const auto left = a.grains().outflow().size();
    a.step();
    dog(a);
    if (a.grains().rebuild_count() > rebuilds && a.grains().outflow().size() > left && left > 0) at = s;
  }
  REQUIRE(at >= 0);
  REQUIRE(a.grains().contact_count() > 0);  // enduring contacts: their histories are carried
  const auto dir = std::filesystem::temp_directory_path();
  const auto saved = dir / "lesdem_stability_restart.ckpt";
  io::save_checkpoint(saved, a);
  for (int s = 0; s < 60; ++s) a.step();
  Scene b(make, Grains(dem::contact::HertzMindlin{}, cfg), {}, sc);  // built empty: everything from the file
  io::load_checkpoint(saved, b);
  for (int s = 0; s < 60; ++s) b.step();
  CAPTURE(at, a.grains().outflow().size(), a.grains().rebuild_count());
  CHECK(a.grains().outflow().size() > 0);
  CHECK(a.time() == b.time());
  CHECK(a.last_dt() == b.last_dt());
  CHECK(a.grains().rebuild_count() == b.grains().rebuild_count());
  CHECK(a.grains().outflow().ids == b.grains().outflow().ids);
  CHECK(a.grains().outflow().times == b.grains().outflow().times);
  REQUIRE(a.grains().size() == b.grains().size());
  // Every record of the two scenes (fields, grains, neighbour list, contact and wall histories,
  // coupler's carried state, clocks) equal byte for byte.
  const auto fa = dir / "lesdem_stability_restart_a.ckpt", fb = dir / "lesdem_stability_restart_b.ckpt";
  io::save_checkpoint(fa, a);
  io::save_checkpoint(fb, b);
  CHECK(file_bytes(fa) == file_bytes(fb));
  for (const auto& f : {saved, fa, fb}) std::filesystem::remove(f);
}

// Proved elsewhere (one line each):
//  - stiff drag, response time = dt_fluid / 100, exact relaxation: tests/coupling "stiff drag ..."
//  - dense cloud with k dt_f = 6, mass ratio 2.2, no overshoot: tests/coupling "stiff two-way drag ..."
//  - a settled dense bed stays at rest (no creep): tests/dem "A settled dense bed stays at rest"
//  - a too-large fixed fluid dt is caught by the CFL watchdog before blowing up: tests/coupling "watchdog stops ..."
