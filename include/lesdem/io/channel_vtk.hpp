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

namespace lesdem::io {

/// Writes `flow` (a fluid::ChannelFlow<...>) to `path` as a rectilinear grid on its cell
/// faces: cell arrays "velocity" (3 components, the mean of each cell's two faces), "p",
/// "nu_t" (only when Flow::has_nu_t) and `extra` (one tuple per cell, x fastest). Written
/// atomically; a wrongly sized extra array is refused with lesdem::Error, nothing written.
/// A flow held in z-slabs over MPI ranks (fewer planes here than the grid's) is refused.
template <class Flow>
void write_flow_vtr(const std::filesystem::path& path, const Flow& flow, const std::vector<VtkArray>& extra = {}) {
  const auto& grid = flow.grid();
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  if constexpr (requires { flow.slab().nz; })
    if (flow.slab().nz != nz)
      throw Error("write_flow_vtr planes held by this rank", std::to_string(flow.slab().nz),
                  std::to_string(nz) + " (the whole grid: a flow split over ranks is not written yet)");
  const auto sx = static_cast<std::size_t>(nx), sy = static_cast<std::size_t>(ny), sz = static_cast<std::size_t>(nz);
  const std::size_t cells = sx * sy * sz;
  std::vector<double> x(sx + 1), z(sz + 1), vel(3 * cells), p(cells), nu_t(Flow::has_nu_t ? cells : 0);
  for (std::size_t i = 0; i <= sx; ++i) x[i] = static_cast<double>(i) * grid.dx();
  for (std::size_t k = 0; k <= sz; ++k) z[k] = static_cast<double>(k) * grid.dz();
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
  std::vector<VtkArray> arrays{VtkArray("velocity", std::span<const double>(vel), 3), VtkArray("p", std::span<const double>(p))};
  if constexpr (Flow::has_nu_t) arrays.emplace_back("nu_t", std::span<const double>(nu_t));
  arrays.insert(arrays.end(), extra.begin(), extra.end());
  write_vtr(path, x, grid.y_faces(), z, arrays);
}

}  // namespace lesdem::io
