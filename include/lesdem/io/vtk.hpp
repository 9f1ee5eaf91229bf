// SPDX-License-Identifier: MIT
// VTK XML writers that ParaView reads: .vtr (rectilinear grid: fluid fields), .vtp (points:
// grains), .vti (image data: bed height maps) and a .pvd collection for time series. Inputs
// are plain spans of numbers, so io depends on no solver type. All files are atomic.
#pragma once
#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/atomic_file.hpp"

namespace lesdem::io {

// Encoding (one choice for every file): the XML header lists each DataArray with
// format="appended" and an offset; after it comes <AppendedData encoding="raw">_ and, per
// array, a UInt64 byte count followed by the raw little-endian values (header_type="UInt64",
// byte_order="LittleEndian", no compression). This is VTK's fastest uncompressed layout:
// no base64 inflation, and files of any size (the UInt64 header lifts the 4 GiB limit).
// Arrays are stored in VTK's order: tuples contiguous, components interleaved, and for
// structured data x varies fastest, then y, then z (index i + nx*(j + ny*k)).

static_assert(std::endian::native == std::endian::little,
              "lesdem VTK files declare LittleEndian; a big-endian port must change byte_order");

/// A named array of `components`-tuples (1 = scalar, 3 = vector) viewed, not copied.
/// Value types: double (Float64), int64 (Int64), uint64 (UInt64), int32 (Int32), uint8 (UInt8).
class VtkArray {
 public:
  /// A Float64 array; `components` per tuple in [1, 9] (1 scalar, 3 vector).
  VtkArray(std::string name, std::span<const double> v, int components = 1)
      : VtkArray(std::move(name), "Float64", v.data(), v.size(), v.size_bytes(), components) {}
  /// An Int64 array; `components` per tuple in [1, 9].
  VtkArray(std::string name, std::span<const std::int64_t> v, int components = 1)
      : VtkArray(std::move(name), "Int64", v.data(), v.size(), v.size_bytes(), components) {}
  /// A UInt64 array; `components` per tuple in [1, 9].
  VtkArray(std::string name, std::span<const std::uint64_t> v, int components = 1)
      : VtkArray(std::move(name), "UInt64", v.data(), v.size(), v.size_bytes(), components) {}
  /// An Int32 array; `components` per tuple in [1, 9].
  VtkArray(std::string name, std::span<const std::int32_t> v, int components = 1)
      : VtkArray(std::move(name), "Int32", v.data(), v.size(), v.size_bytes(), components) {}
  /// A UInt8 array; `components` per tuple in [1, 9].
  VtkArray(std::string name, std::span<const std::uint8_t> v, int components = 1)
      : VtkArray(std::move(name), "UInt8", v.data(), v.size(), v.size_bytes(), components) {}

  /// Array name shown in ParaView.
  const std::string& name() const { return name_; }
  /// VTK type name ("Float64", "Int64", "UInt64", "Int32" or "UInt8").
  const char* vtk_type() const { return type_; }
  /// Components per tuple.
  int components() const { return components_; }
  /// Number of values (tuples x components).
  std::size_t values() const { return values_; }
  /// Number of tuples (points or cells covered).
  std::size_t tuples() const { return values_ / static_cast<std::size_t>(components_); }
  /// The viewed values (not owned).
  const void* data() const { return data_; }
  /// Size of the values, bytes.
  std::size_t bytes() const { return bytes_; }

