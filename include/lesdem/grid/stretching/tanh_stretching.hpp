// SPDX-License-Identifier: MIT
// Hyperbolic-tangent clustering at both walls (the classical DNS channel mapping):
// y_j = (ly/2) (1 + tanh(beta (2 j/ny - 1)) / tanh(beta)).
#pragma once
#include <cmath>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/grid/stretching/grid_stretching.hpp"

namespace lesdem::grid {

/// Two-sided tanh clustering.
struct TanhStretching {
  using category = grid_stretching_tag;
  /// Clustering strength, dimensionless, in (0, 10]; larger = finer at the walls. Default 2.
  double beta = 2.0;

  /// The ny + 1 wall-normal face positions y_0 = 0 < ... < y_ny = ly, m.
  std::vector<double> faces(int ny, double ly) const {
    require_in_range("TanhStretching.beta", beta, 0.0, 10.0, {false, true});
    std::vector<double> f(static_cast<std::size_t>(ny) + 1);
    const double tb = std::tanh(beta);
    for (int j = 0; j <= ny; ++j)
      f[static_cast<std::size_t>(j)] = 0.5 * ly * (1.0 + std::tanh(beta * (2.0 * j / ny - 1.0)) / tb);
    f[0] = 0.0;
    f[static_cast<std::size_t>(ny)] = ly;
    for (int j = 0; 2 * j < ny; ++j)  // exact mirror symmetry
      f[static_cast<std::size_t>(ny - j)] = ly - f[static_cast<std::size_t>(j)];
    detail::require_monotone_faces(f, "TanhStretching");
    return f;
  }
};
static_assert(GridStretching<TanhStretching>);

}  // namespace lesdem::grid
