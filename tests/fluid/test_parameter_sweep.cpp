// SPDX-License-Identifier: MIT
// Bad-input sweep of the fluid: FluidProperties, the subgrid models, the forcing policies,
// the equations' options (all validated by ChannelFlow's constructor) and ChannelFlow's
// setters and step. Each parameter gets NaN, +-inf, -1, 0, 1e-300, 1e300 (integers -1, 0,
// the largest); the rows say which are refused (a lesdem::Error naming the parameter) and
// which accepted; the aggregates' field counts are checked.
#include <catch2/catch.hpp>

#include <vector>

#include "common/parameter_sweep.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/grid.hpp"

namespace sw = lesdem::test::sweep;
using namespace lesdem::fluid;
using Grid = lesdem::grid::ChannelGrid<>;

namespace {
const Grid kGrid(1.0, 1.0, 1.0, 4, 8, 4);
const FluidProperties kWater{1000.0, 1e-3};
}  // namespace

TEST_CASE("fluid parameter sweep: properties, subgrid models, forcing, equations", "[fluid][sweep]") {
  // density and viscosity > 0, finite (1e-300 and 1e300 are accepted: the step adapts)
  sw::aggregate<FluidProperties>(
      "FluidProperties", kWater, [](const FluidProperties& p) { ChannelFlow<Grid> f(kGrid, p); },
      {sw::real<FluidProperties>("FluidProperties.density", &FluidProperties::density, sw::not_positive),
       sw::real<FluidProperties>("FluidProperties.viscosity", &FluidProperties::viscosity, sw::not_positive)});

  using Sm = sgs::Smagorinsky;
  sw::aggregate<Sm>("sgs::Smagorinsky", Sm{}, [](const Sm& s) { ChannelFlow<Grid, Sm> f(kGrid, kWater, s); },
                    {sw::real<Sm>("Smagorinsky.cs", &Sm::cs, sw::reals & ~sw::tiny),  // (0, 1]
                     sw::real<Sm>("Smagorinsky.a_plus", &Sm::a_plus, sw::not_positive),
                     sw::flag<Sm>("van_driest", &Sm::van_driest)});
  using Wa = sgs::Wale;
  sw::aggregate<Wa>("sgs::Wale", Wa{}, [](const Wa& s) { ChannelFlow<Grid, Wa> f(kGrid, kWater, s); },
                    {sw::real<Wa>("Wale.cw", &Wa::cw, sw::reals & ~sw::tiny)});  // (0, 1]
  sw::check_covered<sgs::None>("sgs::None", 0);

  // a driving velocity or acceleration of either sign; finite
  using Q = forcing::ConstantFlowRate;
  sw::aggregate<Q>("forcing::ConstantFlowRate", Q{}, [](const Q& q) { ChannelFlow<Grid, sgs::None, Q> f(kGrid, kWater, {}, q); },
                   {sw::real<Q>("ConstantFlowRate.bulk_velocity", &Q::bulk_velocity, sw::non_finite)});
  using P = forcing::ConstantPressureGradient;
  sw::aggregate<P>("forcing::ConstantPressureGradient", P{},
                   [](const P& q) { ChannelFlow<Grid, sgs::None, P> f(kGrid, kWater, {}, q); },
                   {sw::real<P>("ConstantPressureGradient.acceleration", &P::acceleration, sw::non_finite)});

  using V = equations::VolumeAveraged;
  using Averaged = ChannelFlow<Grid, sgs::None, P, time::LowStorageRK3<time::ExplicitDiffusion>, poisson::DefaultFft, V>;
  sw::aggregate<V>("equations::VolumeAveraged", V{}, [](const V& v) { Averaged f(kGrid, kWater, {}, {}, v); },
                   {sw::real<V>("VolumeAveraged.tolerance", &V::tolerance, sw::reals & ~sw::tiny),  // (0, 1e-2]
                    sw::integer<V>("VolumeAveraged.max_iterations", &V::max_iterations, sw::integers)});  // [1, 1e6]
  sw::check_covered<equations::Incompressible>("equations::Incompressible", 0);
}

TEST_CASE("fluid parameter sweep: ChannelFlow setters and step", "[fluid][sweep]") {
  using F = ChannelFlow<Grid>;
  sw::calls("ChannelFlow", {
      // bulk velocities of either sign; finite
      sw::real_arg("set_laminar ub", [](double ub) { F f(kGrid, kWater); f.set_laminar(ub); }, sw::non_finite),
      sw::real_arg("ChannelFlow target bulk velocity", [](double ub) { F f(kGrid, kWater); f.set_target_bulk_velocity(ub); },
                   sw::non_finite),
      sw::real_arg("set_turbulent ub", [](double ub) { F f(kGrid, kWater); f.set_turbulent(ub, 0.05); }, sw::non_finite),
      // u_tau > 0; amplitude (of ub) in [0, 10]
      sw::real_arg("set_turbulent u_tau", [](double u) { F f(kGrid, kWater); f.set_turbulent(1.0, u); }, sw::not_positive),
      sw::real_arg("set_turbulent amplitude", [](double a) { F f(kGrid, kWater); f.set_turbulent(1.0, 0.05, a); },
                   sw::not_non_negative | sw::huge),
      sw::real_arg("stable_dt cfl", [](double c) { F f(kGrid, kWater); (void)f.stable_dt(c); }, sw::reals & ~sw::tiny),
      // dt > 0, finite (a step too large for the flow is the watchdog's to catch)
      sw::real_arg("ChannelFlow::step dt", [](double dt) { F f(kGrid, kWater); f.step(dt); }, sw::not_positive),
  });

  using Averaged = ChannelFlow<Grid, sgs::None, forcing::ConstantPressureGradient,
                               time::LowStorageRK3<time::ExplicitDiffusion>, poisson::DefaultFft, equations::VolumeAveraged>;
  const std::size_t cells = 4 * 8 * 4;
  sw::calls("ChannelFlow::set_void_fraction", {
      // each cell's eps in (0, 1]
      sw::real_arg("void fraction of cell 5",
                   [&](double e) { Averaged f(kGrid, kWater); std::vector<double> v(cells, 0.9); v[5] = e; f.set_void_fraction(v, 0.0); },
                   sw::reals & ~sw::tiny),
      // the interval since the previous eps: >= 0 (0 = none), finite
      sw::real_arg("interval since the previous void fraction",
                   [&](double dt) { Averaged f(kGrid, kWater); f.set_void_fraction(std::vector<double>(cells, 0.9), dt); },
                   sw::not_non_negative),
  });
}