 private:
  VtkArray(std::string name, const char* type, const void* data, std::size_t values,
           std::size_t bytes, int components)
      : name_(std::move(name)), type_(type), data_(data), values_(values), bytes_(bytes),
        components_(components) {
    if (components < 1 || components > 9)
      throw Error("VTK array '" + name_ + "' components", std::to_string(components), "1 to 9");
    if (values % static_cast<std::size_t>(components) != 0)
      throw Error("VTK array '" + name_ + "' length", std::to_string(values),
                  "a multiple of its " + std::to_string(components) + " components");
  }
  std::string name_;
  const char* type_;
  const void* data_;
  std::size_t values_, bytes_;
  int components_;
};

namespace detail {

inline std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

inline std::string vtk_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Assembles the XML header with appended-data offsets, then writes header + raw blocks.
class VtkAppendedFile {
 public:
  /// Adds a <DataArray> line referring to the next appended block.
  void array(std::string& xml, const VtkArray& a, const std::string& indent) {
    xml += indent + "<DataArray type=\"" + a.vtk_type() + "\" Name=\"" + xml_escape(a.name()) +
           "\" NumberOfComponents=\"" + std::to_string(a.components()) +
           "\" format=\"appended\" offset=\"" + std::to_string(offset_) + "\"/>\n";
    blocks_.push_back({a.data(), a.bytes()});
    offset_ += 8 + a.bytes();
  }
  /// Same, for data owned by this writer (e.g. generated connectivity).
  void owned_array(std::string& xml, const std::string& name, std::vector<std::int64_t> v,
                   const std::string& indent) {
    owned_.push_back(std::move(v));
    array(xml, VtkArray(name, std::span<const std::int64_t>(owned_.back())), indent);
  }
  /// Writes `xml_head` (everything up to and including the closing data-set element),
  /// the appended blocks and the file's closing tag, atomically.
  void write(const std::filesystem::path& path, const std::string& xml_head) const {
    write_atomically(path, [&](std::ostream& os) {
      os << xml_head << "  <AppendedData encoding=\"raw\">\n   _";
      for (const auto& b : blocks_) {
        const std::uint64_t n = b.bytes;
        os.write(reinterpret_cast<const char*>(&n), 8);
        if (n) os.write(static_cast<const char*>(b.data), static_cast<std::streamsize>(n));
      }
      os << "\n  </AppendedData>\n</VTKFile>\n";
    }, std::ios::out | std::ios::binary);
  }

