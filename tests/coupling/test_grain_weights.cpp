// SPDX-License-Identifier: MIT
// The spreading of grain quantities to cells, each thread adding every grain's terms to its
// own z planes: the per-grain scatter's sums bit for bit, the same bits for any thread count, the bed
// band bounding every entry, and the band bookkeeping that leaves no stale value behind when
// the grains move down or away.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/coupling/void_fraction_field.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"

using namespace lesdem;
using namespace lesdem::coupling;
using Grid = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
// The paper's kind of grid: refined at the floor, so a grain near it covers many rows.
Grid bed_grid() { return Grid(0.03, 0.02, 0.016, 15, 40, 16, grid::GeometricStretching{.expansion_ratio = 19.0}); }

// A bed near the floor (y up to `top`), the grains in a scrambled order.
std::vector<Vec3> bed(const Grid& g, int n, double top, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, g.lx()), uy(2.5e-4, top), uz(0.0, g.lz());
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i) x.emplace_back(ux(rng), uy(rng), uz(rng));
  return x;
}

// The reference: every grain's share added to its cells in grain order, as
// `out[c] += w * v` (the arithmetic the plane-owned scatter reproduces).
template <int C, class ValueOf>
std::vector<double> per_grain_scatter(const GrainWeights& w, std::int64_t ncells, ValueOf value) {
  std::vector<double> out(static_cast<std::size_t>(ncells) * C, 0.0);
  for (std::size_t g = 0; g < w.grains(); ++g)
    for (auto q = w.begin(g); q < w.end(g); ++q)
      for (int c = 0; c < C; ++c) out[static_cast<std::size_t>(w.cell(q)) * C + c] += w.weight(q) * value(g, c);
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

int row_of(const Grid& g, std::int64_t c) { return static_cast<int>((c / g.nx()) % g.ny()); }
}  // namespace

TEST_CASE("the plane-owned scatter spreads as the per-grain scatter does, bit for bit, at any thread count", "[coupling][weights]") {
  const Grid g = bed_grid();
  const CellIndex id(g);
  const auto x = bed(g, 600, 0.004, 11);
  auto value = [](std::size_t i, int c) { return 1e-9 * (1.0 + static_cast<double>((i * 7 + static_cast<std::size_t>(c) * 3) % 11)); };
  const int previous = max_threads();
  std::vector<double> first1, first3;
  for (int threads : {1, 2, 3}) {
    set_threads(threads);
    GrainWeights w;
    w.build(voidfraction::Kernel{}, g, x.size(), [&](std::size_t i) { return x[i]; }, [](std::size_t) { return 2.5e-4; });
    std::vector<double> one, three;
    w.scatter<1>(one, id.size(), value);
    w.scatter<3>(three, id.size(), value);
    INFO("threads " << threads);
    // Compiled the same way, the per-grain loop's sums (FMA-contracted or not) are the ones.
    CHECK(same_bits(one, per_grain_scatter<1>(w, id.size(), value)));
    CHECK(same_bits(three, per_grain_scatter<3>(w, id.size(), value)));
    if (threads == 1) {
      first1 = one, first3 = three;
    } else {
      CHECK(same_bits(one, first1));
      CHECK(same_bits(three, first3));
    }
  }
  set_threads(previous);
}

TEST_CASE("every weight lies in the band's rows, and the band's top row is reached", "[coupling][weights]") {
  const Grid g = bed_grid();
  const auto x = bed(g, 300, 0.003, 5);
  GrainWeights w;
  w.build(voidfraction::Kernel{}, g, x.size(), [&](std::size_t i) { return x[i]; }, [](std::size_t) { return 2.5e-4; });
  REQUIRE(w.rows() > 0);
  REQUIRE(w.rows() < g.ny());  // a bed, not the whole channel
  int top = -1;
  for (std::size_t e = 0; e < w.entries(); ++e) top = std::max(top, row_of(g, w.cell(static_cast<std::int64_t>(e))));
  CHECK(w.rows() == top + 1);

  GrainWeights none;  // no grains: no band, and a scatter gives zeros
  none.build(voidfraction::Kernel{}, g, 0, [&](std::size_t i) { return x[i]; }, [](std::size_t) { return 2.5e-4; });
  CHECK(none.rows() == 0);
  std::vector<double> out(7, 3.0);
  none.scatter<1>(out, CellIndex(g).size(), [](std::size_t, int) { return 1.0; });
  CHECK(std::all_of(out.begin(), out.end(), [](double v) { return v == 0.0; }));
}

TEST_CASE("a scatter into the band leaves no stale value when the grains move down", "[coupling][weights]") {
  const Grid g = bed_grid();
  const CellIndex id(g);
  auto one = [](std::size_t, int) { return 1.0; };
  // High grains first, then the same count low: the high rows must come back to zero.
  const auto high = bed(g, 200, 0.012, 3), low = bed(g, 200, 0.0015, 4);
  GrainWeights w;
  std::vector<double> out;
  int rows = 0;
  w.build(voidfraction::Centre{}, g, high.size(), [&](std::size_t i) { return high[i]; }, [](std::size_t) { return 2.5e-4; });
  w.scatter<1>(out, id.size(), one, &rows);
  const int high_rows = rows;
  w.build(voidfraction::Centre{}, g, low.size(), [&](std::size_t i) { return low[i]; }, [](std::size_t) { return 2.5e-4; });
  w.scatter<1>(out, id.size(), one, &rows);
  REQUIRE(rows < high_rows);
  CHECK(rows == w.rows());
  CHECK(same_bits(out, per_grain_scatter<1>(w, id.size(), one)));  // the high rows are zero again
}

TEST_CASE("the void fraction's band update equals a fresh one as a bed rises and settles", "[coupling][weights][voidfraction]") {
  const Grid g = bed_grid();
  auto volume = [](std::size_t) { return 4.18879020478639098 * 2.5e-4 * 2.5e-4 * 2.5e-4; };
  VoidFractionField kept;  // updated through all three states, as the coupler does
  for (double top : {0.002, 0.009, 0.0012}) {
    const auto x = bed(g, 400, top, 9);
    GrainWeights w;
    w.build(voidfraction::Kernel{}, g, x.size(), [&](std::size_t i) { return x[i]; }, [](std::size_t) { return 2.5e-4; });
    kept.update(g, w, volume);
    VoidFractionField fresh;
    fresh.update(g, w, volume);
    INFO("bed top " << top);
    CHECK(same_bits(kept.eps, fresh.eps));
    CHECK(same_bits(kept.solid, fresh.solid));
    CHECK(same_bits(kept.fluid_per_solid, fresh.fluid_per_solid));
    CHECK(kept.band_rows == w.rows());
    // Above the band every cell is empty water.
    for (std::size_t c = 0; c < kept.eps.size(); ++c)
      if (row_of(g, static_cast<std::int64_t>(c)) >= w.rows()) REQUIRE(kept.eps[c] == 1.0);
  }
}
