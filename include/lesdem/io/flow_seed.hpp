// SPDX-License-Identifier: MIT
// A flow seed: the velocity of a developed channel flow in single precision with the grid
// it was computed on, to start a spin-up from instead of from rest. A channel at rest takes
// several seconds of flow (minutes of wall time) to become turbulent; a seed on the same grid
// needs only a short run for the flow to forget the rounding and rebuild its pressure. It is
// a starting field, never a restart: the clock, the pressure and the statistics start afresh.
// Stored in the checkpoint container (named records, checksum, atomic write).
#pragma once
#include <cmath>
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
/// How many times the open seed `r` fits the grid of `flow` along z: 1 when it was written on
/// that grid, m > 1 when the flow's grid is the seed's repeated m times spanwise (same x and y,
/// m times the planes and the length), 0 for another grid. Throws lesdem::Error when `r` is not
/// a flow seed.
template <class Flow>
int seed_tiles(const CheckpointReader& r, const Flow& flow) {
  r.expect_string("seed/kind", flow_seed_kind);
  const auto& g = flow.grid();
  const std::int64_t nzs = r.get_int64("seed/nz");
  if (r.get_int64("seed/nx") != g.nx() || r.get_int64("seed/ny") != g.ny() || r.get_double("seed/lx") != g.lx() ||
      r.template get_vector<double>("seed/yf") != g.y_faces() || nzs < 1 || g.nz() % nzs != 0)
    return 0;
  const auto m = static_cast<int>(g.nz() / nzs);
  const double lzs = r.get_double("seed/lz");
  if (m == 1) return lzs == g.lz() ? 1 : 0;
  return std::abs(m * lzs - g.lz()) <= 1e-12 * g.lz() ? m : 0;  // the same dz, to rounding
}
}  // namespace detail

/// True when the seed at `path` fits the grid of `flow`: written on it (same cells, lengths and
/// wall-normal faces), or on a grid that it repeats a whole number of times spanwise; false
/// for another grid. Throws lesdem::Error for a file that is not a readable flow seed.
template <class Flow>
bool flow_seed_matches(const std::filesystem::path& path, const Flow& flow) {
  return detail::seed_tiles(CheckpointReader(path), flow) > 0;
}

/// Replaces the velocity of `flow` by the seed at `path` (pressure, clock and statistics are
/// left as they are). A flow m times as wide as the seed (flow_seed_matches) takes it repeated
/// m times along z: a start for a wider channel from a developed narrow one, whose copies
/// drift apart as the flow runs. A flow in z slabs over MPI ranks takes its own planes (and
/// their neighbours as its ghosts). Throws lesdem::Error, the flow untouched, for an
/// unreadable file or a seed of another grid.
template <class Flow>
void read_flow_seed(const std::filesystem::path& path, Flow& flow) {
  const CheckpointReader r(path);
  const int tiles = detail::seed_tiles(r, flow);
  if (tiles == 0)
    throw Error("flow seed " + path.string() + " grid", "another grid",
                "the grid of this flow (cells, lengths, y faces), or one it repeats spanwise");
  const auto u = r.template get_vector<float>("seed/u");
  const auto v = r.template get_vector<float>("seed/v");
  const auto w = r.template get_vector<float>("seed/w");
  const int nz_seed = static_cast<int>(r.get_int64("seed/nz"));
  int k_begin = 0, nz_here = flow.grid().nz();  // this rank's planes (all of them on one rank)
  if constexpr (requires { flow.slab(); }) k_begin = flow.slab().k_begin, nz_here = flow.slab().nz;
  // A field's planes (its outermost index, ghosts included) each hold stride_k values.
  auto fits = [&](const std::vector<float>& from, const auto& to) {
    return from.size() == static_cast<std::size_t>(nz_seed + 2) * static_cast<std::size_t>(to.stride_k()) &&
           to.span().size() == static_cast<std::size_t>(nz_here + 2) * static_cast<std::size_t>(to.stride_k());
  };
  if (!fits(u, flow.u()) || !fits(v, flow.v()) || !fits(w, flow.w()))
    throw Error("flow seed " + path.string() + " field sizes", std::to_string(u.size()), "the sizes of this flow's fields");
  auto copy = [&](const std::vector<float>& from, auto& to) {
    const auto plane = static_cast<std::size_t>(to.stride_k());
    const std::span<double> dst = to.span();
    for (int k = -1; k <= nz_here; ++k) {  // local plane k is global plane k + k_begin; the seed's repeats
      const int kg = k + k_begin;
      // Inside the seed's own range its planes as written (ghosts included: one tile is the
      // seed itself); beyond it, the periodic image.
      const int ks = tiles == 1 ? kg : ((kg % nz_seed) + nz_seed) % nz_seed;
      const std::size_t at = static_cast<std::size_t>(ks + 1) * plane, to_at = static_cast<std::size_t>(k + 1) * plane;
      for (std::size_t q = 0; q < plane; ++q) dst[to_at + q] = from[at + q];
    }
  };
  copy(u, flow.u()), copy(v, flow.v()), copy(w, flow.w());
}

}  // namespace lesdem::io
