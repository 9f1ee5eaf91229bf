// SPDX-License-Identifier: MIT
// The fluid's decomposition over ranks: slabs of whole x-y planes along z (spanwise,
// periodic), so every rank holds whole y columns and the wall-normal tridiagonal solves stay
// local. The split is FFTW-MPI's block distribution, ceil(nz / ranks) planes per rank and the
// rest on the last ones (a rank may hold none), so the slab pressure solver takes fields in
// this layout as they are.
#pragma once
#include <algorithm>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::fluid {

/// The planes k in [k_begin, k_begin + nz) of a grid of nz_total planes held by one rank.
struct ZSlab {
  int nz_total = 1;  ///< planes of the whole grid
  int k_begin = 0;   ///< first global plane held (nz_total where nz = 0)
  int nz = 1;        ///< planes held, >= 0
  int k_end() const { return k_begin + nz; }  ///< one past the last global plane held
  /// Whether global plane k is held here.
  bool holds(int k) const { return k >= k_begin && k < k_end(); }
};

/// The slab of `rank` out of `ranks` over nz_total planes: blocks of ceil(nz_total / ranks).
/// \param nz_total >= 1; \param ranks >= 1; \param rank in [0, ranks)
inline ZSlab z_slab(int nz_total, int ranks, int rank) {
  if (nz_total < 1) throw Error("z_slab nz_total", std::to_string(nz_total), ">= 1");
  if (ranks < 1) throw Error("z_slab ranks", std::to_string(ranks), ">= 1");
  if (rank < 0 || rank >= ranks) throw Error("z_slab rank", std::to_string(rank), "[0, " + std::to_string(ranks - 1) + "]");
  const int block = (nz_total + ranks - 1) / ranks;
  const int begin = static_cast<int>(std::min<long long>(static_cast<long long>(rank) * block, nz_total));
  return ZSlab{nz_total, begin, std::min(block, nz_total - begin)};
}

/// Ranks of `ranks` that hold planes of nz_total in z_slab's blocks: ranks 0 .. holders-1.
inline int slab_holders(int nz_total, int ranks) {
  const int block = (nz_total + ranks - 1) / ranks;
  return (nz_total + block - 1) / block;
}

/// The slab this rank of `comm` holds (the whole grid for parallel::Serial).
/// \tparam Comm a parallel::Communicator
template <class Comm>
ZSlab z_slab(int nz_total, const Comm& comm) {
  static_assert(parallel::Communicator<Comm>,
                "lesdem::fluid::z_slab(nz, comm): Comm must model parallel::Communicator "
                "(see lesdem/parallel/communicator.hpp)");
  return z_slab(nz_total, comm.size(), comm.rank());
}

}  // namespace lesdem::fluid
