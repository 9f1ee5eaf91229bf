// SPDX-License-Identifier: MIT
// Bad-input sweep of the coupling: the coupling policy's options, every fluid force's and
// drag closure's parameters, the void-fraction methods (all validated where the scene is
// built: CoupledStepper -> Coupler), the void-fraction field and terminal_velocity. Each
// parameter gets NaN, +-inf, -1, 0, 1e-300, 1e300 (enumerations 7 and -1); the rows say
// which are refused (a lesdem::Error naming the parameter) and which accepted; the
// aggregates' field counts are checked.
#include <catch2/catch.hpp>

#include "common/parameter_sweep.hpp"
#include "common/small_scene.hpp"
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
/// Builds a scene with this coupling policy: the Coupler validates every parameter.
template <class Policy>
void build(const Policy& policy) {
  CoupledStepper<Fluid, Grains, Policy> s([] { return small_fluid(); }, small_grains(), policy,
                                          StepperConfig{.dem_dt = 1e-4, .fluid_dt = 1e-3});
}
// a fraction in the open interval (0, 1), or [0, 1]
constexpr sw::Classes kOpenUnit = sw::reals & ~sw::tiny;
constexpr sw::Classes kClosedUnit = sw::non_finite | sw::negative | sw::huge;
}  // namespace

TEST_CASE("coupling parameter sweep: the coupling policy", "[coupling][sweep]") {
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Policy = cp::TwoWay<cp::voidfraction::Kernel, F>;
  using Base = cp::CouplingPolicy<cp::voidfraction::Kernel, F, true>;
  const Policy valid{};
  sw::run<Policy>("CouplingPolicy", valid, [](const Policy& p) { build(p); },
                  {sw::real<Policy>("coupling.min_void_fraction", &Base::min_void_fraction, kOpenUnit),
                   sw::enumeration<Policy>("coupling.drag_response", &Base::drag_response),
                   sw::enumeration<Policy>("coupling.drag_velocity", &Base::drag_velocity)});
  // void_fraction and forces: their own tables below
  sw::check_covered<Base>("CouplingPolicy", 3 + 2);
  sw::check_covered<Policy>("TwoWay (a CouplingPolicy)", 1);
  sw::check_covered<cp::OneWay<cp::voidfraction::Kernel, F>>("OneWay (a CouplingPolicy)", 1);

  // the void-fraction methods, in a scene
  using K = cp::voidfraction::Kernel;
  sw::aggregate<K>("voidfraction::Kernel", K{}, [](const K& k) { Policy p; p.void_fraction = k; build(p); },
                   {sw::real<K>("voidfraction::Kernel.smoothing", &K::smoothing, sw::reals),  // (0.1, 10]
                    sw::real<K>("voidfraction::Kernel.cutoff", &K::cutoff, sw::reals)});      // [2, 6]
  sw::check_covered<cp::voidfraction::Centre>("voidfraction::Centre", 0);
  sw::check_covered<cp::voidfraction::Divided>("voidfraction::Divided", 0);

  // the forces, in a scene
  using AM = cp::force::AddedMass;
  sw::aggregate<AM>("force::AddedMass", AM{},
                    [](const AM& a) { Policy p; p.forces.get<AM>() = a; build(p); },
                    {sw::real<AM>("force::AddedMass.coefficient", &AM::coefficient, kClosedUnit),  // [0, 2]
                     sw::flag<AM>("grain_acceleration", &AM::grain_acceleration)});
  using G = cp::drag::Gidaspow;
  sw::aggregate<G>("drag::Gidaspow", G{},
                   [](const G& g) { Policy p; p.forces.get<cp::force::Drag<G>>().closure = g; build(p); },
                   {sw::real<G>("drag::Gidaspow.switch_void_fraction", &G::switch_void_fraction, kClosedUnit)});  // [0, 1]
  sw::check_covered<cp::force::Drag<G>>("force::Drag<Closure>", 1 /* closure: the closure's table */);
  sw::check_covered<cp::force::PressureGradient>("force::PressureGradient", 0);
  sw::check_covered<cp::force::ViscousStress>("force::ViscousStress", 0);
  sw::check_covered<cp::force::SaffmanMeiLift>("force::SaffmanMeiLift", 0);
}

