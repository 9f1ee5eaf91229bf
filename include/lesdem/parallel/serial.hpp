// SPDX-License-Identifier: MIT
// The default communicator: one rank, no MPI anywhere. Reductions return their argument and a
// send/receive to oneself is a copy, so a halo exchange written for many ranks does the
// periodic wrap of a single one.
#pragma once
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::parallel {

/// Rank 0 of 1.
struct Serial {
  using category = communicator_tag;

  int rank() const { return 0; }  ///< always 0
  int size() const { return 1; }  ///< always 1
  double sum(double x) const { return x; }                ///< x itself
  std::int64_t sum(std::int64_t n) const { return n; }    ///< n itself
  double max(double x) const { return x; }                ///< x itself
  std::int64_t max(std::int64_t n) const { return n; }    ///< n itself
  void sum_in_place(std::span<double>) const {}           ///< leaves the values as they are
  void barrier() const {}                                 ///< nothing to wait for

  /// Copies `send` into `recv`: the only partner of rank 0 is rank 0.
  /// \param send the values sent
  /// \param dest, source must be 0
  /// \param recv as many values as `send`
  /// \param tag any value >= 0
  void sendrecv(std::span<const double> send, int dest, std::span<double> recv, int source, int tag) const {
    if (dest != 0) throw Error("Serial::sendrecv dest", std::to_string(dest), "0 (the only rank)");
    if (source != 0) throw Error("Serial::sendrecv source", std::to_string(source), "0 (the only rank)");
    if (tag < 0) throw Error("Serial::sendrecv tag", std::to_string(tag), ">= 0");
    if (recv.size() != send.size())
      throw Error("Serial::sendrecv recv size", std::to_string(recv.size()), std::to_string(send.size()) + " (the size sent)");
    std::copy(send.begin(), send.end(), recv.begin());
  }
};
static_assert(Communicator<Serial>);

}  // namespace lesdem::parallel
