// SPDX-License-Identifier: MIT
// Contact histories across a z-slab migration. A rank's neighbour list holds every pair with
// at least one grain it owns (its own pairs once, each pair with a ghost on both ranks), so
// the rank that owned a grain at the last rebuild holds the true history of each of its
// contacts. When a grain moves to another slab, the histories of its contacts go with it
// (keyed by the two global ids), and the receiving rank takes them for the pairs it did not
// hold before: those of the arriving grain with grains that are not its own.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <algorithm>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/neighbor_list.hpp"

namespace lesdem::dem {

namespace detail {
template <class History>
inline constexpr std::size_t history_doubles = sizeof(History) / sizeof(double);
template <class History>
void check_history_layout() {
  static_assert(std::is_trivially_copyable_v<History> && sizeof(History) % sizeof(double) == 0,
                "lesdem::dem: a distributed System sends contact histories as doubles: the history type must be trivially "
                "copyable and a whole number of doubles");
}
// True when h differs from a fresh history (a contact that has built up a spring).
template <class History>
bool holds_something(const History& h) {
  const History fresh{};
  return std::memcmp(static_cast<const void*>(&h), static_cast<const void*>(&fresh), sizeof(History)) != 0;
}
}  // namespace detail

/// Appends (gid_i, gid_j, history of the pair as seen from i) to `down` or `up` for every
/// entry of the last list whose history holds something and one of whose grains leaves this
/// slab: `leaving` maps the global id of every leaving grain to its side (-1 the previous
/// slab, +1 the next). `list_gids` are the global ids of the list's grains at its build.
template <class History>
void pack_leaving_histories(const NeighborList& list, const History* hist, const std::vector<std::uint64_t>& list_gids,
                            const std::unordered_map<std::uint64_t, int>& leaving, std::vector<double>& down,
                            std::vector<double>& up) {
  detail::check_history_layout<History>();
  constexpr std::size_t hd = detail::history_doubles<History>;
  const std::uint32_t* off = list.offsets();
  const std::uint32_t* nb = list.neighbors();
  auto put = [&](std::vector<double>& out, std::uint64_t gi, std::uint64_t gj, const History& h) {
    const std::size_t at = out.size();
    out.resize(at + 2 + hd);
    std::memcpy(&out[at], &gi, sizeof(double));
    std::memcpy(&out[at + 1], &gj, sizeof(double));
    std::memcpy(&out[at + 2], static_cast<const void*>(&h), sizeof(History));
  };
  for (std::size_t i = 0; i < list.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      if (!detail::holds_something(hist[k])) continue;
      const std::uint64_t gi = list_gids[i], gj = list_gids[nb[k]];
      const auto li = leaving.find(gi), lj = leaving.find(gj);
      const int si = li == leaving.end() ? 0 : li->second, sj = lj == leaving.end() ? 0 : lj->second;
      if (si != 0) put(si < 0 ? down : up, gi, gj, hist[k]);
      if (sj != 0 && sj != si) put(sj < 0 ? down : up, gi, gj, hist[k]);
    }
}

/// The histories that came with arriving grains, by the pair of global ids. Kept by its user
/// from one rebuild to the next (clear(), add(), ready()), it allocates nothing once grown.
template <class History>
class ArrivedHistories {
 public:
  /// Forgets every entry (the storage is kept).
  void clear() { by_pair_.clear(); }
  /// Adds the entries of a buffer written by pack_leaving_histories.
  void add(const std::vector<double>& in) {
    detail::check_history_layout<History>();
    constexpr std::size_t each = 2 + detail::history_doubles<History>;
    if (in.size() % each != 0) throw Error("dem: contact histories received", std::to_string(in.size()) + " values", "a multiple of " + std::to_string(each));
    for (std::size_t q = 0; q < in.size(); q += each) {
      Entry e;
      std::memcpy(&e.gi, &in[q], sizeof(double));
      std::memcpy(&e.gj, &in[q + 1], sizeof(double));
      std::memcpy(static_cast<void*>(&e.h), &in[q + 2], sizeof(History));
      by_pair_.push_back(e);
    }
  }
  /// Orders what was added for find() (a pair sent twice, from both sides, carries the same history).
  void ready() {
    std::sort(by_pair_.begin(), by_pair_.end(), [](const Entry& a, const Entry& b) { return a.gi != b.gi ? a.gi < b.gi : a.gj < b.gj; });
  }
  bool empty() const { return by_pair_.empty(); }  ///< nothing arrived
  /// The history of the pair (gi, gj) as seen from gi, if it arrived (after ready()).
  bool find(std::uint64_t gi, std::uint64_t gj, History& out) const {
    if (const Entry* e = at(gi, gj)) return out = e->h, true;
    if (const Entry* e = at(gj, gi)) return out = e->h.flipped(), true;
    return false;
  }

 private:
  struct Entry {
    std::uint64_t gi = 0, gj = 0;
    History h{};
  };
  const Entry* at(std::uint64_t gi, std::uint64_t gj) const {
    const auto it = std::lower_bound(by_pair_.begin(), by_pair_.end(), std::make_pair(gi, gj), [](const Entry& e, const std::pair<std::uint64_t, std::uint64_t>& k) {
      return e.gi != k.first ? e.gi < k.first : e.gj < k.second;
    });
    return it != by_pair_.end() && it->gi == gi && it->gj == gj ? &*it : nullptr;
  }
  std::vector<Entry> by_pair_;
};

}  // namespace lesdem::dem
