// SPDX-License-Identifier: MIT
// The grains' side of the z-slab decomposition (fluid/z_slab.hpp): a rank owns the grains
// whose centres lie in its slab of the periodic span, the same planes as its fluid slab, so
// a grain and the cells it touches are on one rank. Two exchanges with the neighbouring
// slabs, both by sendrecv around the ring of the ranks that hold planes: migration (grains
// whose centres left the slab go to the slab they entered, with every field, their global
// id included) and ghosts (copies of the neighbours' grains within a width of this slab's
// faces, shifted across the periodic wrap so that they sit next to it). Both keep a fixed
// order, so a run repeats bit for bit at a given rank count.
#pragma once
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::dem {

/// The part of the periodic span [0, lz) whose grains one rank owns.
struct GrainSlab {
  double z_lo = 0.0;  ///< centres z in [z_lo, z_hi) are owned here, m
  double z_hi = 1.0;  ///< see z_lo, m
  double lz = 1.0;    ///< the periodic span, m
  int rank = 0;       ///< this rank
  int holders = 1;    ///< ranks 0 .. holders-1 hold slabs; the others own no grain
  int ranks = 1;      ///< ranks of the decomposition
  int nz_total = 1;   ///< fluid planes the span is split by
  bool holds() const { return rank < holders; }  ///< whether this rank owns a slab
  int prev() const { return (rank + holders - 1) % holders; }  ///< the slab below (periodic)
  int next() const { return (rank + 1) % holders; }            ///< the slab above (periodic)
  bool owns(double z) const { return z >= z_lo && z < z_hi; }  ///< whether centre z (in [0, lz)) is owned here
  /// The slab of another rank r of the same decomposition.
  GrainSlab of(int r) const;
};

/// The grain slab of `rank` when nz_total fluid planes of a span lz are split as z_slab splits
/// them over `ranks`: [k_begin dz, k_end dz) with dz = lz / nz_total (the last slab ends at lz
/// exactly).
inline GrainSlab grain_slab(int nz_total, double lz, int ranks, int rank) {
  if (!(lz > 0.0) || !std::isfinite(lz)) throw Error("grain_slab lz", std::to_string(lz), "> 0, finite (m)");
  const fluid::ZSlab s = fluid::z_slab(nz_total, ranks, rank);
  const double dz = lz / nz_total;
  GrainSlab g;
  g.rank = rank, g.holders = fluid::slab_holders(nz_total, ranks), g.lz = lz, g.ranks = ranks, g.nz_total = nz_total;
  g.z_lo = s.k_begin * dz;
  g.z_hi = s.k_end() == nz_total ? lz : s.k_end() * dz;
  if (s.nz == 0) g.z_lo = g.z_hi = lz;  // owns nothing
  return g;
}
inline GrainSlab GrainSlab::of(int r) const { return grain_slab(nz_total, lz, ranks, r); }

/// The grain slab of this rank of comm (a parallel::Communicator).
template <class Comm>
GrainSlab grain_slab(int nz_total, double lz, const Comm& comm) {
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::grain_slab(nz, lz, comm): Comm must model parallel::Communicator");
  return grain_slab(nz_total, lz, comm.size(), comm.rank());
}

/// What one migration moved.
struct MigrationCount {
  std::size_t sent_down = 0;      ///< grains sent to the previous slab
  std::size_t sent_up = 0;        ///< grains sent to the next slab
  std::size_t received = 0;       ///< grains that entered this slab
};

namespace detail {
// Every field of grain i appended as doubles (integers bit for bit: a global id through
// bit_cast, the material widened), in the store's field order.
template <class F, class... Fields>
void pack_field(const Particles<Fields...>& p, std::size_t i, std::vector<double>& out) {
  const auto* col = p.template data<F>();
  using T = typename F::value_type;
  for (int c = 0; c < F::components; ++c) {
    const T v = col[F::components * i + static_cast<std::size_t>(c)];
    if constexpr (std::is_same_v<T, double>) out.push_back(v);
    else if constexpr (sizeof(T) == sizeof(double)) out.push_back(std::bit_cast<double>(v));
    else out.push_back(static_cast<double>(v));
  }
}
template <class F, class... Fields>
void unpack_field(Particles<Fields...>& p, std::size_t i, const double*& in) {
  auto* col = p.template data<F>();
  using T = typename F::value_type;
  for (int c = 0; c < F::components; ++c, ++in) {
    T& v = col[F::components * i + static_cast<std::size_t>(c)];
    if constexpr (std::is_same_v<T, double>) v = *in;
    else if constexpr (sizeof(T) == sizeof(double)) v = std::bit_cast<T>(*in);
    else v = static_cast<T>(*in);
  }
}
template <class... Fields>
constexpr std::size_t packed_size() { return (static_cast<std::size_t>(Fields::components) + ...); }
// Where the position starts in a packed grain (the components of the fields before it).
template <class... Fields>
constexpr std::size_t position_offset() {
  std::size_t off = 0;
  bool found = false;
  ((found = found || std::is_same_v<Fields, field::Position>, off += found ? 0 : static_cast<std::size_t>(Fields::components)), ...);
  return off;
}
// Grain i packed, its centre's z moved by z_shift (a ghost across the periodic wrap).
template <class... Fields>
void pack_grain(const Particles<Fields...>& p, std::size_t i, std::vector<double>& out, double z_shift) {
  const std::size_t first = out.size();
  (pack_field<Fields>(p, i, out), ...);
  if (z_shift != 0.0) out[first + position_offset<Fields...>() + 2] += z_shift;
}
// Appends the grains of a packed buffer (their global ids kept).
template <class... Fields>
void unpack_grains(Particles<Fields...>& p, std::span<const double> in) {
  constexpr std::size_t each = packed_size<Fields...>();
  const double* q = in.data();
  for (std::size_t g = 0; g < in.size() / each; ++g) {
    const std::size_t i = p.add();
    (unpack_field<Fields>(p, i, q), ...);
  }
}
// Sends `down` to the previous slab and `up` to the next, receives what they send here:
// counts first (the payload sizes), then the payloads. Returns (from previous, from next).
template <class Comm>
std::pair<std::vector<double>, std::vector<double>> swap_with_neighbours(const GrainSlab& s, const Comm& comm,
                                                                         const std::vector<double>& down,
                                                                         const std::vector<double>& up, int tag) {
  double n_down = static_cast<double>(down.size()), n_up = static_cast<double>(up.size()), from_next = 0, from_prev = 0;
  comm.sendrecv(std::span<const double>(&n_down, 1), s.prev(), std::span<double>(&from_next, 1), s.next(), tag);
  comm.sendrecv(std::span<const double>(&n_up, 1), s.next(), std::span<double>(&from_prev, 1), s.prev(), tag + 1);
  std::vector<double> prev_in(static_cast<std::size_t>(from_prev)), next_in(static_cast<std::size_t>(from_next));
  comm.sendrecv(std::span<const double>(down), s.prev(), std::span<double>(next_in), s.next(), tag + 2);
  comm.sendrecv(std::span<const double>(up), s.next(), std::span<double>(prev_in), s.prev(), tag + 3);
  return {std::move(prev_in), std::move(next_in)};
}
}  // namespace detail

/// Moves every grain whose centre left this rank's slab to the slab it entered. Centres are
/// wrapped into [0, lz) first. Afterwards the store holds the grains it kept, in their order,
/// then those from the previous slab, then those from the next, each in its sender's order.
/// Collective over the ranks of comm. Throws lesdem::Error on every rank, before any grain
/// moves, when a centre moved beyond the neighbouring slab (migrations run at every neighbour
/// rebuild, when no grain has moved more than half the skin) or a rank that holds no slab
/// holds grains.
template <class Comm, class... Fields>
MigrationCount migrate(Particles<Fields...>& p, const GrainSlab& s, const Comm& comm) {
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::migrate(grains, slab, comm): Comm must model parallel::Communicator");
  MigrationCount count;
  // A fault found on one rank stops every rank (the others would wait in the exchange).
  std::string fault, value, accepted;
  auto stop_if_any = [&]() {
    if (comm.max(std::int64_t{fault.empty() ? 0 : 1}) == 0) return;
    if (fault.empty()) throw Error("dem::migrate (a fault on another rank)", "see that rank's error", "every grain within reach");
    throw Error(fault, value, accepted);
  };
  if (!s.holds()) {
    if (!p.empty()) fault = "dem::migrate grains on rank " + std::to_string(s.rank) + " (it holds no slab)", value = std::to_string(p.size()), accepted = "0";
    stop_if_any();
    return count;
  }
  double* x = p.template data<field::Position>();
  for (std::size_t i = 0; i < p.size(); ++i) {
    double& z = x[3 * i + 2];
    if (z < 0.0 || z >= s.lz) z -= s.lz * std::floor(z / s.lz);
    if (z >= s.lz) z = 0.0;
  }
  if (s.holders == 1) return stop_if_any(), count;
  const GrainSlab below = s.of(s.prev()), above = s.of(s.next());
  std::vector<double> down, up;
  std::vector<std::size_t> kept;
  kept.reserve(p.size());
  const double mid = 0.5 * (s.z_lo + s.z_hi);  // which face a grain crossed: its periodic offset from here
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = x[3 * i + 2];
    if (s.owns(z)) {
      kept.push_back(i);
      continue;
    }
    double off = z - mid;
    off -= s.lz * std::floor(off / s.lz + 0.5);
    const bool to_prev = off < 0.0;
    const GrainSlab& target = to_prev ? below : above;
    if (!target.owns(z) && fault.empty()) {
      fault = "dem::migrate grain " + std::to_string(p.template get<field::GlobalId>(i)) + " at z (rank " + std::to_string(s.rank) + ")";
      value = std::to_string(z);
      accepted = "inside the slab [" + std::to_string(s.z_lo) + ", " + std::to_string(s.z_hi) +
                 ") or a neighbouring one (it moved more than a slab between migrations)";
    }
    detail::pack_grain(p, i, to_prev ? down : up, 0.0);
    ++(to_prev ? count.sent_down : count.sent_up);
  }
  stop_if_any();
  auto [from_prev, from_next] = detail::swap_with_neighbours(s, comm, down, up, 100);
  p.permute(kept);
  detail::unpack_grains(p, from_prev);
  detail::unpack_grains(p, from_next);
  constexpr std::size_t each = detail::packed_size<Fields...>();
  count.received = (from_prev.size() + from_next.size()) / each;
  return count;
}

