// SPDX-License-Identifier: MIT
// Bad-input sweep of the grid: every stretching's parameters and ChannelGrid's constructor
// arguments, each given NaN, +-inf, -1, 0, 1e-300, 1e300 (integers: -1, 0, the largest int);
// the rows say which are refused (a lesdem::Error naming the parameter) and which accepted.
#include <catch2/catch.hpp>

#include "common/parameter_sweep.hpp"
#include "lesdem/grid.hpp"

namespace sw = lesdem::test::sweep;
using namespace lesdem::grid;

TEST_CASE("grid parameter sweep: stretchings", "[grid][sweep]") {
  // the stretching enters at the grid's constructor (faces() validates it)
  auto geo = [](const GeometricStretching& s) { (void)ChannelGrid<GeometricStretching>(1.0, 1.0, 1.0, 4, 16, 4, s); };
  sw::aggregate<GeometricStretching>(
      "GeometricStretching", GeometricStretching{2.0}, geo,
      {sw::real<GeometricStretching>("GeometricStretching.expansion_ratio", &GeometricStretching::expansion_ratio,
                                     sw::reals),
       // 0 = unset (expansion_ratio used); anything else must fit the half channel
       sw::real<GeometricStretching>("GeometricStretching.first_cell", &GeometricStretching::first_cell,
                                     sw::reals & ~sw::zero)});
  // first_cell set: expansion_ratio is not read, so any value passes
  sw::run<GeometricStretching>(
      "GeometricStretching (first_cell set)", GeometricStretching{1.0, 0.05}, geo,
      {sw::real<GeometricStretching>("GeometricStretching.expansion_ratio", &GeometricStretching::expansion_ratio,
                                     sw::none)});

  sw::aggregate<TanhStretching>(
      "TanhStretching", TanhStretching{}, [](const TanhStretching& s) { (void)ChannelGrid<TanhStretching>(1, 1, 1, 4, 16, 4, s); },
      // beta -> 0 tends to uniform spacing: 1e-300 is a valid (uniform) grid
      {sw::real<TanhStretching>("TanhStretching.beta", &TanhStretching::beta, sw::reals & ~sw::tiny)});
  sw::check_covered<UniformStretching>("UniformStretching", 0);
}

TEST_CASE("grid parameter sweep: ChannelGrid constructor", "[grid][sweep]") {
  using G = ChannelGrid<UniformStretching>;
  // lengths in [1e-6, 1e6] m; counts >= 1 (ny >= 4) and (nx + 2)(ny + 3)(nz + 2) within int
  sw::calls("ChannelGrid", {
      sw::real_arg("ChannelGrid.lx", [](double v) { G(v, 1, 1, 4, 8, 4); }, sw::reals),
      sw::real_arg("ChannelGrid.ly", [](double v) { G(1, v, 1, 4, 8, 4); }, sw::reals),
      sw::real_arg("ChannelGrid.lz", [](double v) { G(1, 1, v, 4, 8, 4); }, sw::reals),
      sw::integer_arg<int>("ChannelGrid.nx", [](int n) { G(1, 1, 1, n, 8, 4); }, sw::integers),
      sw::integer_arg<int>("ChannelGrid.ny", [](int n) { G(1, 1, 1, 4, n, 4); }, sw::integers),
      sw::integer_arg<int>("ChannelGrid.nz", [](int n) { G(1, 1, 1, 4, 8, n); }, sw::integers),
  });
  // the bound is on the product: three moderate counts that overflow int together
  CHECK_THROWS_WITH(G(1, 1, 1, 2000, 2000, 2000), Catch::Contains("ChannelGrid.nx") && Catch::Contains("2^31 - 1"));
  CHECK_NOTHROW(G(1e-6, 1e-6, 1e-6, 1, 4, 1));
  CHECK_NOTHROW(G(1e6, 1e6, 1e6, 1, 4, 1));
}
