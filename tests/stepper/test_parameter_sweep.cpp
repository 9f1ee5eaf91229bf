// SPDX-License-Identifier: MIT
// Bad-input sweep of the stepper: StepperConfig (validated by CoupledStepper's constructor),
// WatchdogLimits, ProgressOptions, every(), run() and the scene advisor's SceneDescription.
// Each parameter gets NaN, +-inf, -1, 0, 1e-300, 1e300 (integers -1, 0, the largest;
// enumerations 7 and -1); the rows say which are refused (a lesdem::Error naming the
// parameter) and which accepted; the aggregates' field counts are checked.
#include <catch2/catch.hpp>

#include <sstream>

#include "common/parameter_sweep.hpp"
#include "common/small_scene.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/coupling.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/grid.hpp"
#include "lesdem/stepper.hpp"

namespace sw = lesdem::test::sweep;
namespace cp = lesdem::coupling;
using namespace lesdem;

namespace {
using Fluid = test::SmallFluid;
using Grains = test::SmallGrains;
using test::small_fluid;
using test::small_grains;
using Scene = CoupledStepper<Fluid, Grains, cp::OneWay<cp::voidfraction::Centre, cp::Forces<cp::force::Drag<cp::drag::Stokes>>>>;
/// A stand-in for a scene: one unit of time per step.
struct Clock {
  double t = 0;
  long long n = 0;
  double time() const { return t; }
  long long steps() const { return n; }
  void step() { t += 1.0, ++n; }
};
}  // namespace

TEST_CASE("stepper parameter sweep: StepperConfig", "[stepper][sweep]") {
  using C = StepperConfig;
  auto build = [](const C& c) { Scene s([] { return small_fluid(); }, small_grains(), {}, c); };
  // fixed fluid step 1 ms, DEM 0.1 ms: the sub-cycling ratio must lie in [1, 1e7]
  const C fixed{.dem_dt = 1e-4, .fluid_dt = 1e-3};
  sw::aggregate<C>("StepperConfig", fixed, build,
                   {sw::real<C>("stepper.dem_dt|sub-cycling ratio", &C::dem_dt, sw::reals),  // 1e-300, 1e300: the ratio
                    // 0 = adaptive; 1e-300 < dem_dt, 1e300 / dem_dt > 1e7
                    sw::real<C>("stepper.fluid_dt", &C::fluid_dt, sw::reals & ~sw::zero),
                    sw::real<C>("stepper.cfl", &C::cfl, sw::reals & ~sw::tiny),  // (0, 1]
                    sw::real<C>("stepper.max_fluid_dt", &C::max_fluid_dt, sw::not_positive)});
  // adaptive fluid step: the DEM step alone only needs to be > 0, finite; the ratio is
  // checked at each step (a DEM step of 1e-300 s is refused at the first one)
  const C adaptive{.dem_dt = 1e-4};
  sw::run<C>("StepperConfig (adaptive)", adaptive, build,
             {sw::real<C>("stepper.dem_dt", &C::dem_dt, sw::not_positive),
              sw::real<C>("stepper.max_fluid_dt", &C::max_fluid_dt, sw::not_positive)});
  Scene s([] { return small_fluid(); }, small_grains(), {}, C{.dem_dt = 1e-300});
  CHECK_THROWS_WITH(s.step(), Catch::Contains("sub-cycling ratio") && Catch::Contains("<= 1e7"));
}

TEST_CASE("stepper parameter sweep: watchdog, progress, every, run", "[stepper][sweep]") {
  using W = WatchdogLimits;
  sw::aggregate<W>("WatchdogLimits", W{}, [](const W& w) { Watchdog d(w); },
                   {sw::real<W>("watchdog.max_cfl", &W::max_cfl, sw::not_positive),
                    sw::real<W>("watchdog.max_overlap_ratio", &W::max_overlap_ratio, sw::not_positive),
                    sw::integer<W>("watchdog.every", &W::every, sw::negative | sw::zero)});

  using P = ProgressOptions;
  std::ostringstream out;
  sw::aggregate<P>("ProgressOptions", P{}, [&](const P& p) { ProgressReporter r(out, 0.0, 1.0, "sweep", p); },
                   {sw::enumeration<P>("progress.mode", &P::mode),
                    // 0 = a line at every update; 1e300 = none
                    sw::real<P>("progress.terminal_interval_s", &P::terminal_interval_s, sw::not_non_negative),
                    sw::real<P>("progress.plain_interval_s", &P::plain_interval_s, sw::not_non_negative)});

  auto noop = [](Clock&) {};
  sw::Call t_end = sw::real_arg("run t_end", [&](double t) { Clock c; (void)run(c, t, [](Clock&, const std::string&) {}); },
                                sw::non_finite);
  t_end.tried &= ~sw::huge;  // a far end time is a long run, not a bad value
  sw::calls("stepper", {
      sw::real_arg("every.interval", [&](double v) { (void)every(v, noop); }, sw::not_positive),
      sw::real_arg("every.first", [&](double v) { (void)every(1.0, noop, v); }, sw::non_finite),
      t_end,
  });
}

TEST_CASE("stepper parameter sweep: scene advisor", "[stepper][sweep]") {
  using S = SceneDescription;
  // "terminal velocity": the settling speed the advisor computes would pass 1e4 m/s, or the
  // weight overflows
  sw::aggregate<S>(
      "SceneDescription", S{}, [](const S& s) { (void)advise(s); },
      {sw::real<S>("grain_diameter|terminal velocity", &S::grain_diameter, sw::not_positive | sw::huge),
       sw::real<S>("grain_density|terminal velocity", &S::grain_density, sw::not_positive | sw::huge),
       sw::real<S>("fluid_density|terminal velocity", &S::fluid_density, sw::not_positive | sw::tiny),
       sw::real<S>("viscosity", &S::viscosity, sw::not_positive),  // nu -> 0: the inertial limit
       sw::real<S>("gravity|terminal velocity", &S::gravity, sw::not_non_negative | sw::huge),
       sw::real<S>("friction_velocity", &S::friction_velocity, sw::not_non_negative),
       // 0 = not known
       sw::real<S>("min_cell_size", &S::min_cell_size, sw::not_non_negative),
       sw::real<S>("max_cell_size", &S::max_cell_size, sw::not_non_negative),
       sw::real<S>("fluid_dt", &S::fluid_dt, sw::not_non_negative),
       sw::real<S>("dem_dt", &S::dem_dt, sw::not_non_negative),
       sw::flag<S>("grid_bound_void_fraction", &S::grid_bound_void_fraction),
       sw::flag<S>("has_added_mass", &S::has_added_mass),
       sw::flag<S>("has_lift", &S::has_lift),
       sw::flag<S>("has_pressure_gradient", &S::has_pressure_gradient)});
}