TEST_CASE("coupling parameter sweep: drag closures", "[coupling][sweep]") {
  // validated where the scene's forces are (Forces::validated, called by the Coupler)
  using KH = cp::drag::KochHill;
  sw::aggregate<KH>("drag::KochHill", KH{},
                    [](const KH& k) { (void)cp::Forces<cp::force::Drag<KH>>(cp::force::Drag<KH>{k}).validated(); },
                    {sw::real<KH>("drag::KochHill.dense_solid_fraction", &KH::dense_solid_fraction, kOpenUnit)});  // (0, 0.6)
  {
    using Policy = cp::OneWay<cp::voidfraction::Centre, cp::Forces<cp::force::Drag<KH>>>;
    Policy p;
    p.forces.get<cp::force::Drag<KH>>().closure.dense_solid_fraction = 0.7;
    CHECK_THROWS_WITH(build(p), Catch::Contains("drag::KochHill.dense_solid_fraction = 0.7"));
  }
  sw::check_covered<cp::drag::DiFelice>("drag::DiFelice", 0);
  sw::check_covered<cp::drag::Ergun>("drag::Ergun", 0);
  sw::check_covered<cp::drag::WenYu>("drag::WenYu", 0);
  sw::check_covered<cp::drag::SchillerNaumann>("drag::SchillerNaumann", 0);
  sw::check_covered<cp::drag::Stokes>("drag::Stokes", 0);
}

TEST_CASE("coupling parameter sweep: void-fraction field, terminal velocity", "[coupling][sweep]") {
  using E = cp::VoidFractionField;
  sw::aggregate<E>("VoidFractionField", E{}, [](const E& e) { e.validate(); },
                   {sw::real<E>("void_fraction.minimum", &E::minimum, kOpenUnit)},
                   5 /* eps, solid, clamped_volume, fluid_per_solid, band_rows: state */);

  const cp::drag::SchillerNaumann sn;
  auto tv = [&](double d, double rho_p, double rho_f, double nu, double g, double eps) {
    (void)cp::drag::terminal_velocity(sn, d, rho_p, rho_f, nu, g, eps);
  };
  // "terminal velocity": the settling speed would pass 1e4 m/s, or the weight overflows
  sw::calls("terminal_velocity", {
      sw::real_arg("diameter|terminal velocity", [&](double v) { tv(v, 2500, 1000, 1e-6, 9.81, 1); }, sw::not_positive | sw::huge),
      sw::real_arg("grain density|terminal velocity", [&](double v) { tv(5e-4, v, 1000, 1e-6, 9.81, 1); }, sw::reals),
      sw::real_arg("fluid density|grain density|terminal velocity", [&](double v) { tv(5e-4, 2500, v, 1e-6, 9.81, 1); },
                   sw::reals),
      // nu -> 0: the inertial (Newton) limit, finite
      sw::real_arg("viscosity", [&](double v) { tv(5e-4, 2500, 1000, v, 9.81, 1); }, sw::not_positive),
      sw::real_arg("gravity|terminal velocity", [&](double v) { tv(5e-4, 2500, 1000, 1e-6, v, 1); }, sw::not_positive | sw::huge),
      sw::real_arg("terminal_velocity eps", [&](double v) { tv(5e-4, 2500, 1000, 1e-6, 9.81, v); }, kOpenUnit),  // (0, 1]
  });
  {
    cp::drag::Gidaspow bad;
    bad.switch_void_fraction = std::nan("");
    CHECK_THROWS_WITH(cp::drag::terminal_velocity(bad, 5e-4, 2500, 1000, 1e-6, 9.81, 0.9),
                      Catch::Contains("drag::Gidaspow.switch_void_fraction"));
  }
}
