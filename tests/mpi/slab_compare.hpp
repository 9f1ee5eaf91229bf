// SPDX-License-Identifier: MIT
// Comparing a field held in z-slabs with the whole-grid field every rank computed serially:
// the largest interior difference over the ranks, relative to the whole field's maximum.
#pragma once
#include <algorithm>
#include <cmath>

#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel.hpp"

namespace lesdem::testing {

/// max |f| over the interior.
inline double max_abs(const fluid::Field& f) {
  double m = 0.0;
  for (int k = 0; k < f.nz(); ++k)
    for (int j = 0; j < f.ny(); ++j)
      for (int i = 0; i < f.nx(); ++i) m = std::max(m, std::abs(f(i, j, k)));
  return m;
}

/// max over the ranks of |slab - whole's planes| / max |whole| (interior values).
inline double relative_difference(const parallel::Mpi& comm, const fluid::Field& part, const fluid::ZSlab& s,
                                  const fluid::Field& whole) {
  double d = 0.0;
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < part.ny(); ++j)
      for (int i = 0; i < part.nx(); ++i) d = std::max(d, std::abs(part(i, j, k) - whole(i, j, s.k_begin + k)));
  return comm.max(d) / max_abs(whole);
}

}  // namespace lesdem::testing
