// SPDX-License-Identifier: MIT
// Watchdogs and the run driver: a NaN is caught and located, a CFL violation stops the run
// cleanly with the reason, and the stop hook (final checkpoint) runs.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"
#include "lesdem/stepper/run.hpp"

using namespace lesdem;
using Grid = grid::ChannelGrid<grid::UniformStretching>;
using Fluid = fluid::ChannelFlow<Grid, fluid::sgs::None, fluid::forcing::ConstantFlowRate>;
using Grains = dem::System<dem::contact::HertzMindlin>;

TEST_CASE("watchdog names a non-finite fluid value and its cell", "[stepper][watchdog]") {
  CoupledStepper<Fluid, NoGrains> sim([] { return Fluid(Grid(0.02, 0.01, 0.01, 8, 8, 8), {}); }, NoGrains{}, {},
                                      StepperConfig{.fluid_dt = 1e-3});
  sim.fluid().set_laminar(0.01);
  sim.step();
  sim.fluid().v()(3, 4, 5) = std::numeric_limits<double>::quiet_NaN();
  Watchdog w;
  CHECK_THROWS_WITH(w.check_fluid(sim.fluid(), 1e-3, sim.time()),
                    Catch::Contains("non-finite fluid v") && Catch::Contains("(3, 4, 5)"));
}

TEST_CASE("watchdog stops a run whose fixed step exceeds the CFL limit, and the stop hook runs",
          "[stepper][watchdog][stability]") {
  CoupledStepper<Fluid, NoGrains> sim([] { return Fluid(Grid(0.02, 0.01, 0.01, 8, 8, 8), {}, {}, {.bulk_velocity = 1.0}); },
                                      NoGrains{}, {}, StepperConfig{.fluid_dt = 0.05});  // CFL ~ 20
  sim.fluid().set_laminar(1.0);
  bool stopped = false;
  const RunResult r = run(sim, 1.0, [&](auto&, const std::string&) { stopped = true; }, Watchdog{});
  CHECK_FALSE(r.completed);
  CHECK(stopped);
  CHECK(r.steps == 1);  // caught at the first step, before anything blew up
  CHECK(r.reason.find("CFL") != std::string::npos);
}

TEST_CASE("watchdog names a non-finite grain by its global id", "[stepper][watchdog]") {
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(0.01, 0.01, 0.01);
  cfg.domain.periodic = {true, false, true};
  Grains g(dem::contact::HertzMindlin{}, cfg);
  g.add_grain(Vec3(0.005, 0.005, 0.005), 2.5e-4, 2500.0);
  g.add_grain(Vec3(0.002, 0.005, 0.005), 2.5e-4, 2500.0);
  g.particles().get<dem::field::Velocity>(1)[2] = std::numeric_limits<double>::infinity();
  Watchdog w;
  CHECK_THROWS_WITH(w.check_grains(g, 0.0), Catch::Contains("grain id 1"));
}

TEST_CASE("every() calls an observer at the requested simulated-time interval", "[stepper][watchdog]") {
  CoupledStepper<Fluid, NoGrains> sim([] { return Fluid(Grid(0.02, 0.01, 0.01, 4, 8, 4), {}); }, NoGrains{}, {},
                                      StepperConfig{.fluid_dt = 1e-3});
  int calls = 0;
  run(sim, 0.0205, [](auto&, const std::string&) {}, every(0.005, [&](auto&) { ++calls; }));
  CHECK(calls == 5);  // at t = 1e-3 (first), 5e-3, 10e-3, 15e-3, 20e-3
}

#include <sstream>

#include "lesdem/stepper/describe.hpp"

TEST_CASE("describe prints the resolved policy types, grid and steps", "[stepper][describe]") {
  CoupledStepper<Fluid, NoGrains> sim([] { return Fluid(Grid(0.02, 0.01, 0.01, 4, 8, 4), {}); }, NoGrains{}, {},
                                      StepperConfig{.fluid_dt = 1e-3});
  std::ostringstream os;
  describe(sim, os);
  const std::string s = os.str();
  CHECK(s.find("lesdem::fluid::ChannelFlow<") != std::string::npos);
  CHECK(s.find("ConstantFlowRate") != std::string::npos);
  CHECK(s.find("grains   none") != std::string::npos);
  CHECK(s.find("4 x 8 x 4") != std::string::npos);
  CHECK(s.find("fluid_dt = 0.001 s (fixed)") != std::string::npos);
}
