// SPDX-License-Identifier: MIT
// The largest displacement of any grain since a reference moment, by stable id and per
// component, with minimum images across periodic directions: how far a bed that should be
// frozen (a held pile, a fixed bed) actually moved.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/field.hpp"

namespace lesdem::analysis {

/// The grains' positions when built; max_displacement() later.
class DisplacementSince {
 public:
  /// Records every grain's position now.
  template <class Particles>
  explicit DisplacementSince(const Particles& pa) {
    x0_.reserve(pa.size());
    for (std::size_t i = 0; i < pa.size(); ++i)
      x0_[pa.template get<dem::field::GlobalId>(i)] = pa.template get<dem::field::Position>(i);
  }
  /// The largest |dx|, |dy| or |dz| of any grain still present since construction, m; a
  /// period > 0 in x or z takes the minimum image there (0: not periodic).
  template <class Particles>
  double max_displacement(const Particles& pa, double period_x, double period_z) const {
    double d = 0.0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const auto it = x0_.find(pa.template get<dem::field::GlobalId>(i));
      if (it == x0_.end()) continue;
      Vec3 dx = pa.template get<dem::field::Position>(i) - it->second;
      if (period_z > 0) dx.z() -= period_z * std::round(dx.z() / period_z);
      if (period_x > 0) dx.x() -= period_x * std::round(dx.x() / period_x);
      d = std::max(d, dx.cwiseAbs().maxCoeff());
    }
    return d;
  }

 private:
  std::unordered_map<std::uint64_t, Vec3> x0_;
};

}  // namespace lesdem::analysis
