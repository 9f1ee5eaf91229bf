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

/// Which slab a centre z in [0, lz) lies in, seen from slab s: 0 its own, -1 the previous
/// (periodic offset from the slab's middle below zero), +1 the next.
inline int side_of(const GrainSlab& s, double z) {
  if (s.owns(z)) return 0;
  double off = z - 0.5 * (s.z_lo + s.z_hi);
  off -= s.lz * std::floor(off / s.lz + 0.5);
  return off < 0.0 ? -1 : 1;
}

/// Wraps a centre's z into [0, lz) as migrate does.
inline double wrapped_z(double z, double lz) {
  if (z < 0.0 || z >= lz) z -= lz * std::floor(z / lz);
  return z >= lz ? 0.0 : z;
}

/// Per-grain values that travel with the grains through migrate: `width` doubles per grain,
/// in storage order (a System's wall histories).
struct GrainRows {
  std::vector<double>* values = nullptr;  ///< width x grains values, permuted with the grains
  std::size_t width = 0;                  ///< values per grain
};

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
// Appends the grains of a packed buffer (their global ids kept, the store's id counter
// untouched), each followed by `width` values appended to *rows when rows is set.
template <class... Fields>
std::size_t unpack_grains(Particles<Fields...>& p, std::span<const double> in, std::vector<double>* rows = nullptr,
                          std::size_t width = 0) {
  const std::size_t each = packed_size<Fields...>() + width;
  const double* q = in.data();
  const std::size_t count = in.size() / each;
  for (std::size_t g = 0; g < count; ++g) {
    const std::size_t i = p.add_copy();
    (unpack_field<Fields>(p, i, q), ...);
    if (rows) rows->insert(rows->end(), q, q + width);
    q += width;
  }
  return count;
}
// Sends `down` to the previous slab and `up` to the next, receives what they send here into
// prev_in and next_in (resized; their storage kept from call to call): counts first (the
// payload sizes), then the payloads.
template <class Comm>
void swap_with_neighbours(const GrainSlab& s, const Comm& comm, const std::vector<double>& down, const std::vector<double>& up,
                          std::vector<double>& prev_in, std::vector<double>& next_in, int tag) {
  double n_down = static_cast<double>(down.size()), n_up = static_cast<double>(up.size()), from_next = 0, from_prev = 0;
  comm.sendrecv(std::span<const double>(&n_down, 1), s.prev(), std::span<double>(&from_next, 1), s.next(), tag);
  comm.sendrecv(std::span<const double>(&n_up, 1), s.next(), std::span<double>(&from_prev, 1), s.prev(), tag + 1);
  prev_in.resize(static_cast<std::size_t>(from_prev)), next_in.resize(static_cast<std::size_t>(from_next));
  comm.sendrecv(std::span<const double>(down), s.prev(), std::span<double>(next_in), s.next(), tag + 2);
  comm.sendrecv(std::span<const double>(up), s.next(), std::span<double>(prev_in), s.prev(), tag + 3);
}
}  // namespace detail

/// migrate's send, receive and reorder buffers: kept by a caller that migrates repeatedly (a
/// System at every neighbour rebuild), so a migration allocates nothing once they have grown.
struct MigrationBuffers {
  std::vector<double> down, up, from_prev, from_next, kept_rows;
  std::vector<std::size_t> kept;
};

