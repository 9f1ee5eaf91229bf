// SPDX-License-Identifier: MIT
// Every rank's values put end to end on one rank, in rank order: what an output written by
// one rank needs from a state split over ranks (the cells of each rank's z planes, which are
// consecutive planes of the whole grid; the grains each rank owns). Built on the
// communicator's paired send/receive (a count, then the values), so any Communicator has it.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "lesdem/parallel/communicator.hpp"

namespace lesdem::parallel {

/// The concatenation of every rank's `mine`, rank 0's first, on rank `root`; empty on the
/// other ranks. Collective: every rank calls it with the same root.
template <Communicator Comm>
std::vector<double> gather_to_root(const Comm& comm, std::span<const double> mine, int root = 0) {
  constexpr int count_tag = 7301, values_tag = 7302;
  if (comm.rank() != root) {  // one count, then the values, to the root
    const double n = static_cast<double>(mine.size());
    comm.sendrecv(std::span<const double>(&n, 1), root, std::span<double>(), root, count_tag);
    comm.sendrecv(mine, root, std::span<double>(), root, values_tag);
    return {};
  }
  std::vector<double> all;
  for (int r = 0; r < comm.size(); ++r) {
    if (r == root) {
      all.insert(all.end(), mine.begin(), mine.end());
      continue;
    }
    double n = 0.0;
    comm.sendrecv(std::span<const double>(), r, std::span<double>(&n, 1), r, count_tag);
    const std::size_t at = all.size();
    all.resize(at + static_cast<std::size_t>(n));
    comm.sendrecv(std::span<const double>(), r, std::span<double>(all.data() + at, static_cast<std::size_t>(n)), r, values_tag);
  }
  return all;
}

}  // namespace lesdem::parallel