 private:
  struct Block {
    const void* data;
    std::size_t bytes;
  };
  std::vector<Block> blocks_;
  std::vector<std::vector<std::int64_t>> owned_;  // moving an inner vector keeps its buffer, so blocks_ stay valid
  std::uint64_t offset_ = 0;
};

inline std::string vtk_file_open(const char* type) {
  return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"") + type +
         "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

inline void check_tuples(const std::vector<VtkArray>& arrays, std::size_t expected,
                         const char* where) {
  for (const auto& a : arrays)
    if (a.tuples() != expected)
      throw Error(std::string("VTK ") + where + " array '" + a.name() + "' tuples",
                  std::to_string(a.tuples()), std::to_string(expected) + " (one per " +
                  (std::string(where).find("cell") != std::string::npos ? "cell" : "point") + ")");
}

inline void data_section(std::string& xml, VtkAppendedFile& f, const char* tag,
                         const std::vector<VtkArray>& arrays) {
  if (arrays.empty()) return;
  xml += std::string("   <") + tag + ">\n";
  for (const auto& a : arrays) f.array(xml, a, "    ");
  xml += std::string("   </") + tag + ">\n";
}

// Point index ranges of a structured data set of nx x ny x nz points whose first point is
// `first` in the whole grid (0 0 0 but for a piece of a parallel file).
inline std::string extent(std::size_t nx, std::size_t ny, std::size_t nz, std::array<std::size_t, 3> first = {}) {
  auto range = [](std::size_t a, std::size_t n) { return std::to_string(a) + " " + std::to_string(a + n - 1); };
  return range(first[0], nx) + " " + range(first[1], ny) + " " + range(first[2], nz);
}

// VTK counts cells of a structured grid as the product of max(points - 1, 1) per axis.
inline std::size_t cells_along(std::size_t points) { return points > 1 ? points - 1 : 1; }

}  // namespace detail

/// Writes a .vtr rectilinear grid. x, y, z: point (cell-face) coordinates, m, sizes
/// nx+1, ny+1, nz+1 (>= 1 each; a size-1 axis is a flat direction). Cell arrays hold one
/// tuple per cell, point arrays one per point, x fastest. Staggered fields should be
/// interpolated to cell centres by the caller. `first`: the index of this grid's first point
/// in a larger one, when the file is a piece of a .pvtr (vtk_pieces.hpp); its extents then
/// count from there.
inline void write_vtr(const std::filesystem::path& path, std::span<const double> x,
                      std::span<const double> y, std::span<const double> z,
                      const std::vector<VtkArray>& cell_data,
                      const std::vector<VtkArray>& point_data = {}, std::array<std::size_t, 3> first = {}) {
  if (x.empty() || y.empty() || z.empty())
    throw Error("VTK rectilinear coordinates", "an empty axis", "at least one coordinate per axis");
  const std::size_t px = x.size(), py = y.size(), pz = z.size();
  detail::check_tuples(cell_data, detail::cells_along(px) * detail::cells_along(py) * detail::cells_along(pz),
                       "rectilinear cell");
  detail::check_tuples(point_data, px * py * pz, "rectilinear point");
  detail::VtkAppendedFile f;
  const std::string ext = detail::extent(px, py, pz, first);
  std::string xml = detail::vtk_file_open("RectilinearGrid");
  xml += " <RectilinearGrid WholeExtent=\"" + ext + "\">\n  <Piece Extent=\"" + ext + "\">\n";
  detail::data_section(xml, f, "PointData", point_data);
  detail::data_section(xml, f, "CellData", cell_data);
  xml += "   <Coordinates>\n";
  f.array(xml, VtkArray("x", x), "    ");
  f.array(xml, VtkArray("y", y), "    ");
  f.array(xml, VtkArray("z", z), "    ");
  xml += "   </Coordinates>\n  </Piece>\n </RectilinearGrid>\n";
  f.write(path, xml);
}

/// Writes a .vtp of points (grains). positions: interleaved x0 y0 z0 x1 ..., m, length 3N.
/// point_data: one tuple per point (radius, velocity as 3 components, id, ...). With
/// `vertices` (default) each point is also a vertex cell, so every ParaView representation
/// shows it; use the Point Gaussian representation with the radius array for spheres.
inline void write_vtp(const std::filesystem::path& path, std::span<const double> positions,
                      const std::vector<VtkArray>& point_data, bool vertices = true) {
  if (positions.size() % 3 != 0)
    throw Error("VTK positions length", std::to_string(positions.size()), "a multiple of 3 (x, y, z per point)");
  const std::size_t n = positions.size() / 3;
  detail::check_tuples(point_data, n, "polydata point");
  detail::VtkAppendedFile f;
  std::string xml = detail::vtk_file_open("PolyData");
  xml += " <PolyData>\n  <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         std::to_string(vertices ? n : 0) +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  detail::data_section(xml, f, "PointData", point_data);
  xml += "   <Points>\n";
  f.array(xml, VtkArray("Points", positions, 3), "    ");
  xml += "   </Points>\n";
  if (vertices) {
    std::vector<std::int64_t> conn(n), offs(n);
    for (std::size_t i = 0; i < n; ++i) {
      conn[i] = static_cast<std::int64_t>(i);
      offs[i] = static_cast<std::int64_t>(i + 1);
    }
    xml += "   <Verts>\n";
    f.owned_array(xml, "connectivity", std::move(conn), "    ");
    f.owned_array(xml, "offsets", std::move(offs), "    ");
    xml += "   </Verts>\n";
  }
  xml += "  </Piece>\n </PolyData>\n";
  f.write(path, xml);
}

/// Geometry of a .vti image: points per axis (>= 1; 1 = flat axis), origin and spacing, m.
struct VtkImage {
  std::size_t points[3] = {1, 1, 1};        ///< points along x, y, z (>= 1); default 1
  double origin[3] = {0.0, 0.0, 0.0};       ///< position of the first point, m
  double spacing[3] = {1.0, 1.0, 1.0};      ///< point spacing along x, y, z, m (> 0)
};

/// Writes a .vti image (regular grid). A bed height map h(x, z) is a flat-in-y image:
/// points = {nx, 1, nz}, point array h[i + nx*k].
inline void write_vti(const std::filesystem::path& path, const VtkImage& g,
                      const std::vector<VtkArray>& point_data,
                      const std::vector<VtkArray>& cell_data = {}) {
  for (int a = 0; a < 3; ++a) {
    if (g.points[a] < 1) throw Error("VTK image points[" + std::to_string(a) + "]", "0", ">= 1");
    require_positive("VTK image spacing[" + std::to_string(a) + "]", g.spacing[a]);
  }
  const std::size_t px = g.points[0], py = g.points[1], pz = g.points[2];
  detail::check_tuples(point_data, px * py * pz, "image point");
  detail::check_tuples(cell_data, detail::cells_along(px) * detail::cells_along(py) * detail::cells_along(pz),
                       "image cell");
  detail::VtkAppendedFile f;
  const std::string ext = detail::extent(px, py, pz);
  std::string xml = detail::vtk_file_open("ImageData");
  xml += " <ImageData WholeExtent=\"" + ext + "\" Origin=\"" + detail::vtk_number(g.origin[0]) + " " +
         detail::vtk_number(g.origin[1]) + " " + detail::vtk_number(g.origin[2]) + "\" Spacing=\"" +
         detail::vtk_number(g.spacing[0]) + " " + detail::vtk_number(g.spacing[1]) + " " +
         detail::vtk_number(g.spacing[2]) + "\">\n  <Piece Extent=\"" + ext + "\">\n";
  detail::data_section(xml, f, "PointData", point_data);
  detail::data_section(xml, f, "CellData", cell_data);
  xml += "  </Piece>\n </ImageData>\n";
  f.write(path, xml);
}

/// A .pvd collection (time series) rewritten atomically after every add(), so ParaView
/// can open it while a run is going and a crash never corrupts it.
class PvdCollection {
 public:
  /// One data set of the collection.
  struct Entry {
    double time;  ///< simulated time, s
    int part;     ///< part index (several files per time step)
    std::string file;  ///< relative to the .pvd's folder
  };

