// SPDX-License-Identifier: MIT
// Channel-flow kernels per cell: the pressure solve and the FFTs it contains (for the
// ratio), the momentum right-hand side (DNS and LES forms), WALE, and a whole RK3 step
// (WALE + constant flow rate, the bench64 configuration). Sizes n^3 with geometric wall
// grading; n = 150 is the paper's grid (150 x 150 x 160 over 0.3 x 0.05 x 0.16 m).
// BM_fluid_step_averaged: the same step with equations::VolumeAveraged over the paper's
// pile (a cone of eps = 0.4, R = 25 mm, 8 mm high, smooth edge), at pressure tolerances
// 1e-6 ... 1e-12 (second argument: -log10 tol), or over a flat bed of eps = 0.4, 4 mm deep
// (third argument 1): its cost beside BM_fluid_step<Les>, with the CG iterations and the mass
// residual max |div(eps u)| dt / (u_bulk / dx) it leaves. BM_fluid_poisson_planner: the
// pressure solve with FFTW's ESTIMATE (default) against its MEASURE planning.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lesdem/fluid.hpp"

namespace {
using Geo = lesdem::grid::ChannelGrid<lesdem::grid::GeometricStretching>;
using Les = lesdem::fluid::ChannelFlow<Geo, lesdem::fluid::sgs::Wale, lesdem::fluid::forcing::ConstantFlowRate>;
using Dns = lesdem::fluid::ChannelFlow<Geo, lesdem::fluid::sgs::None, lesdem::fluid::forcing::ConstantFlowRate>;
using Averaged = lesdem::fluid::ChannelFlow<Geo, lesdem::fluid::sgs::Wale, lesdem::fluid::forcing::ConstantFlowRate,
                                            lesdem::fluid::time::LowStorageRK3<lesdem::fluid::time::ExplicitDiffusion>,
                                            lesdem::fluid::poisson::DefaultFft, lesdem::fluid::equations::VolumeAveraged>;

Geo make_grid(int n) {
  if (n == 150) return Geo(0.3, 0.05, 0.16, 150, 150, 160, lesdem::grid::GeometricStretching{19.0});
  return Geo(0.3, 0.05, 0.16, n, n, n, lesdem::grid::GeometricStretching{1.0, 5.95e-5 * 64.0 / n});
}
void counters(benchmark::State& state, const Geo& g) {
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(g.cells()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = lesdem::max_threads();
}
/// A smooth cell-centred field, the right-hand side the pressure-solve benchmarks invert.
lesdem::fluid::Field smooth_field(const Geo& g) {
  lesdem::fluid::Field p(g.nx(), g.ny(), g.nz(), lesdem::fluid::Staggering::centre);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) p(i, j, k) = std::sin(0.1 * i + 0.2 * j) * std::cos(0.3 * k);
  return p;
}
template <class Flow>
Flow make_flow(int n) {
  Flow f(make_grid(n), lesdem::fluid::FluidProperties{});
  f.set_turbulent(0.294, 0.0168, 0.2);
  return f;
}
}  // namespace

static void BM_fluid_poisson(benchmark::State& state) {
  const Geo g = make_grid(static_cast<int>(state.range(0)));
  lesdem::fluid::poisson::FftTridiagonal<> solver(g);
  lesdem::fluid::Field p = smooth_field(g);
  for (auto _ : state) {
    solver.solve(p);
    benchmark::ClobberMemory();
  }
  counters(state, g);
}

static void BM_fluid_fft(benchmark::State& state) {
  const Geo g = make_grid(static_cast<int>(state.range(0)));
  lesdem::fluid::poisson::FftTridiagonal<> solver(g);
  lesdem::fluid::Field p(g.nx(), g.ny(), g.nz(), lesdem::fluid::Staggering::centre);
  for (auto _ : state) {
    solver.forward(p);
    solver.backward(p);
    benchmark::ClobberMemory();
  }
  counters(state, g);
}

