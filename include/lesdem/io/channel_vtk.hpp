// SPDX-License-Identifier: MIT
// A channel flow's state as a ParaView .vtr: the staggered velocity averaged to cell centres
// (ParaView has no notion of faces), the pressure, the eddy viscosity where the subgrid model
// stores one, and any further cell arrays the caller has (a void fraction, say).
#pragma once
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/vtk.hpp"
#include "lesdem/parallel/gather.hpp"

namespace lesdem::io {

/// Writes `flow` (a fluid::ChannelFlow<...>) to `path` as a rectilinear grid on its cell
/// faces: cell arrays "velocity" (3 components, the mean of each cell's two faces), "p",
/// "nu_t" (only when Flow::has_nu_t) and `extra` (one tuple per cell, x fastest). Written
/// atomically; a wrongly sized extra array is refused with lesdem::Error, nothing written.
/// A flow in z slabs over MPI ranks: every rank calls it with its own planes' cells in
/// `extra` (Float64 arrays), the planes are gathered in order onto rank 0, and rank 0 writes
/// the whole grid's file, the same as one rank would write.
template <class Flow>
void write_flow_vtr(const std::filesystem::path& path, const Flow& flow, const std::vector<VtkArray>& extra = {}) {
  const auto& grid = flow.grid();
  const int nx = grid.nx(), ny = grid.ny(), nz_all = grid.nz();
  int nz = nz_all;  // the planes held here
  if constexpr (requires { flow.slab().nz; }) nz = flow.slab().nz;
  const auto sx = static_cast<std::size_t>(nx), sy = static_cast<std::size_t>(ny), sz = static_cast<std::size_t>(nz);
  const std::size_t cells = sx * sy * sz;
  std::vector<double> vel(3 * cells), p(cells), nu_t(Flow::has_nu_t ? cells : 0);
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
  std::vector<std::vector<double>> gathered;  // over ranks: the whole grid's arrays, on rank 0
  std::vector<VtkArray> more = extra;
  if (nz != nz_all) {
    if constexpr (requires { flow.comm(); }) {
      const auto& comm = flow.comm();
      std::string fault;  // decided alike on every rank, so that none waits in a gather
      for (const auto& a : extra)
        if (std::string(a.vtk_type()) != "Float64" || a.tuples() != cells)
          fault = "VTK array '" + a.name() + "' over ranks: " + std::to_string(a.tuples()) + " " + a.vtk_type() + " tuples";
      if (parallel::any_rank(comm, !fault.empty()))
        throw Error(fault.empty() ? "write_flow_vtr extra arrays (another rank's)" : fault, "refused",
                    "Float64, one tuple per cell of this rank's planes");
      auto gather = [&](std::span<const double> mine) { return parallel::gather_to_root(comm, mine); };
      gathered.push_back(gather(vel)), gathered.push_back(gather(p));
      if constexpr (Flow::has_nu_t) gathered.push_back(gather(nu_t));
      for (const auto& a : extra)
        gathered.push_back(gather(std::span<const double>(static_cast<const double*>(a.data()), a.values())));
      if (comm.rank() != 0) return;
      vel = std::move(gathered[0]), p = std::move(gathered[1]);
      if constexpr (Flow::has_nu_t) nu_t = std::move(gathered[2]);
      const std::size_t first_extra = Flow::has_nu_t ? 3 : 2;
      more.clear();
      for (std::size_t e = 0; e < extra.size(); ++e)
        more.emplace_back(extra[e].name(), std::span<const double>(gathered[first_extra + e]), extra[e].components());
    }
  }
  std::vector<double> x(sx + 1), z(static_cast<std::size_t>(nz_all) + 1);
  for (std::size_t i = 0; i <= sx; ++i) x[i] = static_cast<double>(i) * grid.dx();
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = static_cast<double>(k) * grid.dz();
  std::vector<VtkArray> arrays{VtkArray("velocity", std::span<const double>(vel), 3), VtkArray("p", std::span<const double>(p))};
  if constexpr (Flow::has_nu_t) arrays.emplace_back("nu_t", std::span<const double>(nu_t));
  arrays.insert(arrays.end(), more.begin(), more.end());
  write_vtr(path, x, grid.y_faces(), z, arrays);
}

}  // namespace lesdem::io
