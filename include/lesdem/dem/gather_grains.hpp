// SPDX-License-Identifier: MIT
// Every rank's owned grains copied onto one rank, sorted by global id: what an analysis or an
// output written by one rank reads when the grains are split over z slabs (a bed map, flux
// planes, a VTK frame, a file of the grains' state). The order is the global ids' whatever
// the rank count, so what is computed from the copy does not depend on how the grains were
// split. A collective call; its cost is one copy of the grains per call (a message from each
// rank to the root).
#pragma once
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "lesdem/dem/field.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/dem/slab_exchange.hpp"
#include "lesdem/parallel/gather.hpp"

namespace lesdem::dem {

/// Copies the first `owned` grains of every rank's `p` (every field, bit for bit) into `out`
/// on rank `root`, sorted by global id; `out` is left empty on the other ranks. Collective:
/// every rank calls it with the same root. `out`'s id counter is not touched.
/// \param owned grains of `p` this rank owns (its first ones: the ghosts follow them)
template <class Comm, class... Fields>
void gather_grains(const Particles<Fields...>& p, std::size_t owned, const Comm& comm, Particles<Fields...>& out, int root = 0) {
  std::vector<double> mine;
  mine.reserve(owned * detail::packed_size<Fields...>());
  for (std::size_t i = 0; i < owned; ++i) detail::pack_grain(p, i, mine, 0.0);
  const std::vector<double> all = parallel::gather_to_root(comm, std::span<const double>(mine), root);
  out.truncate(0);
  if (comm.rank() != root) return;
  detail::unpack_grains(out, std::span<const double>(all));
  const std::uint64_t* id = out.template data<field::GlobalId>();
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [id](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  out.permute(order);
}

}  // namespace lesdem::dem
