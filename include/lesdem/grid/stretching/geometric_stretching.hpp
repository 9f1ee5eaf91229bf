// SPDX-License-Identifier: MIT
// Two-sided geometric grading, as blockMesh's simpleGrading on two half-channel blocks:
// cell heights grow by a constant factor r from each wall to the centre. Given either the
// expansion ratio (last/first cell of a half, blockMesh convention) or the first-cell height.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/grid/stretching/grid_stretching.hpp"

namespace lesdem::grid {

/// Two-sided geometric grading; ny must be even (ny/2 cells per half).
/// Exactly one of expansion_ratio / first_cell is used: first_cell when > 0.
struct GeometricStretching {
  using category = grid_stretching_tag;
  /// Centre-cell height / wall-cell height within one half (blockMesh expansion ratio),
  /// dimensionless, in [1e-3, 1e4]; 1 = uniform. Default 1.
  double expansion_ratio = 1.0;
  /// Wall-cell height in m; when > 0 it overrides expansion_ratio. Accepted:
  /// [max(min_first_cell_fraction ly, h 9 / (10^n - 1)), h) with h = ly/2 and n = ny/2:
  /// at least a millionth of the channel height (a thinner wall cell resolves nothing the
  /// solver models and leaves the faces, summed from it, to round-off), and thick enough that
  /// the n cells of a half reach h with a per-cell growth of at most 10 (the range
  /// growth_for_first_cell searches; a thinner one would leave the last cell to fill the gap).
  double first_cell = 0.0;

  /// The smallest first_cell accepted, as a fraction of the channel height ly.
  static constexpr double min_first_cell_fraction = 1e-6;

  /// Per-cell growth factor r for n cells over height h with wall cell dy1.
  static double growth_for_first_cell(int n, double h, double dy1) {
    auto total = [&](double r) { return std::abs(r - 1.0) < 1e-14 ? dy1 * n : dy1 * (std::pow(r, n) - 1.0) / (r - 1.0); };
    double lo = 1e-3, hi = 10.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (total(mid) < h ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  /// The ny + 1 wall-normal face positions y_0 = 0 < ... < y_ny = ly, m. Throws lesdem::Error
  /// for an odd ny or a first_cell that does not fit.
  std::vector<double> faces(int ny, double ly) const {
    if (ny % 2 != 0) throw Error("GeometricStretching ny", std::to_string(ny), "an even number (two graded halves)");
    const int n = ny / 2;
    const double h = 0.5 * ly;
    double r = 1.0;
    if (first_cell != 0.0) {
      // growth 10 per cell: dy1 = h (10 - 1) / (10^n - 1)
      const double lo = std::max(min_first_cell_fraction * ly, h * 9.0 / (std::pow(10.0, n) - 1.0));
      if (!(first_cell >= lo) || !(first_cell < h))
        throw Error("GeometricStretching.first_cell", lesdem::detail::to_text(first_cell),
                    "[" + lesdem::detail::to_text(lo) + ", " + lesdem::detail::to_text(h) +
                        ") m: at least 1e-6 ly and a per-cell growth <= 10 over ny/2 = " + std::to_string(n) +
                        " cells, below ly/2");
      r = growth_for_first_cell(n, h, first_cell);
    } else {
      require_in_range("GeometricStretching.expansion_ratio", expansion_ratio, 1e-3, 1e4);
      r = n > 1 ? std::pow(expansion_ratio, 1.0 / (n - 1)) : 1.0;
    }
    // half-channel heights: dy_m = dy1 r^m, sum = h
    std::vector<double> f(static_cast<std::size_t>(ny) + 1);
    const double dy1 = std::abs(r - 1.0) < 1e-14 ? h / n : h * (r - 1.0) / (std::pow(r, n) - 1.0);
    f[0] = 0.0;
    double y = 0.0, d = dy1;
    for (int m = 0; m < n; ++m, d *= r) {
      y += d;
      f[static_cast<std::size_t>(m + 1)] = y;
    }
    f[static_cast<std::size_t>(n)] = h;
    for (int m = 0; m < n; ++m)  // mirror image: symmetric to the last bit
      f[static_cast<std::size_t>(ny - m)] = ly - f[static_cast<std::size_t>(m)];
    f[static_cast<std::size_t>(ny)] = ly;
    detail::require_monotone_faces(f, "GeometricStretching");
    return f;
  }
};
static_assert(GridStretching<GeometricStretching>);

}  // namespace lesdem::grid
