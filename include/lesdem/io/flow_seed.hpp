// SPDX-License-Identifier: MIT
// A flow seed: the velocity of a developed channel flow in single precision with the grid
// it was computed on, to start a spin-up from instead of from rest. A channel at rest takes
// several seconds of flow (minutes of wall time) to become turbulent; a seed on the same grid
// needs only a short run for the flow to forget the rounding and rebuild its pressure. It is
// a starting field, never a restart: the clock, the pressure and the statistics start afresh.
// Stored in the checkpoint container (named records, checksum, atomic write).
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"

namespace lesdem::io {

namespace detail {
inline constexpr const char* flow_seed_kind = "lesdem flow seed (single-precision u, v, w)";

inline std::vector<float> to_float(std::span<const double> v) { return std::vector<float>(v.begin(), v.end()); }
}  // namespace detail

/// Writes the velocity of `flow` (a fluid::ChannelFlow) and its grid to `path`, atomically.
template <class Flow>
void write_flow_seed(const std::filesystem::path& path, const Flow& flow) {
  if constexpr (requires { flow.comm(); })
    if (flow.comm().size() > 1)
      throw Error("write_flow_seed of a flow over ranks", std::to_string(flow.comm().size()) + " ranks", "1 (a seed holds the whole grid)");
  const auto& g = flow.grid();
  CheckpointWriter w;
  w.put("seed/kind", std::string(detail::flow_seed_kind));
  w.put("seed/nx", std::int64_t{g.nx()});
  w.put("seed/ny", std::int64_t{g.ny()});
  w.put("seed/nz", std::int64_t{g.nz()});
  w.put("seed/lx", g.lx());
  w.put("seed/lz", g.lz());
  w.put("seed/yf", g.y_faces());
  w.put("seed/bulk_velocity", flow.bulk_velocity());
  w.put("seed/time", flow.time());
  w.put("seed/u", detail::to_float(flow.u().span()));
  w.put("seed/v", detail::to_float(flow.v().span()));
  w.put("seed/w", detail::to_float(flow.w().span()));
  w.write(path);
}

namespace detail {
/// True when the open seed `r` was written on the grid of `flow`; throws lesdem::Error when
/// `r` is not a flow seed.
template <class Flow>
bool seed_grid_matches(const CheckpointReader& r, const Flow& flow) {
  r.expect_string("seed/kind", flow_seed_kind);
  const auto& g = flow.grid();
  return r.get_int64("seed/nx") == g.nx() && r.get_int64("seed/ny") == g.ny() && r.get_int64("seed/nz") == g.nz() &&
         r.get_double("seed/lx") == g.lx() && r.get_double("seed/lz") == g.lz() &&
         r.template get_vector<double>("seed/yf") == g.y_faces();
}
}  // namespace detail

/// True when the seed at `path` was written on the grid of `flow` (same cells, lengths and
/// wall-normal faces); false for another grid. Throws lesdem::Error for a file that is not a
/// readable flow seed.
template <class Flow>
bool flow_seed_matches(const std::filesystem::path& path, const Flow& flow) {
  return detail::seed_grid_matches(CheckpointReader(path), flow);
}

/// Replaces the velocity of `flow` by the seed at `path` (pressure, clock and statistics are
/// left as they are). A flow in z slabs over MPI ranks takes its own planes of the seed (and
/// their neighbours as its ghosts), so a seed of the whole grid starts a split run. Throws
/// lesdem::Error, the flow untouched, for an unreadable file or a seed of another grid.
template <class Flow>
void read_flow_seed(const std::filesystem::path& path, Flow& flow) {
  const CheckpointReader r(path);
  if (!detail::seed_grid_matches(r, flow))
    throw Error("flow seed " + path.string() + " grid", "another grid", "the grid of this flow (cells, lengths, y faces)");
  const auto u = r.template get_vector<float>("seed/u");
  const auto v = r.template get_vector<float>("seed/v");
  const auto w = r.template get_vector<float>("seed/w");
  // Planes are the fields' outermost index: this rank's (ghosts included) are a contiguous
  // run of the whole grid's, starting at its first plane's lower neighbour.
  std::size_t k_begin = 0, planes_elsewhere = 0;
  if constexpr (requires { flow.slab(); })
    k_begin = static_cast<std::size_t>(flow.slab().k_begin),
    planes_elsewhere = static_cast<std::size_t>(flow.slab().nz_total - flow.slab().nz);
  auto fits = [&](const std::vector<float>& from, const auto& to) {
    return from.size() == to.size() + planes_elsewhere * static_cast<std::size_t>(to.stride_k());
  };
  if (!fits(u, flow.u()) || !fits(v, flow.v()) || !fits(w, flow.w()))
    throw Error("flow seed " + path.string() + " field sizes", std::to_string(u.size()), "the sizes of this flow's fields");
  auto copy = [&](const std::vector<float>& from, auto& to) {
    const std::size_t first = k_begin * static_cast<std::size_t>(to.stride_k());
    const std::span<double> dst = to.span();
    for (std::size_t q = 0; q < dst.size(); ++q) dst[q] = from[first + q];
  };
  copy(u, flow.u()), copy(v, flow.v()), copy(w, flow.w());
}

}  // namespace lesdem::io
