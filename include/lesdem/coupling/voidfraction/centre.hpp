// SPDX-License-Identifier: MIT
// Centre void fraction: the whole grain in the cell holding its centre. Cheapest, and
// wrong where cells are smaller than grains (eps collapses in thin wall cells).
#pragma once
#include <cmath>

#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling::voidfraction {

/// Centre void fraction: the whole grain goes to the cell containing its centre.
struct Centre {
  using category = void_fraction_method_tag;
  static constexpr bool grid_bound = true;  ///< support follows the grid
  /// Emits (cell of x, 1) for a grain at x.
  template <class Grid>
  void spread(const Grid& g, const Vec3& x, double /*radius*/, WeightSink sink) const {
    const CellIndex id(g);
    sink.add(id(detail::periodic_cell(x.x(), g.dx(), g.nx()), g.locate_y(x.y()),
                detail::periodic_cell(x.z(), g.dz(), g.nz())), 1.0);
  }
};
static_assert(VoidFractionMethod<Centre>);

}  // namespace lesdem::coupling::voidfraction
