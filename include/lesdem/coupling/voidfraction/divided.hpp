// SPDX-License-Identifier: MIT
// Divided void fraction (CFDEM's "divided" model): the sphere is cut into equal-volume
// sub-volumes, each represented by one sample point, and each point's share goes to the
// cell containing it. Samples: the centre plus rings at the radii that split the sphere
// into equal-volume shells, on 6 or more directions per shell (29 points by default, as
// CFDEM). Better than Centre for grains a few cells wide; still grid bound.
#pragma once
#include <array>
#include <cmath>

#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling::voidfraction {

/// Divided void fraction: 29 equal-volume sample points, each sending 1/29 of the grain to
/// the cell containing it.
struct Divided {
  using category = void_fraction_method_tag;
  static constexpr bool grid_bound = true;  ///< support follows the grid

  /// Sample offsets in units of the radius, and their volume fractions (sum 1).
  /// 1 centre point (the inner sphere r < r1) + 2 shells x 14 directions (6 axes + 8
  /// diagonals) = 29 points of volume 1/29 each; shell radii at the centroid of each
  /// equal-volume shell's radial mass.
  static constexpr int points = 29;
  /// The 29 sample offsets, in units of the radius.
  static const std::array<std::array<double, 3>, points>& offsets() {
    static const auto table = [] {
      std::array<std::array<double, 3>, points> t{};
      // Volume fractions: centre 1/29, shell 1 14/29, shell 2 14/29.
      const double v1 = 1.0 / 29.0, v2 = 15.0 / 29.0;  // cumulative volume fractions
      const double r1 = std::cbrt(v1), r2 = std::cbrt(v2), r3 = 1.0;
      // Representative radius of a shell [a, b]: the radius that halves its volume.
      auto mid = [](double a, double b) { return std::cbrt(0.5 * (a * a * a + b * b * b)); };
      const double ra = mid(r1, r2), rb = mid(r2, r3);
      const double s = 1.0 / std::sqrt(3.0);
      const std::array<std::array<double, 3>, 14> dirs = {{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                                           {0, 0, 1}, {0, 0, -1}, {s, s, s}, {s, s, -s},
                                                           {s, -s, s}, {s, -s, -s}, {-s, s, s}, {-s, s, -s},
                                                           {-s, -s, s}, {-s, -s, -s}}};
      t[0] = {0, 0, 0};
      for (int d = 0; d < 14; ++d) {
        t[1 + d] = {ra * dirs[d][0], ra * dirs[d][1], ra * dirs[d][2]};
        t[15 + d] = {rb * dirs[d][0], rb * dirs[d][1], rb * dirs[d][2]};
      }
      return t;
    }();
    return table;
  }

  /// Emits (cell, 1/29) for each sample point x + radius * offset.
  template <class Grid>
  void spread(const Grid& g, const Vec3& x, double radius, WeightSink sink) const {
    const CellIndex id(g);
    const double w = 1.0 / points;
    for (const auto& o : offsets()) {
      const double px = x.x() + radius * o[0], py = x.y() + radius * o[1], pz = x.z() + radius * o[2];
      sink.add(id(detail::periodic_cell(px, g.dx(), g.nx()), g.locate_y(py),
                  detail::periodic_cell(pz, g.dz(), g.nz())), w);
    }
  }
};
static_assert(VoidFractionMethod<Divided>);

}  // namespace lesdem::coupling::voidfraction
