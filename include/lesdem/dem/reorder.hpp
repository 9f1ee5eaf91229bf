// SPDX-License-Identifier: MIT
// The two places grain indices change, at the end of a step: grains past the outflow face
// are removed and recorded (the step's drift pass tells whether any is), and every
// resort_interval steps the rest are put in Morton order (neighbours close in memory). Both
// produce new_to_old, the storage order to keep.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/neighbor_list.hpp"

namespace lesdem::dem {

/// Storage indices to keep, in order: all of [0, n) but, when `remove`, the grains past the
/// outflow face, which are appended to `record` (id, mass, time) instead.
inline std::vector<std::size_t> kept_grains(const Outflow& out, bool remove, const double* x, const std::uint64_t* gid,
                                            const double* mass, std::size_t n, double time, OutflowRecord& record) {
  std::vector<std::size_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (remove && x[3 * i + out.axis] > out.position) {
      record.ids.push_back(gid[i]);
      record.masses.push_back(mass[i]);
      record.times.push_back(time);
    } else {
      keep.push_back(i);
    }
  }
  return keep;
}

/// Sorts `order` (storage indices) by the Morton key of the grain's cell in `list`'s grid,
/// ties by global id: deterministic.
inline void morton_sort(std::vector<std::size_t>& order, const NeighborList& list, const double* x,
                        const std::uint64_t* gid, std::size_t n) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> key(n);
  for (std::size_t i : order) key[i] = {list.morton_key(x + 3 * i), gid[i]};
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
}

/// A per-grain column of `width` values per grain put in the new storage order (grain k is
/// the grain that was at new_to_old[k]).
template <class T>
void permute_per_grain(std::vector<T>& col, std::span<const std::size_t> new_to_old, std::size_t width) {
  std::vector<T> out(new_to_old.size() * width);
  for (std::size_t k = 0; k < new_to_old.size(); ++k)
    for (std::size_t w = 0; w < width; ++w) out[k * width + w] = col[new_to_old[k] * width + w];
  col.swap(out);
}

/// Per-grain wall histories (nw per grain) put in the new storage order.
template <class History>
void permute_wall_histories(std::vector<History>& wall_hist, const std::vector<std::size_t>& new_to_old, std::size_t nw) {
  permute_per_grain(wall_hist, new_to_old, nw);
}

}  // namespace lesdem::dem
