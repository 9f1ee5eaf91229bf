// SPDX-License-Identifier: MIT
// Uniform wall-normal spacing: dy = ly / ny. The reference for convergence studies.
#pragma once
#include <vector>

#include "lesdem/grid/stretching/grid_stretching.hpp"

namespace lesdem::grid {

/// Equal cells, dy = ly / ny.
struct UniformStretching {
  using category = grid_stretching_tag;
  /// The ny + 1 wall-normal face positions y_0 = 0 < ... < y_ny = ly, m.
  std::vector<double> faces(int ny, double ly) const {
    std::vector<double> f(static_cast<std::size_t>(ny) + 1);
    for (int j = 0; j <= ny; ++j) f[static_cast<std::size_t>(j)] = ly * j / ny;
    f.back() = ly;
    return f;
  }
};
static_assert(GridStretching<UniformStretching>);

}  // namespace lesdem::grid
