// SPDX-License-Identifier: MIT
// Contact histories carried across a neighbour-list rebuild: every touching pair of the new
// list gets the history its two grains had in the old list (flipped when the pair's order
// swapped), so a tangential spring survives rebuilds, re-sorts and removals.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "lesdem/dem/contact_pass.hpp"
#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/detail/pair_geometry.hpp"
#include "lesdem/dem/neighbor_list.hpp"

namespace lesdem::dem {

/// The old list's rows and histories, kept across a rebuild.
template <class History>
struct OldContacts {
  std::vector<std::uint32_t> offsets;    ///< row starts of the old list (old indices)
  std::vector<std::uint32_t> neighbors;  ///< j of every entry of the old list (old indices)
  std::vector<History> history;          ///< one per old list entry
  bool empty() const { return offsets.empty(); }  ///< no old list (nothing to carry)
};

/// Index a grain had in the old list: new_to_old[i] (a removal or re-sort), or i itself
/// while it was there (nullptr: same indices, grains past old_n are new).
struct OldIndex {
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();  ///< a new grain
  const std::vector<std::size_t>* new_to_old;  ///< current index -> old index, or null
  std::size_t old_n;                           ///< grains of the old list (when new_to_old is null)
  /// The old index of grain i, or none.
  std::size_t operator()(std::size_t i) const {
    if (new_to_old) return (*new_to_old)[i];
    return i < old_n ? i : none;
  }
};

/// hist[k] for every touching entry k of `list` from `old` (hist already sized and reset).
template <class History>
void carry_histories(const NeighborList& list, const GrainColumns& g, const OldContacts<History>& old,
                     OldIndex old_index, detail::GrainLoops loops, History* hist) {
  const std::uint32_t* off = list.offsets();
  const std::uint32_t* nb = list.neighbors();
  const std::uint8_t* img = list.images();
  const auto& sh = list.shifts();
  const double* x = g.x;
  const double* rad = g.radius;
  loops.for_each("lesdem::dem::history_carry", 0, static_cast<std::ptrdiff_t>(g.n), [&](std::ptrdiff_t ii) {
    const auto i = static_cast<std::size_t>(ii);
    const std::size_t oi = old_index(i);
    if (oi == OldIndex::none) return;
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nb[k];
      const detail::Separation s = detail::separation(x, i, j, sh[img[k]]);
      if (!detail::touching(s.r2, rad[i] + rad[j])) continue;  // not touching: no history to carry
      const std::size_t oj = old_index(j);
      if (oj == OldIndex::none) continue;
      bool found = false;
      for (std::uint32_t q = old.offsets[oi]; q < old.offsets[oi + 1]; ++q)
        if (old.neighbors[q] == oj) { hist[k] = old.history[q]; found = true; break; }
      if (!found)
        for (std::uint32_t q = old.offsets[oj]; q < old.offsets[oj + 1]; ++q)
          if (old.neighbors[q] == oi) { hist[k] = old.history[q].flipped(); break; }
    }
  });
}

}  // namespace lesdem::dem