/// Moves every grain whose centre left this rank's slab to the slab it entered. Centres are
/// wrapped into [0, lz) first. Afterwards the store holds the grains it kept, in their order,
/// then those from the previous slab, then those from the next, each in its sender's order.
/// Collective over the ranks of comm. Throws lesdem::Error on every rank, before any grain
/// moves, when a centre moved beyond the neighbouring slab (migrations run at every neighbour
/// rebuild, when no grain has moved more than half the skin) or a rank that holds no slab
/// holds grains.
template <class Comm, class... Fields>
MigrationCount migrate(Particles<Fields...>& p, const GrainSlab& s, const Comm& comm, GrainRows rows, MigrationBuffers& buf) {
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::migrate(grains, slab, comm): Comm must model parallel::Communicator");
  MigrationCount count;
  // A fault found on one rank stops every rank (the others would wait in the exchange).
  std::string fault, value, accepted;
  auto stop_if_any = [&]() {
    if (!parallel::any_rank(comm, !fault.empty())) return;
    if (fault.empty()) throw Error("dem::migrate (a fault on another rank)", "see that rank's error", "every grain within reach");
    throw Error(fault, value, accepted);
  };
  if (!s.holds()) {
    if (!p.empty()) fault = "dem::migrate grains on rank " + std::to_string(s.rank) + " (it holds no slab)", value = std::to_string(p.size()), accepted = "0";
    stop_if_any();
    return count;
  }
  if (rows.values && rows.values->size() != rows.width * p.size())
    throw Error("dem::migrate rows", std::to_string(rows.values->size()) + " values",
                std::to_string(rows.width) + " per grain (" + std::to_string(rows.width * p.size()) + ")");
  double* x = p.template data<field::Position>();
  for (std::size_t i = 0; i < p.size(); ++i) x[3 * i + 2] = wrapped_z(x[3 * i + 2], s.lz);
  if (s.holders == 1) return stop_if_any(), count;
  const GrainSlab below = s.of(s.prev()), above = s.of(s.next());
  std::vector<double>&down = buf.down, &up = buf.up;
  std::vector<std::size_t>& kept = buf.kept;
  down.clear(), up.clear(), kept.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = x[3 * i + 2];
    const int side = side_of(s, z);  // which face a grain crossed: its periodic offset from here
    if (side == 0) {
      kept.push_back(i);
      continue;
    }
    const bool to_prev = side < 0;
    const GrainSlab& target = to_prev ? below : above;
    if (!target.owns(z) && fault.empty()) {
      fault = "dem::migrate grain " + std::to_string(p.template get<field::GlobalId>(i)) + " at z (rank " + std::to_string(s.rank) + ")";
      value = std::to_string(z);
      accepted = "inside the slab [" + std::to_string(s.z_lo) + ", " + std::to_string(s.z_hi) +
                 ") or a neighbouring one (it moved more than a slab between migrations)";
    }
    std::vector<double>& out = to_prev ? down : up;
    detail::pack_grain(p, i, out, 0.0);
    if (rows.values) out.insert(out.end(), rows.values->begin() + static_cast<std::ptrdiff_t>(rows.width * i),
                                rows.values->begin() + static_cast<std::ptrdiff_t>(rows.width * (i + 1)));
    ++(to_prev ? count.sent_down : count.sent_up);
  }
  stop_if_any();
  std::vector<double>&from_prev = buf.from_prev, &from_next = buf.from_next;
  detail::swap_with_neighbours(s, comm, down, up, from_prev, from_next, 100);
  p.permute(kept);
  if (rows.values) {
    std::vector<double>& kept_rows = buf.kept_rows;
    kept_rows.clear();
    for (std::size_t i : kept)
      kept_rows.insert(kept_rows.end(), rows.values->begin() + static_cast<std::ptrdiff_t>(rows.width * i),
                       rows.values->begin() + static_cast<std::ptrdiff_t>(rows.width * (i + 1)));
    rows.values->swap(kept_rows);
  }
  count.received = detail::unpack_grains(p, from_prev, rows.values, rows.width);
  count.received += detail::unpack_grains(p, from_next, rows.values, rows.width);
  return count;
}

/// migrate with buffers of its own (one migration; a caller that repeats keeps MigrationBuffers).
template <class Comm, class... Fields>
MigrationCount migrate(Particles<Fields...>& p, const GrainSlab& s, const Comm& comm, GrainRows rows = {}) {
  MigrationBuffers buf;
  return migrate(p, s, comm, rows, buf);
}

/// Which grains a rank sends as ghosts to each neighbouring slab, with the z shift across the
/// wrap, and how many it received: kept from one neighbour rebuild to the next, so that a
/// step refreshes the ghosts' moving fields (update_ghosts) without choosing them anew.
struct GhostPlan {
  std::vector<std::size_t> down;  ///< grains sent to the previous slab, in storage order
  std::vector<std::size_t> up;    ///< grains sent to the next slab, in storage order
  double shift_down = 0.0;        ///< z shift of the grains sent down (lz from the first slab), m
  double shift_up = 0.0;          ///< z shift of the grains sent up (-lz from the last slab), m
  std::size_t from_prev = 0;      ///< ghosts received from the previous slab (stored first)
  std::size_t from_next = 0;      ///< ghosts received from the next slab (stored after them)
  std::size_t ghosts() const { return from_prev + from_next; }  ///< ghosts received
  /// update_ghosts' buffers, kept from step to step (no allocation once grown).
  std::vector<double> send_down = {}, send_up = {}, recv_prev = {}, recv_next = {};
  /// No ghosts sent or received (the ghosts dropped); the buffers keep their storage.
  void forget() { down.clear(), up.clear(), from_prev = from_next = 0, shift_down = shift_up = 0.0; }
};

