// SPDX-License-Identifier: MIT
// The contract of a communicator, the policy a distributed part is given: which rank this
// is of how many, the reductions every rank must agree on, a barrier, and the paired
// send/receive of a halo exchange. Serial (one rank, no MPI) and Mpi model it; a part written
// against the concept runs unchanged on either.
#pragma once
#include <concepts>
#include <cstdint>
#include <span>

namespace lesdem::parallel {

/// Nominal opt-in tag of the Communicator role.
struct communicator_tag {};

/// A communicator: a cheap copyable handle whose every rank calls the collectives in the same
/// order.
template <class C>
concept Communicator =
    std::same_as<typename C::category, communicator_tag> &&  // opted in
    std::copyable<C> &&                                      // a handle, passed by value
    requires(const C c, double x, std::int64_t n, std::span<double> xs, std::span<const double> in, int r) {
      { c.rank() } -> std::same_as<int>;                 // this rank, in [0, size())
      { c.size() } -> std::same_as<int>;                 // ranks, >= 1
      { c.sum(x) } -> std::same_as<double>;              // over all ranks, in rank order (same bits on every rank)
      { c.sum(n) } -> std::same_as<std::int64_t>;        // exact
      { c.max(x) } -> std::same_as<double>;              // over all ranks
      { c.max(n) } -> std::same_as<std::int64_t>;        // over all ranks
      { c.sum_in_place(xs) } -> std::same_as<void>;      // element-wise sum of a vector, in rank order
      { c.barrier() } -> std::same_as<void>;             // every rank waits for all
      { c.sendrecv(in, r, xs, r, r) } -> std::same_as<void>;  // send to one rank, receive from another
    };

/// True on every rank when `yes` is true on any: a fault or a decision one rank finds (a grain
/// out of reach, a non-finite field, a wall clock past its mark) made every rank's, so that
/// none is left waiting in the next collective. Collective.
template <Communicator Comm>
bool any_rank(const Comm& comm, bool yes) {
  return comm.max(static_cast<std::int64_t>(yes ? 1 : 0)) > 0;
}

}  // namespace lesdem::parallel
