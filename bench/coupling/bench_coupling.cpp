// SPDX-License-Identifier: MIT
// Coupling kernels per grain (interpolation, each void-fraction method, force evaluation)
// and the stepper's overhead: a pure LES / pure DEM through CoupledStepper against the bare
// solver, and a coupled interval against its fluid and DEM parts.
#include <benchmark/benchmark.h>

#include <random>

#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/force/viscous_stress.hpp"
#include "lesdem/coupling/interpolation.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/divided.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/coupling/void_fraction_field.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/sgs/wale.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

namespace ld = lesdem;
namespace cp = lesdem::coupling;
using Grid = ld::grid::ChannelGrid<ld::grid::GeometricStretching>;
using Fluid = ld::fluid::ChannelFlow<Grid, ld::fluid::sgs::Wale, ld::fluid::forcing::ConstantFlowRate>;
using Grains = ld::dem::System<ld::dem::contact::HertzMindlin>;
using PaperForces = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>, cp::force::PressureGradient,
                               cp::force::ViscousStress, cp::force::AddedMass>;

namespace {
// A 0.06 x 0.05 x 0.04 m channel section at the paper's resolution class (30 x 64 x 40).
Grid bench_grid() { return Grid(0.06, 0.05, 0.04, 30, 64, 40, ld::grid::GeometricStretching{.expansion_ratio = 19.0}); }
Fluid make_fluid() {
  Fluid f(bench_grid(), {1000.0, 1e-6}, {}, {.bulk_velocity = 0.294});
  f.set_turbulent(0.294, 0.0168);
  return f;
}
// n grains in a loose bed near the bottom wall (random, no overlap check: kernels only).
std::vector<ld::Vec3> bed_positions(std::size_t n, const Grid& g) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ld::Vec3> x(n);
  for (auto& p : x) p = ld::Vec3(u(rng) * g.lx(), 2.5e-4 + u(rng) * 4e-3, u(rng) * g.lz());
  return x;
}
Grains make_bed(std::size_t n, const Grid& g) {
  ld::dem::SystemConfig cfg;
  cfg.domain.hi = ld::Vec3(g.lx(), g.ly(), g.lz());
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(g.ly())};
  Grains gr(ld::dem::contact::HertzMindlin{}, cfg);
  // A lattice bed (no initial overlaps), 0.52 mm spacing.
  const double a = 5.2e-4;
  const int nx = static_cast<int>(g.lx() / a), nz = static_cast<int>(g.lz() / a);
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = static_cast<int>(i % nx), iz = static_cast<int>((i / nx) % nz), iy = static_cast<int>(i / (nx * nz));
    gr.add_grain(ld::Vec3((ix + 0.5) * a, 2.6e-4 + iy * a, (iz + 0.5) * a), 2.5e-4, 2500.0);
  }
  return gr;
}
}  // namespace

