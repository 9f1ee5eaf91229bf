// SPDX-License-Identifier: MIT
// The fluid volume fraction per cell, eps = 1 - (sum of grain volume shares) / V_cell,
// from the grain weights of the interval. eps is clamped below at a documented minimum
// (default 0.3, below random close packing's 0.36, so a resolved bed is never clamped);
// the clamped solid volume is reported so the invariant sum (1 - eps) V = V_grains can be
// checked wherever no clamping occurred.
#pragma once
#include <algorithm>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/grain_weights.hpp"

namespace lesdem::coupling {

/// Cell volume of the coupling cell c (numbering of CellIndex).
template <class Grid>
double cell_volume(const Grid& g, std::int64_t c) {
  const int j = static_cast<int>((c / g.nx()) % g.ny());
  return g.dx() * g.dy(j) * g.dz();
}

/// eps per coupling cell, clamped below at `minimum`, with the solid volume behind it.
struct VoidFractionField {
  double minimum = 0.3;          ///< lower clamp of eps, accepted (0, 1)
  std::vector<double> eps = {};  ///< per coupling cell
  std::vector<double> solid = {};  ///< unclamped solid volume per cell, m^3
  double clamped_volume = 0.0;   ///< solid volume removed by the clamp, m^3
  /// Fluid volume of the cell per unit of its grains' solid volume: eps / (1 - eps), and
  /// where eps is clamped eps V / solid (the fluid the cell holds, not the clamp's 1/9 to 3/7
  /// per unit solid: the grains' parcels must not add up to more water than there is).
  std::vector<double> fluid_per_solid = {};

  /// Throws lesdem::Error unless minimum is in (0, 1).
  void validate() const { require_in_range("void_fraction.minimum", minimum, 0.0, 1.0, {false, false}); }

  /// Rows j < band_rows may differ from the empty cell (eps 1): the rows the last update
  /// wrote, so the next one resets only those it leaves.
  int band_rows = 0;

  /// Recomputes eps from weights and the grain volumes volume(g). Only the bed band (the
  /// weights' rows and the rows the previous update wrote) is visited: above it every cell
  /// is empty.
  template <class Grid, class VolumeOf>
  void update(const Grid& grid, GrainWeights& w, VolumeOf&& volume) {
    update(grid, w, volume, [](std::vector<double>&, int rows) { return rows; });
  }
  /// The same with `summed(solid, rows)` called between the spreading and eps: over z slabs
  /// it adds the neighbours' shares in this rank's halo planes (and copies the owners' sums
  /// back), returning the rows any rank wrote.
  template <class Grid, class VolumeOf, class Summed>
  void update(const Grid& grid, GrainWeights& w, VolumeOf&& volume, Summed&& summed) {
    const CellIndex id(grid);
    const auto ncells = static_cast<std::size_t>(id.size());
    if (eps.size() != ncells || fluid_per_solid.size() != ncells || solid.size() != ncells) {
      eps.assign(ncells, 1.0);
      fluid_per_solid.assign(ncells, 1.0 / 1e-300);  // eps / (1 - eps) of an empty cell, as below
      solid.clear();
      band_rows = 0;
    }
    int solid_rows = band_rows;
    w.scatter<1>(solid, id.size(), [&](std::size_t g, int) { return volume(g); }, &solid_rows);
    const int written = std::max(w.rows(), summed(solid, w.rows()));
    const int rows = std::min(std::max(written, band_rows), id.ny);
    band_rows = written;
    const double dx = grid.dx(), dz = grid.dz();
    clamped_volume = parallel_reduce("lesdem::coupling::eps", 0, id.nz, 0.0, [&](std::ptrdiff_t k) {
      double clamped = 0.0;
      for (int j = 0; j < rows; ++j) {
        const double v = dx * grid.dy(j) * dz;
        for (std::int64_t c = id(0, j, static_cast<int>(k)), e = c + id.nx; c < e; ++c) {
          const double ev = 1.0 - solid[c] / v;
          const double ec = std::max(ev, minimum);
          eps[c] = ec;
          fluid_per_solid[c] = ev < minimum ? ec * v / solid[c] : ec / std::max(1.0 - ec, 1e-300);
          if (ev < minimum) clamped += (minimum - ev) * v;
        }
      }
      return clamped;
    });
  }
};

}  // namespace lesdem::coupling
