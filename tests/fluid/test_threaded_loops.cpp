// SPDX-License-Identifier: MIT
// The fluid's threaded loops: a grid at the serial-work threshold (32^3 cells, so every
// fluid loop, the FFT-tridiagonal Poisson solve and the WALE viscosity run split across
// threads), stepped on the machine's thread count and on one thread, must give the same
// flow. The loops write disjoint cells, so only the sums (bulk velocity, kinetic energy,
// the volume-averaged solver's dot products) may differ, by round-off. The other fluid
// tests use grids below the threshold and run serially; this case is what scripts/tsan
// relies on to see the fluid's OpenMP regions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;
using Implicit = time::LowStorageRK3<time::CrankNicolsonWallNormal>;

#if defined(LESDEM_HAS_FFTW3)
#define LESDEM_TEST_FFTS poisson::EigenFft, poisson::Fftw
#else
#define LESDEM_TEST_FFTS poisson::EigenFft
#endif

namespace {

Geo grid32() { return Geo(0.3, 0.05, 0.16, 32, 32, 32, grid::GeometricStretching{3.0}); }
static_assert(32 * 32 * 32 >= fluid::detail::serial_work, "the grid must reach the threaded loops");

// Largest |a - b| over the three velocity components, relative to the largest |a|.
template <class Flow>
double max_velocity_difference(const Flow& a, const Flow& b) {
  double diff = 0.0, scale = 0.0;
  auto cmp = [&](const auto& x, const auto& y) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      diff = std::max(diff, std::abs(x.data()[i] - y.data()[i]));
      scale = std::max(scale, std::abs(x.data()[i]));
    }
  };
  cmp(a.u(), b.u());
  cmp(a.v(), b.v());
  cmp(a.w(), b.w());
  return diff / scale;
}

// A porous slab across the channel, eps in [0.4, 1], moving up with the step count.
std::vector<double> slab_cells(const Geo& g, double centre) {
  std::vector<double> e(static_cast<std::size_t>(g.nx()) * g.ny() * g.nz());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        e[i + static_cast<std::size_t>(g.nx()) * (j + static_cast<std::size_t>(g.ny()) * k)] =
            1.0 - 0.6 * std::exp(-std::pow((g.yc(j) - centre) / 0.01, 2));
  return e;
}

// Runs `steps` steps of a turbulent start on `threads` threads.
template <class Flow>
Flow run(int threads, int steps) {
  const int previous = max_threads();
  set_threads(threads);
  const Geo g = grid32();
  Flow f(g, FluidProperties{});
  f.set_turbulent(0.294, 0.0168, 0.2);
  for (int s = 0; s < steps; ++s) {
    if constexpr (Flow::volume_averaged) f.set_void_fraction(slab_cells(g, 0.015 + 0.001 * s), s == 0 ? 0.0 : 1e-3);
    f.step(1e-3);
  }
  set_threads(previous);
  return f;
}

}  // namespace

TEMPLATE_TEST_CASE("the fluid's threaded loops give the one-thread flow (WALE, Crank-Nicolson, constant flow rate)",
                   "[fluid][threads]", LESDEM_TEST_FFTS) {
  using Flow = ChannelFlow<Geo, sgs::Wale, forcing::ConstantFlowRate, Implicit, TestType>;
  const int nt = std::max(2, max_threads());
  const Flow a = run<Flow>(nt, 3), b = run<Flow>(1, 3);
  CHECK(max_velocity_difference(a, b) < 1e-12);
  CHECK(a.max_divergence() * grid32().dy(0) / a.max_velocity() < 1e-12);
}

TEST_CASE("the volume-averaged solver's threaded loops give the one-thread flow", "[fluid][threads]") {
  using Flow = ChannelFlow<Geo, sgs::Wale, forcing::ConstantFlowRate, Implicit, poisson::DefaultFft,
                           equations::VolumeAveraged>;
  const int nt = std::max(2, max_threads());
  const Flow a = run<Flow>(nt, 3), b = run<Flow>(1, 3);
  CHECK(max_velocity_difference(a, b) < 1e-10);
}
