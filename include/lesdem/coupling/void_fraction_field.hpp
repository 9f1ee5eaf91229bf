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

  /// Recomputes eps from weights and the grain volumes volume(g).
  template <class Grid, class VolumeOf>
  void update(const Grid& grid, GrainWeights& w, VolumeOf&& volume) {
    const CellIndex id(grid);
    w.scatter<1>(solid, id.size(), [&](std::size_t g, int) { return volume(g); });
    eps.resize(solid.size());
    fluid_per_solid.resize(solid.size());
    clamped_volume = parallel_reduce("lesdem::coupling::eps", 0, static_cast<std::ptrdiff_t>(solid.size()), 0.0,
                                     [&](std::ptrdiff_t c) {
                                       const double v = cell_volume(grid, c);
                                       const double e = 1.0 - solid[c] / v;
                                       const double ec = std::max(e, minimum);
                                       eps[c] = ec;
                                       fluid_per_solid[c] = e < minimum ? ec * v / solid[c] : ec / std::max(1.0 - ec, 1e-300);
                                       return e < minimum ? (minimum - e) * v : 0.0;
                                     });
  }
};

}  // namespace lesdem::coupling
