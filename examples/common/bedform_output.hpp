// SPDX-License-Identifier: MIT
// Output of a bedform study that every such example writes the same way: the grains as a
// .vtp frame (radius, velocity, resultant force, id), the flow as a .vtr frame with its
// void fraction, and the bed height map of the grains (its bins, its rebuild).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/resultant_forces.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/io/channel_vtk.hpp"
#include "lesdem/io/vtk.hpp"

namespace lesdem::examples {

/// The grains as a VTK PolyData frame: radius, velocity, resultant force (0 for grains the
/// force record does not follow) and id per grain.
template <class Grains>
void write_grains_vtp(const std::filesystem::path& path, const Grains& g, const analysis::ResultantForces& forces) {
  const auto& pa = g.particles();
  const std::size_t n = pa.size();
  std::vector<double> x(3 * n), v(3 * n), r(n), f(3 * n, 0.0);
  std::vector<std::uint64_t> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    id[i] = pa.template get<dem::field::GlobalId>(i);
    for (int c = 0; c < 3; ++c) {
      x[3 * i + c] = pa.template get<dem::field::Position>(i)[c];
      v[3 * i + c] = pa.template get<dem::field::Velocity>(i)[c];
      f[3 * i + c] = forces.force(id[i], c);
    }
    r[i] = pa.template get<dem::field::Radius>(i);
  }
  io::write_vtp(path, x,
                {io::VtkArray("radius", std::span<const double>(r)), io::VtkArray("velocity", std::span<const double>(v), 3),
                 io::VtkArray("resultant_force", std::span<const double>(f), 3),
                 io::VtkArray("id", std::span<const std::uint64_t>(id))});
}

/// The flow as a VTK RectilinearGrid frame `stem` in `dir` with its void fraction `eps` (one
/// value per cell; nullptr or another size: a single-phase frame, eps = 1): one .vtr, or over
/// MPI ranks a .pvtr of per-rank pieces, each rank writing its own planes' cells and eps.
/// Returns the file name the .pvd lists. Every rank calls it.
template <class Flow>
std::string write_fluid_frame(const std::filesystem::path& dir, const std::string& stem, const Flow& flow,
                              const std::vector<double>* eps) {
  // The cells held here (over MPI ranks: this rank's planes).
  const std::size_t cells = static_cast<std::size_t>(flow.grid().nx()) * flow.grid().ny() * flow.slab().nz;
  const bool have_eps = eps && eps->size() == cells;
  const std::vector<double> ones(have_eps ? 0 : cells, 1.0);
  return io::write_flow_frame(dir, stem, flow, {io::VtkArray("eps", std::span<const double>(have_eps ? *eps : ones))});
}

/// Square-ish bins of about `bin` m over an lx x lz floor, periodic in z.
inline analysis::BedGrid bed_grid(double lx, double lz, double bin) {
  analysis::BedGrid g;
  g.nx = static_cast<std::size_t>(std::lround(lx / bin));
  g.nz = static_cast<std::size_t>(std::lround(lz / bin));
  g.dx = lx / static_cast<double>(g.nx);
  g.dz = lz / static_cast<double>(g.nz);
  g.periodic_z = true;
  return g;
}

/// Rebuilds the bed height map from the grains' positions and radii.
template <class Grains>
void build_bed(analysis::BedHeightMap& map, const Grains& g) {
  const auto& pa = g.particles();
  map.build(std::span<const double>(pa.template data<dem::field::Position>(), 3 * pa.size()),
            std::span<const double>(pa.template data<dem::field::Radius>(), pa.size()));
}

}  // namespace lesdem::examples
