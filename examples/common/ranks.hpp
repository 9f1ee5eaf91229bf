// SPDX-License-Identifier: MIT
// The ranks of an example run as the example sees them. With one rank (parallel::Serial)
// nothing changes: every file has its usual name and the analysis reads the System itself.
// Over MPI z slabs: rank 0 writes what is written once (progress, tables, plots, the grains'
// VTK and files), every rank writes its own checkpoints ("state.rank<r>of<N>.bin"), a
// decision taken on a wall clock (a periodic checkpoint, a wall-time limit) is taken by every
// rank alike, and the grains are gathered onto rank 0 for the analysis (GrainsOnRoot).
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/progress.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/gather_grains.hpp"
#include "lesdem/parallel/gather.hpp"

namespace lesdem::examples {

/// The ranks a run is split over (Comm: parallel::Serial or parallel::Mpi).
template <class Comm>
class Ranks {
 public:
  explicit Ranks(Comm comm = {}) : comm_(comm) {}
  const Comm& comm() const { return comm_; }
  bool root() const { return comm_.rank() == 0; }  ///< the rank that writes what is written once
  bool split() const { return comm_.size() > 1; }  ///< more than one rank
  int size() const { return comm_.size(); }
  /// `f` itself on one rank; "<stem>.rank<r>of<N><ext>" beside it for rank r of N.
  std::filesystem::path own_file(const std::filesystem::path& f) const {
    if (!split()) return f;
    return f.parent_path() / (f.stem().string() + ".rank" + std::to_string(comm_.rank()) + "of" + std::to_string(comm_.size()) +
                              f.extension().string());
  }
  /// True on every rank when `b` is true on any: a decision each rank takes on its own clock.
  bool any(bool b) const { return comm_.max(static_cast<std::int64_t>(b ? 1 : 0)) > 0; }
  /// The progress line's options: quiet on every rank but the root.
  ProgressOptions progress(ProgressOptions o) const {
    if (!root()) o.mode = ProgressMode::quiet;
    return o;
  }
  /// `os` on the root (unless quiet); a stream that discards on the other ranks.
  std::ostream& log(std::ostream& os, bool quiet = false) const { return root() && !quiet ? os : discard_; }

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c; }
  };
  Comm comm_;
  inline static NullBuffer null_buffer_{};
  inline static std::ostream discard_{&null_buffer_};
};

/// The grains as one rank sees all of them, for the analysis: the System itself on one rank;
/// over ranks, on the root, a copy of every rank's owned grains sorted by global id and of
/// every rank's outflow record sorted by time and id, made by refresh() (collective: every
/// rank calls it at the same point; the others hold none).
template <class Grains>
class GrainsOnRoot {
 public:
  static constexpr bool has_rotation = Grains::has_rotation;
  using particles_type = typename Grains::particles_type;

  explicit GrainsOnRoot(const Grains& g) : g_(&g) {}
  /// Gathers the grains and the outflow record onto the root (over ranks; nothing to do on one).
  void refresh() {
    if (!split()) return;
    dem::gather_grains(g_->particles(), g_->size(), g_->comm(), copy_);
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
  const dem::OutflowRecord& outflow() const { return split() ? outflow_ : g_->outflow(); }  ///< every grain removed so far (root)
  double time() const { return g_->time(); }                                            ///< s, the same on every rank

 private:
  bool split() const { return g_->comm().size() > 1; }
  const Grains* g_;
  particles_type copy_;
  dem::OutflowRecord outflow_;
};

}  // namespace lesdem::examples
