// SPDX-License-Identifier: MIT
// A rectilinear grid written in pieces: a .pvtr that lists the .vtr files holding the parts
// of one grid (one per MPI rank, say), which ParaView opens as a single data set. Each rank
// writes its own piece, so no rank gathers the whole grid: what a distributed run needs once
// a frame no longer fits one rank's memory or a gather costs more than the write.
#pragma once
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/vtk.hpp"

namespace lesdem::io {

/// How a piece's array is declared in the .pvtr: its name, VTK type and components.
struct VtkArrayInfo {
  std::string name;    ///< the array's name in ParaView
  std::string type;    ///< VTK type name: "Float64", "Int64", ...
  int components = 1;  ///< values per tuple
  /// The declaration of array `a`.
  static VtkArrayInfo of(const VtkArray& a) { return {a.name(), a.vtk_type(), a.components()}; }
};

/// One piece of a .pvtr: the index of its first point in the whole grid, its points per axis
/// and its file (relative to the .pvtr's folder).
struct VtkPiece {
  std::array<std::size_t, 3> first{};          ///< index of the piece's first point in the whole grid, per axis
  std::array<std::size_t, 3> points{1, 1, 1};  ///< the piece's points per axis (>= 1)
  std::string source;                          ///< the piece's .vtr, relative to the .pvtr's folder
};

/// Writes the .pvtr at `path` of a grid of `whole_points` points per axis made of `pieces`,
/// each a .vtr with the cell arrays `cell_arrays` and coordinate arrays "x", "y", "z" (as
/// write_vtr writes them, with `first` = the piece's). Written atomically. A piece outside
/// the whole grid, an empty piece list or a piece without a file is refused with
/// lesdem::Error, nothing written.
inline void write_pvtr(const std::filesystem::path& path, std::array<std::size_t, 3> whole_points,
                       const std::vector<VtkArrayInfo>& cell_arrays, const std::vector<VtkPiece>& pieces) {
  if (pieces.empty()) throw Error("VTK pieces of " + path.filename().string(), "none", "at least one piece");
  for (std::size_t a = 0; a < 3; ++a)
    if (whole_points[a] < 1) throw Error("VTK whole grid points along axis " + std::to_string(a), "0", ">= 1");
  for (const auto& p : pieces) {
    if (p.source.empty()) throw Error("VTK piece source of " + path.filename().string(), "empty", "a file name");
    for (std::size_t a = 0; a < 3; ++a)
      if (p.points[a] < 1 || p.first[a] + p.points[a] > whole_points[a])
        throw Error("VTK piece '" + p.source + "' points along axis " + std::to_string(a),
                    std::to_string(p.first[a]) + " + " + std::to_string(p.points[a]),
                    "within the whole grid's " + std::to_string(whole_points[a]) + " points");
  }
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PRectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n";
  xml += " <PRectilinearGrid WholeExtent=\"" + detail::extent(whole_points[0], whole_points[1], whole_points[2]) +
         "\" GhostLevel=\"0\">\n";
  auto declare = [&](const VtkArrayInfo& a) {
    xml += "   <PDataArray type=\"" + a.type + "\" Name=\"" + detail::xml_escape(a.name) + "\" NumberOfComponents=\"" +
           std::to_string(a.components) + "\"/>\n";
  };
  if (!cell_arrays.empty()) {
    xml += "  <PCellData>\n";
    for (const auto& a : cell_arrays) declare(a);
    xml += "  </PCellData>\n";
  }
  xml += "  <PCoordinates>\n";
  for (const char* axis : {"x", "y", "z"}) declare({axis, "Float64", 1});
  xml += "  </PCoordinates>\n";
  for (const auto& p : pieces)
    xml += "  <Piece Extent=\"" + detail::extent(p.points[0], p.points[1], p.points[2], p.first) + "\" Source=\"" +
           detail::xml_escape(p.source) + "\"/>\n";
  xml += " </PRectilinearGrid>\n</VTKFile>\n";
  write_text_atomically(path, xml);
}

}  // namespace lesdem::io
