// SPDX-License-Identifier: MIT
// Every rank's owned grains copied onto one rank, sorted by global id: what an analysis or an
// output written by one rank reads when the grains are split over z slabs (a bed map, flux
// planes, a VTK frame, a file of the grains' state). The order is the global ids' whatever
// the rank count, so what is computed from the copy does not depend on how the grains were
// split. A collective call; its cost is one copy of the grains per call (one message from each
// rank to the root), against the whole simulation's state per interval.
#pragma once
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "lesdem/dem/field.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/dem/slab_exchange.hpp"

namespace lesdem::dem {

/// Copies the first `owned` grains of every rank's `p` (every field, bit for bit) into `out`
/// on rank `root`, sorted by global id; `out` is left empty on the other ranks. Collective:
/// every rank calls it with the same root. `out`'s id counter is not touched.
/// \param owned grains of `p` this rank owns (its first ones: the ghosts follow them)
template <class Comm, class... Fields>
void gather_grains(const Particles<Fields...>& p, std::size_t owned, const Comm& comm, Particles<Fields...>& out, int root = 0) {
  constexpr std::size_t each = detail::packed_size<Fields...>();
  constexpr int count_tag = 7301, grains_tag = 7302;
  out.truncate(0);
  if (comm.rank() != root) {  // one count, then the packed grains, to the root
    std::vector<double> buf;
    buf.reserve(owned * each);
    for (std::size_t i = 0; i < owned; ++i) detail::pack_grain(p, i, buf, 0.0);
    const double n = static_cast<double>(buf.size());
    comm.sendrecv(std::span<const double>(&n, 1), root, std::span<double>(), root, count_tag);
    comm.sendrecv(std::span<const double>(buf), root, std::span<double>(), root, grains_tag);
    return;
  }
  for (std::size_t i = 0; i < owned; ++i) {  // the root's own, then each rank's in rank order
    const std::size_t k = out.add_copy();
    (std::copy_n(p.template data<Fields>() + Fields::components * i, Fields::components, out.template data<Fields>() + Fields::components * k), ...);
  }
  std::vector<double> buf;
  for (int r = 0; r < comm.size(); ++r) {
    if (r == root) continue;
    double n = 0.0;
    comm.sendrecv(std::span<const double>(), r, std::span<double>(&n, 1), r, count_tag);
    buf.assign(static_cast<std::size_t>(n), 0.0);
    comm.sendrecv(std::span<const double>(), r, std::span<double>(buf), r, grains_tag);
    detail::unpack_grains(out, std::span<const double>(buf));
  }
  const std::uint64_t* id = out.template data<field::GlobalId>();
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [id](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  out.permute(order);
}

}  // namespace lesdem::dem
