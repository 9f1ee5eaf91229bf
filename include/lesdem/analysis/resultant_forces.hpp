// SPDX-License-Identifier: MIT
// The resultant force on every grain, F = m dv/dt over the last interval, by stable grain id
// (storage order changes at re-sorts and removals): the paper's force on a tracked grain and
// the forces of the grains crossing the flux planes (its Figs. 11-13).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/field.hpp"

namespace lesdem::analysis {

/// m (v - v_prev) / dt per grain id, updated once per coupling interval. Ids at or above
/// the id space given at construction are ignored (grains added later are not followed).
class ResultantForces {
 public:
  /// \param id_space one more than the largest id followed (> 0)
  explicit ResultantForces(std::size_t id_space) {
    require_at_least("ResultantForces id_space", static_cast<long long>(id_space), 1);
    v_prev_.assign(3 * id_space, 0.0);
    f_.assign(3 * id_space, 0.0);
  }

  /// Records the grains' velocities now (the start of the first interval).
  template <class Particles>
  void snapshot(const Particles& pa) {
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const auto id = pa.template get<dem::field::GlobalId>(i);
      if (!follows(id)) continue;
      for (int c = 0; c < 3; ++c) v_prev_[3 * id + c] = pa.template get<dem::field::Velocity>(i)[c];
    }
  }
  /// F = m (v - v_prev) / dt for every followed grain after an interval of dt s (> 0); the
  /// velocities become the next interval's v_prev.
  template <class Particles>
  void update(const Particles& pa, double dt) {
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const auto id = pa.template get<dem::field::GlobalId>(i);
      if (!follows(id)) continue;
      const double m = pa.template get<dem::field::Mass>(i);
      for (int c = 0; c < 3; ++c) {
        const double v = pa.template get<dem::field::Velocity>(i)[c];
        f_[3 * id + c] = m * (v - v_prev_[3 * id + c]) / dt;
        v_prev_[3 * id + c] = v;
      }
    }
  }

  /// True when grain `id` is followed.
  bool follows(std::uint64_t id) const { return 3 * id + 2 < f_.size(); }
  /// Component c (0 x, 1 y, 2 z) of the force on grain `id`, N (0 for an id not followed).
  double force(std::uint64_t id, int c) const { return follows(id) ? f_[3 * id + c] : 0.0; }
  /// Every followed grain's force, 3 values per id, N.
  const std::vector<double>& by_id() const { return f_; }

 private:
  std::vector<double> v_prev_, f_;
};

}  // namespace lesdem::analysis