static void BM_coupling_interpolate(benchmark::State& state) {
  const Fluid f = make_fluid();
  const auto x = bed_positions(static_cast<std::size_t>(state.range(0)), f.grid());
  for (auto _ : state) {
    double s = 0;
    for (const auto& p : x)
      s += cp::interpolate(f.grid(), f.u(), cp::u_face, p) + cp::interpolate(f.grid(), f.v(), cp::v_face, p) +
           cp::interpolate(f.grid(), f.w(), cp::w_face, p);
    benchmark::DoNotOptimize(s);
  }
  state.counters["grains/s"] = benchmark::Counter(static_cast<double>(x.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_coupling_interpolate)->Arg(1000)->Arg(40000);

template <class Method>
static void BM_coupling_voidfraction(benchmark::State& state) {
  const Grid g = bench_grid();
  const auto x = bed_positions(static_cast<std::size_t>(state.range(0)), g);
  cp::GrainWeights w;
  cp::VoidFractionField eps;
  for (auto _ : state) {
    w.build(Method{}, g, x.size(), [&](std::size_t i) { return x[i]; }, [](std::size_t) { return 2.5e-4; });
    eps.update(g, w, [](std::size_t) { return 6.54e-11; });
    benchmark::DoNotOptimize(eps.eps.data());
  }
  state.counters["grains/s"] = benchmark::Counter(static_cast<double>(x.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["weights/grain"] = static_cast<double>(w.entries()) / static_cast<double>(x.size());
}
BENCHMARK_TEMPLATE(BM_coupling_voidfraction, cp::voidfraction::Centre)->Arg(1000)->Arg(40000);
BENCHMARK_TEMPLATE(BM_coupling_voidfraction, cp::voidfraction::Divided)->Arg(1000)->Arg(40000);
BENCHMARK_TEMPLATE(BM_coupling_voidfraction, cp::voidfraction::Kernel)->Arg(1000)->Arg(40000);

static void BM_coupling_forces(benchmark::State& state) {
  const PaperForces forces;
  cp::FluidSample s;
  s.velocity = ld::Vec3(0.2, 0.01, 0.0), s.void_fraction = 0.6;
  const cp::GrainSample g{ld::Vec3(0.05, 0.0, 0.0), 5e-4, 1.636e-7};
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    auto f = forces.evaluate(s, g);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_coupling_forces);

// The stepper adds nothing to a pure LES or a pure DEM: compare with the bare solvers.
static void BM_stepper_pure_les(benchmark::State& state) {
  ld::CoupledStepper<Fluid, ld::NoGrains> sim([] { return make_fluid(); }, ld::NoGrains{}, {}, ld::StepperConfig{.fluid_dt = 1e-3});
  for (auto _ : state) sim.step();
}
static void BM_fluid_bare_step(benchmark::State& state) {
  Fluid f = make_fluid();
  for (auto _ : state) f.step(1e-3);
}
BENCHMARK(BM_stepper_pure_les)->Unit(benchmark::kMillisecond)->Name("BM_stepper_pure_les/small");
BENCHMARK(BM_fluid_bare_step)->Unit(benchmark::kMillisecond)->Name("BM_stepper_bare_fluid/small");

static void BM_stepper_pure_dem(benchmark::State& state) {
  const Grid g = bench_grid();
  ld::CoupledStepper<ld::NoFluid, Grains> sim(ld::NoFluid{}, make_bed(static_cast<std::size_t>(state.range(0)), g), {},
                                             ld::StepperConfig{.dem_dt = 5e-6});
  for (auto _ : state) sim.step();
  state.counters["particle-steps/s"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
static void BM_dem_bare_step(benchmark::State& state) {
  Grains gr = make_bed(static_cast<std::size_t>(state.range(0)), bench_grid());
  for (auto _ : state) gr.step(5e-6);
  state.counters["particle-steps/s"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_stepper_pure_dem)->Arg(1000)->Arg(20000);
BENCHMARK(BM_dem_bare_step)->Name("BM_stepper_bare_dem")->Arg(1000)->Arg(20000)->Arg(40000);

// The DEM sub-step inside a coupled interval (the paper's forces, two-way, Kernel): the
// coupler's explicit forces and implicit two-way drag in every half kick, against
// BM_stepper_bare_dem at the same grain count.
static void BM_dem_substep_coupled(benchmark::State& state) {
  const Grid g = bench_grid();
  const Fluid fluid = make_fluid();
  Grains gr = make_bed(static_cast<std::size_t>(state.range(0)), g);
  using Policy = cp::TwoWay<cp::voidfraction::Kernel, PaperForces>;
  cp::Coupler<Policy, Fluid, Grains> coupler(Policy{}, fluid, gr);
  coupler.begin(fluid, gr, 1e-4, 5e-6);
  auto ext = coupler.external();
  for (auto _ : state) {
    gr.step(5e-6, ext);
    coupler.after_substep(gr);
  }
  state.counters["particle-steps/s"] = benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_dem_substep_coupled)->Arg(1000)->Arg(40000);

// One coupled interval (the paper's forces, two-way, Kernel) against its parts.
template <class VF>
static void BM_stepper_coupled(benchmark::State& state) {
  const Grid g = bench_grid();
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::TwoWay<VF, PaperForces>>;
  Scene sim([] { return make_fluid(); }, make_bed(static_cast<std::size_t>(state.range(0)), g), {},
            ld::StepperConfig{.dem_dt = 5e-6, .fluid_dt = 1e-4});
  sim.step();
  sim.timers().reset();
  for (auto _ : state) sim.step();
  const double total = sim.timers().seconds("coupling") + sim.timers().seconds("dem") + sim.timers().seconds("fluid");
  state.counters["coupling_fraction"] = sim.timers().seconds("coupling") / total;
}
BENCHMARK_TEMPLATE(BM_stepper_coupled, cp::voidfraction::Kernel)->Arg(1000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_stepper_coupled, cp::voidfraction::Centre)->Arg(20000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