#if defined(LESDEM_HAS_FFTW3)
// The pressure solve with FFTW plans made by FFTW_ESTIMATE (second argument 0, the default:
// the same plan in every process, so runs repeat bit for bit) or FFTW_MEASURE (1: timed
// planning, whose choice, and so the last bits of the result, can change from run to run).
static void BM_fluid_poisson_planner(benchmark::State& state) {
  const Geo g = make_grid(static_cast<int>(state.range(0)));
  lesdem::fluid::poisson::FftTridiagonal<lesdem::fluid::poisson::Fftw> solver(g, lesdem::fluid::poisson::Fftw{state.range(1) != 0});
  lesdem::fluid::Field p = smooth_field(g);
  for (auto _ : state) {
    solver.solve(p);
    benchmark::ClobberMemory();
  }
  counters(state, g);
}
BENCHMARK(BM_fluid_poisson_planner)->ArgsProduct({{16, 48, 64, 150}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

static void BM_fluid_rhs(benchmark::State& state) {
  auto f = make_flow<Dns>(static_cast<int>(state.range(0)));
  lesdem::fluid::Field hu(f.u()), hv(f.v()), hw(f.w());
  for (auto _ : state) {
    lesdem::fluid::ops::momentum_rhs<false>(f.metrics(), f.u(), f.v(), f.w(), 1e-6, nullptr, hu, hv, hw);
    benchmark::ClobberMemory();
  }
  counters(state, f.grid());
}

static void BM_fluid_rhs_les(benchmark::State& state) {
  auto f = make_flow<Les>(static_cast<int>(state.range(0)));
  lesdem::fluid::Field hu(f.u()), hv(f.v()), hw(f.w());
  for (auto _ : state) {
    lesdem::fluid::ops::momentum_rhs<true>(f.metrics(), f.u(), f.v(), f.w(), 1e-6, &f.nu_t(), hu, hv, hw);
    benchmark::ClobberMemory();
  }
  counters(state, f.grid());
}

static void BM_fluid_sgs_wale(benchmark::State& state) {
  auto f = make_flow<Les>(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    f.compute_nu_t();
    benchmark::ClobberMemory();
  }
  counters(state, f.grid());
}

template <class Flow>
static void BM_fluid_step(benchmark::State& state) {
  auto f = make_flow<Flow>(static_cast<int>(state.range(0)));
  const double dt = f.stable_dt(0.5);
  for (auto _ : state) {
    f.step(dt);
    benchmark::ClobberMemory();
  }
  counters(state, f.grid());
}

static void BM_fluid_step_averaged(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double tol = std::pow(10.0, -static_cast<double>(state.range(1)));
  Averaged f(make_grid(n), lesdem::fluid::FluidProperties{}, {}, {}, lesdem::fluid::equations::VolumeAveraged{.tolerance = tol});
  f.set_turbulent(0.294, 0.0168, 0.2);
  const auto& g = f.grid();
  std::vector<double> eps(static_cast<std::size_t>(g.cells()));
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double r = std::hypot((i + 0.5) * g.dx() - 0.15, (k + 0.5) * g.dz() - 0.08);
        // the cone's surface height, or a flat bed 4 mm deep (third argument 1)
        const double h = state.range(2) == 1 ? 0.004 : 0.008 * std::max(0.0, 1.0 - r / 0.025);
        eps[i + static_cast<std::size_t>(g.nx()) * (j + static_cast<std::size_t>(g.ny()) * k)] =
            1.0 - 0.6 / (1.0 + std::exp((g.yc(j) - h) / 5e-4));
      }
  f.set_void_fraction(eps, 0.0);
  const double dt = f.stable_dt(0.5);
  long long iterations = 0, steps = 0;
  for (auto _ : state) {
    f.step(dt);
    iterations += f.pressure_iterations(), ++steps;
    benchmark::ClobberMemory();
  }
  counters(state, g);
  state.counters["cg_iterations"] = static_cast<double>(iterations) / std::max(1LL, steps);
  state.counters["mass_residual"] = f.max_mass_residual() * dt / (0.294 / g.dx());
}

#define LESDEM_SIZES ->Arg(16)->Arg(64)->Arg(128)->Arg(150)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK(BM_fluid_poisson) LESDEM_SIZES;
BENCHMARK(BM_fluid_fft) LESDEM_SIZES;
BENCHMARK(BM_fluid_rhs) LESDEM_SIZES;
BENCHMARK(BM_fluid_rhs_les) LESDEM_SIZES;
BENCHMARK(BM_fluid_sgs_wale) LESDEM_SIZES;
BENCHMARK_TEMPLATE(BM_fluid_step, Les) LESDEM_SIZES;
BENCHMARK_TEMPLATE(BM_fluid_step, Dns) LESDEM_SIZES;
BENCHMARK(BM_fluid_step_averaged)->ArgsProduct({{16, 64}, {6, 8, 10, 12}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
