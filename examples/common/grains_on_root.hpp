// SPDX-License-Identifier: MIT
// The grains of a scene split over MPI ranks as one rank (the root) sees all of them, for an
// analysis or an output written once: a copy of every rank's owned grains and outflow record.
// With one rank it is the System itself, no copy.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/gather_grains.hpp"
#include "lesdem/parallel/gather.hpp"

namespace lesdem::examples {

/// The grains as one rank sees all of them, for the analysis: the System itself on one rank;
/// over ranks, on the root, a copy of every rank's owned grains sorted by global id, made by
/// refresh() (every interval), and of every rank's outflow record sorted by time and id, made
/// by refresh_outflow() (only before the record is written: it grows over the run). Both are
/// collective: every rank calls them at the same point; the other ranks hold none.
template <class Grains>
class GrainsOnRoot {
 public:
  static constexpr bool has_rotation = Grains::has_rotation;
  using particles_type = typename Grains::particles_type;

  explicit GrainsOnRoot(const Grains& g) : g_(&g) {}
  /// Gathers the grains onto the root (over ranks; nothing to do on one).
  void refresh() {
    if (split()) dem::gather_grains(g_->particles(), g_->size(), g_->comm(), copy_);
  }
  /// Gathers the grains removed at the outflow onto the root (over ranks; nothing to do on one).
  void refresh_outflow() {
    if (!split()) return;
    const auto& mine = g_->outflow();
    std::vector<double> rows;  // id (its bits), mass, time per removed grain
    for (std::size_t q = 0; q < mine.size(); ++q) rows.insert(rows.end(), {std::bit_cast<double>(mine.ids[q]), mine.masses[q], mine.times[q]});
    const std::vector<double> all = parallel::gather_to_root(g_->comm(), std::span<const double>(rows));
    std::vector<std::size_t> order(all.size() / 3);
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto id = [&](std::size_t q) { return std::bit_cast<std::uint64_t>(all[3 * q]); };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return all[3 * a + 2] != all[3 * b + 2] ? all[3 * a + 2] < all[3 * b + 2] : id(a) < id(b);
    });
    outflow_ = {};
    for (std::size_t q : order) outflow_.ids.push_back(id(q)), outflow_.masses.push_back(all[3 * q + 1]), outflow_.times.push_back(all[3 * q + 2]);
  }
  const particles_type& particles() const { return split() ? copy_ : g_->particles(); }  ///< every grain (root), ordered by id over ranks
  std::size_t size() const { return split() ? copy_.size() : g_->size(); }              ///< grains in particles()
  const dem::OutflowRecord& outflow() const { return split() ? outflow_ : g_->outflow(); }  ///< every grain removed (root; at the last refresh_outflow)
  double time() const { return g_->time(); }                                            ///< s, the same on every rank

 private:
  bool split() const { return g_->comm().size() > 1; }
  const Grains* g_;
  particles_type copy_;
  dem::OutflowRecord outflow_;
};

}  // namespace lesdem::examples
