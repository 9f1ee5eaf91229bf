// SPDX-License-Identifier: MIT
// A channel flow's state as a ParaView .vtr (or, over MPI ranks, a .pvtr of per-rank pieces):
// the staggered velocity averaged to cell centres (ParaView has no notion of faces), the
// pressure, the eddy viscosity where the subgrid model stores one, and any further cell
// arrays the caller has (a void fraction, say).
#pragma once
#include <cstddef>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/io/vtk.hpp"
#include "lesdem/io/vtk_pieces.hpp"
#include "lesdem/parallel/gather.hpp"

namespace lesdem::io {

namespace detail {
/// The cell arrays of the planes of `flow` held here (a ChannelFlow's slab: every plane on one
/// rank): the velocity averaged to the cell centres, the pressure and (where the subgrid
/// model stores one) the eddy viscosity.
struct FlowCells {
  std::vector<double> vel, p, nu_t;
  bool with_nu_t = false;  // the flow stores an eddy viscosity (Flow::has_nu_t)
  template <class Flow>
  explicit FlowCells(const Flow& flow) : with_nu_t(Flow::has_nu_t) {
    const auto& grid = flow.grid();
    const int nx = grid.nx(), ny = grid.ny(), nz = flow.slab().nz;
    const auto sx = static_cast<std::size_t>(nx), sy = static_cast<std::size_t>(ny);
    const std::size_t cells = sx * sy * static_cast<std::size_t>(nz);
    vel.resize(3 * cells), p.resize(cells), nu_t.resize(Flow::has_nu_t ? cells : 0);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = static_cast<std::size_t>(i) + sx * (static_cast<std::size_t>(j) + sy * static_cast<std::size_t>(k));
          vel[3 * c] = 0.5 * (flow.u()(i, j, k) + flow.u()(i + 1, j, k));
          vel[3 * c + 1] = 0.5 * (flow.v()(i, j, k) + flow.v()(i, j + 1, k));
          vel[3 * c + 2] = 0.5 * (flow.w()(i, j, k) + flow.w()(i, j, k + 1));
          p[c] = flow.p()(i, j, k);
          if constexpr (Flow::has_nu_t) nu_t[c] = flow.nu_t()(i, j, k);
        }
  }
  /// The arrays as the file lists them, `extra` after the flow's own.
  std::vector<VtkArray> arrays(const std::vector<VtkArray>& extra) const {
    std::vector<VtkArray> a{VtkArray("velocity", std::span<const double>(vel), 3), VtkArray("p", std::span<const double>(p))};
    if (with_nu_t) a.emplace_back("nu_t", std::span<const double>(nu_t));
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
};

/// The x and z cell-face coordinates of the whole grid (y comes from the grid as it is).
template <class Grid>
std::pair<std::vector<double>, std::vector<double>> xz_faces(const Grid& grid) {
  std::vector<double> x(static_cast<std::size_t>(grid.nx()) + 1), z(static_cast<std::size_t>(grid.nz()) + 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i) * grid.dx();
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = static_cast<double>(k) * grid.dz();
  return {std::move(x), std::move(z)};
}

/// A fault in `extra` (not one tuple per cell held here; not Float64 where the arrays are
/// gathered), decided alike on every rank so that none waits in a later collective; thrown
/// on every rank, before anything is written.
template <class Comm>
void check_extra_over_ranks(const Comm& comm, const std::vector<VtkArray>& extra, std::size_t cells, bool gathered) {
  std::string fault;
  for (const auto& a : extra)
    if ((gathered && std::string(a.vtk_type()) != "Float64") || a.tuples() != cells)
      fault = "VTK array '" + a.name() + "' of rank " + std::to_string(comm.rank()) + ": " + std::to_string(a.tuples()) + " " + a.vtk_type() + " tuples";
  if (parallel::any_rank(comm, !fault.empty()))
    throw Error(fault.empty() ? "VTK extra arrays (another rank's)" : fault, "refused",
                std::string(gathered ? "Float64, " : "") + "one tuple per cell of this rank's planes");
}
}  // namespace detail

/// Writes `flow` (a fluid::ChannelFlow<...>) to `path` as a rectilinear grid on its cell
/// faces: cell arrays "velocity" (3 components, the mean of each cell's two faces), "p",
/// "nu_t" (only when Flow::has_nu_t) and `extra` (one tuple per cell, x fastest). Written
/// atomically; a wrongly sized extra array is refused with lesdem::Error, nothing written.
/// A flow in z slabs over MPI ranks: every rank calls it with its own planes' cells in
/// `extra` (Float64 arrays), the planes are gathered in order onto rank 0, and rank 0 writes
/// the whole grid's file, the same as one rank would write (write_flow_pieces writes the
/// same frame without the gather).
template <class Flow>
void write_flow_vtr(const std::filesystem::path& path, const Flow& flow, const std::vector<VtkArray>& extra = {}) {
  const auto& grid = flow.grid();
  detail::FlowCells mine(flow);
  std::vector<VtkArray> more = extra;
  std::vector<std::vector<double>> gathered;  // the whole grid's arrays on rank 0; `more` views them
  if (flow.slab().nz != grid.nz()) {  // over ranks: the planes gathered onto rank 0
    const auto& comm = flow.comm();
    detail::check_extra_over_ranks(comm, extra, mine.p.size(), true);
    auto gather = [&](std::span<const double> values) { return parallel::gather_to_root(comm, values); };
    gathered.push_back(gather(mine.vel)), gathered.push_back(gather(mine.p));
    if constexpr (Flow::has_nu_t) gathered.push_back(gather(mine.nu_t));
    for (const auto& a : extra)
      gathered.push_back(gather(std::span<const double>(static_cast<const double*>(a.data()), a.values())));
    if (comm.rank() != 0) return;
    mine.vel = std::move(gathered[0]), mine.p = std::move(gathered[1]);
    if constexpr (Flow::has_nu_t) mine.nu_t = std::move(gathered[2]);
    const std::size_t first_extra = Flow::has_nu_t ? 3 : 2;
    more.clear();
    for (std::size_t e = 0; e < extra.size(); ++e)
      more.emplace_back(extra[e].name(), std::span<const double>(gathered[first_extra + e]), extra[e].components());
  }
  const auto [x, z] = detail::xz_faces(grid);
  write_vtr(path, x, grid.y_faces(), z, mine.arrays(more));
}

/// Writes `flow` as a .pvtr at `path` and one .vtr piece per rank that holds planes, named
/// `<stem>_<rank>.vtr` beside it: each rank writes its own planes (their cells and `extra`,
/// as write_flow_vtr takes them), no rank gathers the grid. The .pvtr is written by rank 0
/// after every piece is complete, so it never lists a missing file; a piece that cannot be
/// written throws lesdem::Error on every rank and no .pvtr is written. A serial flow is one
/// piece. Collective over the flow's ranks.
template <class Flow>
void write_flow_pieces(const std::filesystem::path& path, const Flow& flow, const std::vector<VtkArray>& extra = {}) {
  const auto& grid = flow.grid();
  const auto& comm = flow.comm();
  const auto& slab = flow.slab();
  const detail::FlowCells mine(flow);
  detail::check_extra_over_ranks(comm, extra, mine.p.size(), false);
  const std::vector<VtkArray> arrays = mine.arrays(extra);
  auto piece_name = [&](int r) { return path.stem().string() + "_" + std::to_string(r) + ".vtr"; };
  const auto [x, z] = detail::xz_faces(grid);
  const auto sx = x.size(), sy = grid.y_faces().size();
  // A rank that fails to write its piece (a full disk, say) must not leave the others waiting:
  // the outcome is agreed on, which also holds rank 0 until every piece is on disk.
  std::string failed;
  if (slab.nz > 0) {
    try {
      const std::span<const double> z_mine(z.data() + slab.k_begin, static_cast<std::size_t>(slab.nz) + 1);
      write_vtr(path.parent_path() / piece_name(comm.rank()), x, grid.y_faces(), z_mine, arrays, {},
                {0, 0, static_cast<std::size_t>(slab.k_begin)});
    } catch (const std::exception& e) {
      failed = e.what();
    }
  }
  if (parallel::any_rank(comm, !failed.empty()))
    throw Error("VTK piece " + (failed.empty() ? std::string("of another rank") : piece_name(comm.rank())),
                failed.empty() ? "not written" : failed, "every rank's piece written");
  if (comm.rank() != 0) return;
  std::vector<VtkArrayInfo> declared;
  for (const auto& a : arrays) declared.push_back(VtkArrayInfo::of(a));
  std::vector<VtkPiece> pieces;
  for (int r = 0; r < comm.size(); ++r)
    if (const auto s = fluid::z_slab(grid.nz(), comm.size(), r); s.nz > 0)
      pieces.push_back({{0, 0, static_cast<std::size_t>(s.k_begin)}, {sx, sy, static_cast<std::size_t>(s.nz) + 1}, piece_name(r)});
  write_pvtr(path, {sx, sy, z.size()}, declared, pieces);
}

/// One frame of `flow` in `dir` under `stem`: over several ranks the pieces and their .pvtr
/// (write_flow_pieces), otherwise one .vtr (write_flow_vtr). Returns the file name a .pvd
/// lists. Collective over the flow's ranks.
template <class Flow>
std::string write_flow_frame(const std::filesystem::path& dir, const std::string& stem, const Flow& flow,
                             const std::vector<VtkArray>& extra = {}) {
  if (flow.comm().size() > 1) {
    write_flow_pieces(dir / (stem + ".pvtr"), flow, extra);
    return stem + ".pvtr";
  }
  write_flow_vtr(dir / (stem + ".vtr"), flow, extra);
  return stem + ".vtr";
}

}  // namespace lesdem::io
