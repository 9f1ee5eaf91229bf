// SPDX-License-Identifier: MIT
// The ranks of an example run as the example sees them. With one rank (parallel::Serial)
// nothing changes: every file has its usual name and the analysis reads the System itself.
// Over MPI z slabs: rank 0 writes what is written once (progress, tables, plots, the grains'
// VTK and files), every rank writes its own checkpoints ("state.rank<r>of<N>.bin"), a
// decision taken on a wall clock (a periodic checkpoint, a wall-time limit) is taken by every
// rank alike; the grains are gathered onto rank 0 for the analysis by GrainsOnRoot
// (grains_on_root.hpp).
#pragma once
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <string>

#include "lesdem/core/progress.hpp"
#include "lesdem/parallel/communicator.hpp"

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
  bool any(bool b) const { return parallel::any_rank(comm_, b); }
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

}  // namespace lesdem::examples
