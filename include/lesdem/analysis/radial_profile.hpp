// SPDX-License-Identifier: MIT
// The radial profile of a bed about a vertical axis: the mean height over rings of equal
// width, e.g. a poured pile against the cone it was meant to be.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/core/error.hpp"

namespace lesdem::analysis {

/// Mean height of the bins whose centre lies in ring b, b dr <= r < (b + 1) dr about
/// (x_axis, z_axis), for b < rings (0 for a ring without bins); r is measured without
/// periodic images. dr in m (> 0).
inline std::vector<double> radial_profile(const BedHeightMap& map, double x_axis, double z_axis, double dr, std::size_t rings) {
  require_positive("radial_profile dr", dr);
  require_finite("radial_profile x_axis", x_axis);
  require_finite("radial_profile z_axis", z_axis);
  // rings beyond the map's extent are empty: at most one per bin of the longer diagonal
  if (rings > 100000000) throw Error("radial_profile rings", std::to_string(rings), "<= 1e8");
  const BedGrid& g = map.grid();
  std::vector<double> sum(rings, 0.0), count(rings, 0.0);
  for (std::size_t k = 0; k < g.nz; ++k)
    for (std::size_t i = 0; i < g.nx; ++i) {
      const auto b = static_cast<std::size_t>(std::hypot(g.x(i) - x_axis, g.z(k) - z_axis) / dr);
      if (b < rings) sum[b] += map.heights()[g.index(i, k)], count[b] += 1;
    }
  for (std::size_t b = 0; b < rings; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : 0.0;
  return sum;
}

}  // namespace lesdem::analysis