/// Fills `ghosts` (cleared first) with copies of the neighbouring slabs' grains whose centres
/// lie within `width` (m: the contact cut-off plus the skin) of this slab's faces: those of
/// the previous slab first, then the next's, each in its owner's order, their z shifted by
/// -lz or +lz across the periodic wrap so that they lie next to this slab (below z_lo or from
/// z_hi up). Returns the plan update_ghosts follows. Collective over the ranks of comm. One
/// holder: no ghosts (the neighbour list's periodic images pair a grain with itself across
/// the wrap). Throws lesdem::Error when a slab is thinner than `width` (ghosts would come
/// from beyond the neighbours). Refills `plan` in place: its buffers keep their storage, so a
/// caller that keeps the plan allocates nothing once they have grown.
template <class Comm, class... Fields>
void exchange_ghosts(const Particles<Fields...>& p, const GrainSlab& s, double width, const Comm& comm,
                     Particles<Fields...>& ghosts, GhostPlan& plan) {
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
  ghosts.truncate(0);
  plan.forget();
  if (!s.holds() || s.holders == 1) return;
  const double* x = p.template data<field::Position>();
  // Sent down: the grains near the lower face (the previous slab's upper ghosts), shifted up
  // by lz when the previous slab is the last one (the wrap); sent up likewise.
  plan.shift_down = s.rank == 0 ? s.lz : 0.0, plan.shift_up = s.rank == s.holders - 1 ? -s.lz : 0.0;
  // Whole grains pass through update_ghosts' buffers (only their sizes differ).
  std::vector<double>&down = plan.send_down, &up = plan.send_up;
  down.clear(), up.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = x[3 * i + 2];
    if (z < s.z_lo + width) detail::pack_grain(p, i, down, plan.shift_down), plan.down.push_back(i);
    if (z >= s.z_hi - width) detail::pack_grain(p, i, up, plan.shift_up), plan.up.push_back(i);
  }
  detail::swap_with_neighbours(s, comm, down, up, plan.recv_prev, plan.recv_next, 200);
  plan.from_prev = detail::unpack_grains(ghosts, plan.recv_prev);
  plan.from_next = detail::unpack_grains(ghosts, plan.recv_next);
}

/// exchange_ghosts into a new plan.
template <class Comm, class... Fields>
GhostPlan exchange_ghosts(const Particles<Fields...>& p, const GrainSlab& s, double width, const Comm& comm,
                          Particles<Fields...>& ghosts) {
  GhostPlan plan;
  exchange_ghosts(p, s, width, comm, ghosts, plan);
  return plan;
}

/// Refreshes the moving fields (position, velocity and, where stored, angular velocity) of
/// the ghosts that `plan`'s exchange stored at [first_ghost, first_ghost + plan.ghosts()) of
/// p, from their owners' grains [0, first_ghost) of the same plan: one sendrecv each way, of
/// sizes both sides know from the plan, into the plan's buffers. Collective.
template <class Comm, class... Fields>
void update_ghosts(Particles<Fields...>& p, std::size_t first_ghost, GhostPlan& plan, const GrainSlab& s, const Comm& comm) {
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::update_ghosts(...): Comm must model parallel::Communicator");
  if (!s.holds() || s.holders == 1) return;
  if (first_ghost + plan.ghosts() != p.size())
    throw Error("dem::update_ghosts grains", std::to_string(p.size()), std::to_string(first_ghost + plan.ghosts()) + " (the owned grains and the plan's ghosts)");
  constexpr bool spin = Particles<Fields...>::template has<field::Omega>;
  constexpr std::size_t each = spin ? 9 : 6;
  double* x = p.template data<field::Position>();
  double* v = p.template data<field::Velocity>();
  double* w = nullptr;
  if constexpr (spin) w = p.template data<field::Omega>();
  auto pack = [&](const std::vector<std::size_t>& sent, double shift, std::vector<double>& out) {
    out.resize(each * sent.size());
    double* q = out.data();
    for (std::size_t i : sent) {
      for (int d = 0; d < 3; ++d) q[d] = x[3 * i + d], q[3 + d] = v[3 * i + d];
      q[2] += shift;
      if constexpr (spin)
        for (int d = 0; d < 3; ++d) q[6 + d] = w[3 * i + d];
      q += each;
    }
  };
  pack(plan.down, plan.shift_down, plan.send_down);
  pack(plan.up, plan.shift_up, plan.send_up);
  plan.recv_prev.resize(each * plan.from_prev), plan.recv_next.resize(each * plan.from_next);
  // The previous slab's upper ghosts are sent down; what comes from the next is its down.
  comm.sendrecv(std::span<const double>(plan.send_down), s.prev(), std::span<double>(plan.recv_next), s.next(), 300);
  comm.sendrecv(std::span<const double>(plan.send_up), s.next(), std::span<double>(plan.recv_prev), s.prev(), 301);
  auto unpack = [&](const std::vector<double>& in, std::size_t first) {
    const double* q = in.data();
    for (std::size_t i = first; i < first + in.size() / each; ++i, q += each) {
      for (int d = 0; d < 3; ++d) x[3 * i + d] = q[d], v[3 * i + d] = q[3 + d];
      if constexpr (spin)
        for (int d = 0; d < 3; ++d) w[3 * i + d] = q[6 + d];
    }
  };
  unpack(plan.recv_prev, first_ghost);
  unpack(plan.recv_next, first_ghost + plan.from_prev);
}

}  // namespace lesdem::dem
