// SPDX-License-Identifier: MIT
// The MPI communicator (only when LESDEM_HAS_MPI is defined, i.e. linked through
// lesdem::lesdem configured with LESDEM_WITH_MPI=ON): a non-owning handle on an MPI_Comm.
// Sums of doubles gather every rank's value and add them in rank order, so that every rank
// gets the same bits and a run repeats bit for bit at a given rank count (MPI_Allreduce
// promises neither); integer sums and maxima are exact and use MPI_Allreduce.
#pragma once
#if defined(LESDEM_HAS_MPI)
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <mpi.h>

#include "lesdem/core/error.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::parallel {

/// What this process has sent through parallel::Mpi, every handle counting into it: the
/// communication volumes of a step (bench/mpi's scaling programs print them per interval and
/// scripts/scaling projects from them), never read by the computation.
struct MpiTraffic {
  std::int64_t messages = 0;          ///< point-to-point messages to another rank (sendrecv)
  std::int64_t bytes = 0;             ///< their payload, bytes
  std::int64_t collectives = 0;       ///< reductions and gathers (sum, max, sum_in_place)
  std::int64_t collective_bytes = 0;  ///< this rank's contribution to them, bytes
  std::int64_t all_to_all = 0;        ///< all-to-all exchanges (FFTW-MPI's transposes, counted by the solver)
  std::int64_t all_to_all_bytes = 0;  ///< what this rank sends to the others in them, bytes
};

/// An MPI communicator. MPI errors abort (MPI's default handler, MPI_ERRORS_ARE_FATAL): a
/// failed collective leaves no rank a state to continue from.
class Mpi {
 public:
  using category = communicator_tag;

  /// Wraps `comm` (not duplicated, not freed). The program calls MPI_Init before and
  /// MPI_Finalize after every use; throws lesdem::Error otherwise.
  explicit Mpi(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    int initialised = 0, finalised = 0;
    MPI_Initialized(&initialised);
    MPI_Finalized(&finalised);
    if (!initialised || finalised)
      throw Error("MPI state for parallel::Mpi", initialised ? "finalised" : "not initialised",
                  "between MPI_Init and MPI_Finalize");
    if (comm == MPI_COMM_NULL) throw Error("parallel::Mpi comm", "MPI_COMM_NULL", "a valid communicator");
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }

  MPI_Comm native() const { return comm_; }  ///< the wrapped communicator, for MPI and FFTW-MPI calls
  /// This process's traffic so far (reset it by assigning `MpiTraffic{}`).
  static MpiTraffic& traffic() {
    static MpiTraffic t;
    return t;
  }
  int rank() const { return rank_; }        ///< this rank, in [0, size())
  int size() const { return size_; }        ///< ranks in the communicator

  /// Sum over all ranks, added in rank order (the same bits on every rank, run after run).
  double sum(double x) const {
    collective(sizeof x);
    std::vector<double>& all = gathered(static_cast<std::size_t>(size_));
    MPI_Allgather(&x, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_);
    double s = 0.0;
    for (int r = 0; r < size_; ++r) s += all[static_cast<std::size_t>(r)];
    return s;
  }
  /// Exact sum over all ranks.
  std::int64_t sum(std::int64_t n) const {
    collective(sizeof n);
    std::int64_t s = 0;
    MPI_Allreduce(&n, &s, 1, MPI_INT64_T, MPI_SUM, comm_);
    return s;
  }
  /// Maximum over all ranks.
  double max(double x) const {
    collective(sizeof x);
    double m = 0.0;
    MPI_Allreduce(&x, &m, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return m;
  }
  /// Maximum over all ranks.
  std::int64_t max(std::int64_t n) const {
    collective(sizeof n);
    std::int64_t m = 0;
    MPI_Allreduce(&n, &m, 1, MPI_INT64_T, MPI_MAX, comm_);
    return m;
  }
  /// Element-wise sum over all ranks of `xs` (the same length on every rank), added in rank
  /// order; the result replaces `xs` on every rank. Gathers size() copies: for profiles and
  /// a few scalars, not for fields.
  void sum_in_place(std::span<double> xs) const {
    const int n = count("parallel::Mpi::sum_in_place size", xs.size());
    collective(xs.size_bytes());
    std::vector<double>& all = gathered(static_cast<std::size_t>(n) * static_cast<std::size_t>(size_));
    MPI_Allgather(xs.data(), n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, comm_);
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int r = 0; r < size_; ++r) s += all[static_cast<std::size_t>(r) * n + i];
      xs[static_cast<std::size_t>(i)] = s;
    }
  }
  /// Every rank waits for all.
  void barrier() const { MPI_Barrier(comm_); }

  /// Sends `send` to rank `dest` and receives `recv` from rank `source` in one step
  /// (MPI_Sendrecv: no deadlock when every rank of a ring calls it at once). The message
  /// from `source` must hold exactly recv.size() values; throws lesdem::Error otherwise.
  /// \param send the values sent to `dest`
  /// \param recv the values received from `source`
  /// \param dest, source ranks in [0, size()); may be this rank
  /// \param tag in [0, 32767] (the smallest MPI_TAG_UB the standard allows)
  void sendrecv(std::span<const double> send, int dest, std::span<double> recv, int source, int tag) const {
    require_rank("parallel::Mpi::sendrecv dest", dest);
    require_rank("parallel::Mpi::sendrecv source", source);
    if (tag < 0 || tag > 32767) throw Error("parallel::Mpi::sendrecv tag", std::to_string(tag), "[0, 32767]");
    const int ns = count("parallel::Mpi::sendrecv send size", send.size());
    const int nr = count("parallel::Mpi::sendrecv recv size", recv.size());
    if (dest != rank_) ++traffic().messages, traffic().bytes += static_cast<std::int64_t>(send.size_bytes());
    MPI_Status status;
    MPI_Sendrecv(send.data(), ns, MPI_DOUBLE, dest, tag, recv.data(), nr, MPI_DOUBLE, source, tag, comm_, &status);
    int got = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &got);
    if (got != nr)
      throw Error("parallel::Mpi::sendrecv values received from rank " + std::to_string(source), std::to_string(got),
                  std::to_string(nr) + " (recv.size())");
  }

 private:
  // The gathered values of a sum: one buffer per thread, grown and never shrunk, so that
  // the sums of every coupling interval allocate nothing after the first.
  static std::vector<double>& gathered(std::size_t n) {
    static thread_local std::vector<double> buffer;
    if (buffer.size() < n) buffer.resize(n);
    return buffer;
  }
  void collective(std::size_t bytes) const {
    if (size_ > 1) ++traffic().collectives, traffic().collective_bytes += static_cast<std::int64_t>(bytes);
  }
  void require_rank(const char* what, int r) const {
    if (r < 0 || r >= size_) throw Error(what, std::to_string(r), "[0, " + std::to_string(size_ - 1) + "]");
  }
  static int count(const char* what, std::size_t n) {
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw Error(what, std::to_string(n), "<= 2^31 - 1 (an MPI count)");
    return static_cast<int>(n);
  }
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};
static_assert(Communicator<Mpi>);

}  // namespace lesdem::parallel
#else
namespace lesdem::parallel {
/// Declared only: this build has no MPI. Naming it fails with "incomplete type
/// lesdem::parallel::Mpi"; configure lesdem with -DLESDEM_WITH_MPI=ON (Open MPI and
/// FFTW-MPI installed: scripts/test-mpi installs them) and link lesdem::lesdem.
class Mpi;
}  // namespace lesdem::parallel
#endif
