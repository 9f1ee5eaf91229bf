// SPDX-License-Identifier: MIT
// Grains that drifted out of [lo, hi) along a periodic axis are put back (at neighbour
// rebuilds: between them the list's image shifts account for the crossing).
#pragma once
#include <cmath>
#include <cstddef>

#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/domain.hpp"

namespace lesdem::dem {

/// Wraps the centres x (3 n) into [lo, hi) on every periodic axis of `dom`.
inline void wrap_periodic(const Domain& dom, double* x, std::size_t n, detail::GrainLoops loops) {
  for (int d = 0; d < 3; ++d) {
    if (!dom.periodic[static_cast<std::size_t>(d)]) continue;
    const double lo = dom.lo[d], len = dom.hi[d] - dom.lo[d];
    loops.for_each("lesdem::dem::periodic_wrap", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
      double& xd = x[3 * i + d];
      if (xd < lo || xd >= lo + len) {
        xd -= len * std::floor((xd - lo) / len);
        if (xd >= lo + len) xd = lo;
      }
    });
  }
}

}  // namespace lesdem::dem