/// Fills `ghosts` (cleared first) with copies of the neighbouring slabs' grains whose centres
/// lie within `width` (m: the contact cut-off plus the skin) of this slab's faces: those of
/// the previous slab first, then the next's, each in its owner's order, their z shifted by
/// -lz or +lz across the periodic wrap so that they lie next to this slab (below z_lo or from
/// z_hi up). Collective over the ranks of comm. One holder: no ghosts (the neighbour list's
/// periodic images pair a grain with itself across the wrap). Throws lesdem::Error when a slab
/// is thinner than `width` (ghosts would come from beyond the neighbours).
template <class Comm, class... Fields>
void exchange_ghosts(const Particles<Fields...>& p, const GrainSlab& s, double width, const Comm& comm,
                     Particles<Fields...>& ghosts) {
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::exchange_ghosts(...): Comm must model parallel::Communicator");
  // Checked alike on every rank (the same decomposition): none is left waiting.
  if (!(width >= 0.0) || !std::isfinite(width)) throw Error("dem::exchange_ghosts width", std::to_string(width), ">= 0, finite (m)");
  for (int r = 0; r < s.holders && s.holders > 1; ++r) {
    const GrainSlab o = s.of(r);
    if (o.z_hi - o.z_lo < width)
      throw Error("dem::exchange_ghosts width", std::to_string(width),
                  "<= the thinnest slab (" + std::to_string(o.z_hi - o.z_lo) + " m on rank " + std::to_string(r) + "): fewer ranks or a thinner halo");
  }
  if (&ghosts == &p) throw Error("dem::exchange_ghosts ghosts", "the grains themselves", "a store of its own");
  ghosts.permute(std::span<const std::size_t>());
  if (!s.holds() || s.holders == 1) return;
  const double* x = p.template data<field::Position>();
  std::vector<double> down, up;
  // Sent down: the grains near the lower face (the previous slab's upper ghosts), shifted up
  // by lz when the previous slab is the last one (the wrap); sent up likewise.
  const double shift_down = s.rank == 0 ? s.lz : 0.0, shift_up = s.rank == s.holders - 1 ? -s.lz : 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = x[3 * i + 2];
    if (z < s.z_lo + width) detail::pack_grain(p, i, down, shift_down);
    if (z >= s.z_hi - width) detail::pack_grain(p, i, up, shift_up);
  }
  auto [from_prev, from_next] = detail::swap_with_neighbours(s, comm, down, up, 200);
  detail::unpack_grains(ghosts, from_prev);
  detail::unpack_grains(ghosts, from_next);
}

}  // namespace lesdem::dem