  /// An empty collection to be written at `path` (nothing is written until add()).
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

  /// For restarts: loads the entries of an existing .pvd written by this class and keeps
  /// those with time <= t_max (later ones belong to the abandoned part of the run).
  /// A missing file leaves the collection empty.
  void resume(double t_max) {
    entries_.clear();
    std::ifstream is(path_);
    if (!is) return;
    std::string line;
    while (std::getline(is, line)) {
      if (line.find("<DataSet") == std::string::npos) continue;
      Entry e{attr_double(line, "timestep"), static_cast<int>(attr_double(line, "part")), attr(line, "file")};
      if (e.time <= t_max) entries_.push_back(std::move(e));
    }
  }

  /// Appends a data set at time t (s) and rewrites the collection. A bare file name is
  /// taken as relative to the .pvd's folder; a path with folders (absolute or relative to
  /// the working directory) is stored relative to the .pvd's folder.
  void add(double t, const std::filesystem::path& file, int part = 0) {
    std::filesystem::path rel = file;
    const auto base = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
    if (file.has_parent_path()) {
      const auto r = std::filesystem::absolute(file).lexically_relative(std::filesystem::absolute(base));
      if (!r.empty()) rel = r;
    }
    entries_.push_back({t, part, rel.generic_string()});
    write();
  }

  /// The data sets, in add() order.
  const std::vector<Entry>& entries() const { return entries_; }
  /// Path of the .pvd file.
  const std::filesystem::path& path() const { return path_; }

  /// Rewrites the .pvd atomically from entries().
  void write() const {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n <Collection>\n";
    for (const auto& e : entries_)
      s += "  <DataSet timestep=\"" + detail::vtk_number(e.time) + "\" group=\"\" part=\"" +
           std::to_string(e.part) + "\" file=\"" + detail::xml_escape(e.file) + "\"/>\n";
    s += " </Collection>\n</VTKFile>\n";
    write_text_atomically(path_, s);
  }

 private:
  static std::string attr(const std::string& line, const std::string& key) {
    const auto at = line.find(" " + key + "=\"");
    if (at == std::string::npos) return {};
    const auto b = at + key.size() + 3;
    const auto e = line.find('"', b);
    return e == std::string::npos ? std::string() : line.substr(b, e - b);
  }
  static double attr_double(const std::string& line, const std::string& key) {
    const std::string v = attr(line, key);
    return v.empty() ? 0.0 : std::strtod(v.c_str(), nullptr);
  }
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace lesdem::io
