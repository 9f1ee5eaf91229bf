// SPDX-License-Identifier: MIT
// The contract of a void-fraction (spreading) method: how one grain's volume, and the
// momentum it exchanges, is shared among the fluid cells. A method emits (cell, weight)
// pairs whose weights sum to one, so that sum (1 - eps) V_cell equals the grains' volume
// and the fluid receives exactly the force the grains feel.
#pragma once
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "lesdem/core/vec3.hpp"
#include "lesdem/grid/channel_grid.hpp"

namespace lesdem::coupling {

struct void_fraction_method_tag {};

/// Receives the (cell, weight) pairs of one grain. Cell index = coupling cell numbering
/// (see CellIndex); weights are fractions of the grain (>= 0, summing to 1).
struct WeightSink {
  std::vector<std::int64_t>* cells;  ///< cell indices, appended to
  std::vector<double>* weights;      ///< weights, appended to
  /// Appends the pair (cell, w).
  void add(std::int64_t cell, double w) const {
    cells->push_back(cell);
    weights->push_back(w);
  }
};

/// Cell numbering shared by every coupling array: c = (k ny + j) nx + i, i fastest.
struct CellIndex {
  /// Cells of the grid in x, y, z.
  ///@{
  int nx, ny, nz;
  ///@}
  /// The numbering of grid g.
  template <class Grid>
  explicit CellIndex(const Grid& g) : nx(g.nx()), ny(g.ny()), nz(g.nz()) {}
  /// c of cell (i, j, k).
  std::int64_t operator()(int i, int j, int k) const {
    return (static_cast<std::int64_t>(k) * ny + j) * nx + i;
  }
  /// Number of cells nx ny nz.
  std::int64_t size() const { return static_cast<std::int64_t>(nx) * ny * nz; }
};

/// A void-fraction method: opted in by `category`, `grid_bound` says whether its support
/// follows the grid (Centre, Divided) or a physical length (Kernel), and
/// `spread(grid, x, radius, sink)` emits normalised weights for a grain at x.
template <class M>
concept VoidFractionMethod =
    std::same_as<typename M::category, void_fraction_method_tag> &&   // opted in
    std::is_trivially_copyable_v<M> &&                                 // plain value
    requires(const M m, const grid::ChannelGrid<>& g, const Vec3& x, double r, WeightSink s) {
      { M::grid_bound } -> std::convertible_to<bool>;                  // advisor: grid-bound support?
      m.spread(g, x, r, s);                                            // weights sum to 1
    };

namespace detail {
/// Periodic cell index in a uniform direction.
inline int periodic_cell(double x, double h, int n) {
  int i = static_cast<int>(std::floor(x / h));
  i %= n;
  return i < 0 ? i + n : i;
}
}  // namespace detail

}  // namespace lesdem::coupling
