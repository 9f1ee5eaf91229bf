// SPDX-License-Identifier: MIT
// The periodic ghost layers of a field held in z-slabs (z_slab.hpp). The x images are
// local. The z images come from the neighbouring slabs around the periodic ring of the
// ranks that hold planes: one whole x-y plane each way, sent as it lies in memory (a plane
// is contiguous, its ghost rows and columns included, so the x images filled first travel
// with it). Pure copies: every ghost equals the serial exchange_periodic's bit for bit.
#pragma once
#include <span>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::fluid {

/// Fills the x and z periodic ghost layers of f, this rank's slab of a field split over the
/// ranks of comm as z_slab(slab.nz_total, comm) splits it (throws lesdem::Error naming the
/// mismatch otherwise). Every rank of comm must call it. A rank holding no plane only takes
/// part; with one holder it is exchange_periodic(f).
/// \tparam Comm a parallel::Communicator
template <class Comm>
void exchange_periodic(Field& f, const ZSlab& slab, const Comm& comm) {
  static_assert(parallel::Communicator<Comm>,
                "lesdem::fluid::exchange_periodic(field, slab, comm): Comm must model parallel::Communicator "
                "(see lesdem/parallel/communicator.hpp)");
  const ZSlab expected = z_slab(slab.nz_total, comm);
  if (slab.k_begin != expected.k_begin || slab.nz != expected.nz)
    throw Error("exchange_periodic slab of rank " + std::to_string(comm.rank()),
                "planes [" + std::to_string(slab.k_begin) + ", " + std::to_string(slab.k_end()) + ")",
                "[" + std::to_string(expected.k_begin) + ", " + std::to_string(expected.k_end()) +
                    ") (z_slab(nz_total, comm))");
  if (f.nz() != slab.nz)
    throw Error("exchange_periodic field planes", std::to_string(f.nz()), std::to_string(slab.nz) + " (the slab's)");
  const int holders = slab_holders(slab.nz_total, comm.size());
  if (holders == 1) {
    if (slab.nz > 0) exchange_periodic(f);
    return;
  }
  if (slab.nz == 0) return;  // not in the ring
  exchange_periodic_x(f);
  const int nz = f.nz();
  const int rank = comm.rank(), prev = (rank + holders - 1) % holders, next = (rank + 1) % holders;
  const auto plane = static_cast<std::size_t>(f.stride_k());
  auto at = [&](int k) { return std::span<double>(f.data() + f.index(-1, -1, k), plane); };
  // The first plane goes to the previous slab's upper ghost, the last to the next one's lower.
  comm.sendrecv(at(0), prev, at(nz), next, 0);
  comm.sendrecv(at(nz - 1), next, at(-1), prev, 1);
}

/// update_ghosts for a slab: the wall ghosts, then the periodic images over the slabs (every
/// rank of comm calls it; with parallel::Serial it is update_ghosts(f)).
template <class Comm>
void update_ghosts(Field& f, const ZSlab& slab, const Comm& comm) {
  apply_wall_ghosts(f);
  exchange_periodic(f, slab, comm);
}

}  // namespace lesdem::fluid
