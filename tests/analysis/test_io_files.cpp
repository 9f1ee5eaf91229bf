// SPDX-License-Identifier: MIT
// Checkpoint archive and VTK writers: bit-exact round trips, refused damaged files, and
// VTK XML files parsed back (header, array sizes, raw appended bytes).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/flow_seed.hpp"

namespace fs = std::filesystem;
using lesdem::io::CheckpointReader;
using lesdem::io::CheckpointWriter;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lesdem_test_analysis_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

std::vector<unsigned char> read_bytes(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::vector<unsigned char>& b) {
  std::ofstream os(p, std::ios::binary | std::ios::trunc);
  os.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A sample archive with every record kind, including values whose bits matter
// (-0.0, denormals, NaN payload, infinities, extreme integers).
struct Sample {
  std::vector<double> u;
  std::vector<std::int64_t> i64{std::numeric_limits<std::int64_t>::min(), -1, 0, 42,
                                std::numeric_limits<std::int64_t>::max()};
  std::vector<std::uint64_t> ids{0, 1, 18446744073709551615ull};
  std::vector<std::int32_t> i32{-7, 7};
  std::vector<std::uint8_t> flags{0, 1, 255};
  Sample() {
    for (int i = 0; i < 1000; ++i) u.push_back(std::sin(0.37 * i) * std::exp(0.01 * i));
    u.push_back(-0.0);
    u.push_back(std::numeric_limits<double>::denorm_min());
    u.push_back(std::numeric_limits<double>::infinity());
    u.push_back(std::bit_cast<double>(0x7ff8dead0000beefull));  // NaN with a payload
  }
  void write(const fs::path& p) const {
    CheckpointWriter w;
    w.put("time", 1.0 / 3.0);
    w.put("step", std::int64_t{-12345});
    w.put("seed", std::uint64_t{0xfedcba9876543210ull});
    w.put("fluid/u", u);
    w.put("grains/i64", std::span<const std::int64_t>(i64));
    w.put("grains/id", ids);
    w.put("grains/i32", i32);
    w.put("grains/flags", flags);
    w.put("preset", "reduced");
    w.put("empty", std::vector<double>{});
    w.write(p);
  }
};

}  // namespace

TEST_CASE("checkpoint round trip is bit-exact for every record kind", "[analysis][io][checkpoint]") {
  const Sample s;
  const fs::path p = scratch("roundtrip.ckpt");
  s.write(p);
  CHECK(fs::file_size(p) > 8 * s.u.size());
  const CheckpointReader r(p);
  CHECK(r.version() == 2);
  CHECK(r.entries().size() == 10);
  CHECK(std::bit_cast<std::uint64_t>(r.get_double("time")) == std::bit_cast<std::uint64_t>(1.0 / 3.0));
  CHECK(r.get_int64("step") == -12345);
  CHECK(r.get_uint64("seed") == 0xfedcba9876543210ull);
  const auto u = r.get_vector<double>("fluid/u");
  REQUIRE(u.size() == s.u.size());
  CHECK(std::memcmp(u.data(), s.u.data(), 8 * u.size()) == 0);  // bits, NaN payload included
  CHECK(r.get_vector<std::int64_t>("grains/i64") == s.i64);
  CHECK(r.get_vector<std::uint64_t>("grains/id") == s.ids);
  CHECK(r.get_vector<std::int32_t>("grains/i32") == s.i32);
  CHECK(r.get_vector<std::uint8_t>("grains/flags") == s.flags);
  CHECK(r.get_string("preset") == "reduced");
  CHECK(r.get_vector<double>("empty").empty());
  std::vector<double> into(s.u.size());
  r.read_into("fluid/u", std::span<double>(into));
  CHECK(std::memcmp(into.data(), s.u.data(), 8 * into.size()) == 0);
  CHECK_NOTHROW(r.expect_string("preset", "reduced"));
  CHECK_THROWS_WITH(r.expect_string("preset", "paper-case1"), Catch::Contains("another configuration"));
  // Writing leaves no temporary behind.
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(p.parent_path())) files += e.path().filename().string().starts_with("roundtrip");
  CHECK(files == 1);
}

TEST_CASE("checkpoint refuses truncated files", "[analysis][io][checkpoint]") {
  const fs::path p = scratch("trunc.ckpt");
  Sample().write(p);
  const auto full = read_bytes(p);
  const fs::path t = scratch("trunc_cut.ckpt");
  // Every cut, from an empty file to one byte short, is refused with a message naming the file.
  for (std::size_t keep : {std::size_t{0}, std::size_t{5}, std::size_t{20}, std::size_t{100},
                           full.size() / 2, full.size() - 9, full.size() - 1}) {
    write_bytes(t, std::vector<unsigned char>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(keep)));
    CHECK_THROWS_AS(CheckpointReader(t), lesdem::Error);
    CHECK_THROWS_WITH(CheckpointReader(t), Catch::Contains(t.string()));
  }
  write_bytes(t, std::vector<unsigned char>(full.begin(), full.end() - 1));
  CHECK_THROWS_WITH(CheckpointReader(t), Catch::Contains("truncated"));
  CHECK_THROWS_WITH(CheckpointReader(scratch("does_not_exist.ckpt")), Catch::Contains("cannot be opened"));
}

TEST_CASE("checkpoint refuses a file of an older format version, naming both versions", "[analysis][io][checkpoint]") {
  const fs::path p = scratch("old_version.ckpt");
  Sample().write(p);
  auto b = read_bytes(p);
  b[8] = 1;  // u32 format version after the 8-byte magic: the whole-scene records came with 2
  write_bytes(p, b);
  CHECK_THROWS_AS(CheckpointReader(p), lesdem::Error);
  CHECK_THROWS_WITH(CheckpointReader(p), Catch::Contains("format version 1") && Catch::Contains("format version 2") &&
                                             Catch::Contains("older lesdem") && Catch::Contains(p.string()));
}

TEST_CASE("checkpoint refuses any corrupted byte", "[analysis][io][checkpoint]") {
  const fs::path p = scratch("corrupt.ckpt");
  Sample().write(p);
  const auto full = read_bytes(p);
  const fs::path c = scratch("corrupt_flip.ckpt");
  int refused = 0, tried = 0;
  // Flip one bit at positions spread over header, records, payload and trailer.
  for (std::size_t at = 0; at < full.size(); at += 97) {
    auto b = full;
    b[at] ^= 0x10;
    write_bytes(c, b);
    ++tried;
    try {
      CheckpointReader r(c);
    } catch (const lesdem::Error&) {
      ++refused;
    }
  }
  CHECK(refused == tried);
  auto b = full;
  b[full.size() / 2] ^= 0x01;  // inside the double payload
  write_bytes(c, b);
  CHECK_THROWS_WITH(CheckpointReader(c), Catch::Contains("checksum"));
}

TEST_CASE("checkpoint names missing or mismatched records", "[analysis][io][checkpoint]") {
  const fs::path p = scratch("names.ckpt");
  Sample().write(p);
  const CheckpointReader r(p);
  CHECK_THROWS_WITH(r.get_vector<double>("fluid/v"),
                    Catch::Contains("fluid/v") && Catch::Contains("missing") && Catch::Contains("fluid/u"));
  CHECK_THROWS_WITH(r.get_vector<std::int64_t>("fluid/u"),
                    Catch::Contains("fluid/u") && Catch::Contains("double[]") && Catch::Contains("int64[]"));
  CHECK_THROWS_WITH(r.get_double("step"), Catch::Contains("int64 scalar") && Catch::Contains("double scalar"));
  CHECK_THROWS_WITH(r.get_vector<double>("time"), Catch::Contains("double scalar"));
  std::vector<double> wrong(3);
  CHECK_THROWS_WITH(r.read_into("fluid/u", std::span<double>(wrong)),
                    Catch::Contains("1004 elements") && Catch::Contains("3 elements"));
  CheckpointWriter w;
  w.put("a", 1.0);
  CHECK_THROWS_AS(w.put("a", 2.0), lesdem::Error);
  CHECK_THROWS_AS(w.put("", 2.0), lesdem::Error);
  // A file that is not a checkpoint at all.
  const fs::path q = scratch("not_a_checkpoint.txt");
  write_bytes(q, std::vector<unsigned char>(64, 'x'));
  CHECK_THROWS_WITH(CheckpointReader(q), Catch::Contains("LESDEMCK"));
}

// ---------------------------------------------------------------------------------------
// VTK: files parsed back by a minimal reader of our appended-raw files (tests/common/vtk_file.hpp).

#include "lesdem/io/vtk.hpp"
#include "common/vtk_file.hpp"

using lesdem::test::VtkFile;

TEST_CASE("vtr rectilinear grid: coordinates, cell scalars and vectors read back", "[analysis][io][vtk]") {
  const std::vector<double> x{0.0, 0.1, 0.3}, y{0.0, 0.01, 0.03, 0.06}, z{-1.0, 1.0};
  const std::size_t ncell = 2 * 3 * 1;
  std::vector<double> p(ncell), u(3 * ncell);
  for (std::size_t c = 0; c < ncell; ++c) {
    p[c] = 10.0 + static_cast<double>(c);
    for (int d = 0; d < 3; ++d) u[3 * c + static_cast<std::size_t>(d)] = static_cast<double>(c) + 0.1 * d;
  }
  const fs::path f = scratch("field.vtr");
  lesdem::io::write_vtr(f, x, y, z, {{"p", p}, {"u", u, 3}});
  const VtkFile v(f);
  CHECK(v.has("type=\"RectilinearGrid\""));
  CHECK(v.has("header_type=\"UInt64\""));
  CHECK(v.has("WholeExtent=\"0 2 0 3 0 1\""));
  CHECK(v.has("<CellData>"));
  CHECK(v.array("u").components == 3);
  CHECK(v.array("p").type == "Float64");
  CHECK(v.read<double>("x") == x);
  CHECK(v.read<double>("y") == y);
  CHECK(v.read<double>("z") == z);
  CHECK(v.read<double>("p") == p);
  CHECK(v.read<double>("u") == u);
  // Wrong sizes are refused and nothing is written.
  const fs::path g = scratch("bad.vtr");
  CHECK_THROWS_WITH(lesdem::io::write_vtr(g, x, y, z, {{"p", std::span<const double>(p).first(5)}}),
                    Catch::Contains("'p'") && Catch::Contains("6"));
  CHECK_THROWS_AS(lesdem::io::VtkArray("u", std::span<const double>(u).first(7), 3), lesdem::Error);
  CHECK_FALSE(fs::exists(g));
}

TEST_CASE("vtp points: positions, radius, velocity and ids read back", "[analysis][io][vtk]") {
  const std::size_t n = 5;
  std::vector<double> pos(3 * n), vel(3 * n), r(n);
  std::vector<std::uint64_t> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t d = 0; d < 3; ++d) {
      pos[3 * i + d] = 0.001 * static_cast<double>(i) + static_cast<double>(d);
      vel[3 * i + d] = -static_cast<double>(i * d);
    }
    r[i] = 2.5e-4;
    id[i] = 1000 + i;
  }
  const fs::path f = scratch("grains.vtp");
  lesdem::io::write_vtp(f, pos, {{"radius", r}, {"velocity", vel, 3}, {"id", id}});
  const VtkFile v(f);
  CHECK(v.has("type=\"PolyData\""));
  CHECK(v.has("NumberOfPoints=\"5\""));
  CHECK(v.has("NumberOfVerts=\"5\""));
  CHECK(v.array("id").type == "UInt64");
  CHECK(v.read<double>("Points") == pos);
  CHECK(v.read<double>("velocity") == vel);
  CHECK(v.read<double>("radius") == r);
  CHECK(v.read<std::uint64_t>("id") == id);
  CHECK(v.read<std::int64_t>("connectivity") == std::vector<std::int64_t>{0, 1, 2, 3, 4});
  CHECK(v.read<std::int64_t>("offsets") == std::vector<std::int64_t>{1, 2, 3, 4, 5});
  // Empty sets are valid files (all grains left the domain).
  const fs::path e = scratch("none.vtp");
  lesdem::io::write_vtp(e, std::span<const double>(), {{"radius", std::span<const double>()}});
  CHECK(VtkFile(e).has("NumberOfPoints=\"0\""));
  CHECK_THROWS_AS(lesdem::io::write_vtp(e, std::span<const double>(pos).first(4), {}), lesdem::Error);
}

TEST_CASE("vti height map and a growing pvd series", "[analysis][io][vtk]") {
  const std::size_t nx = 4, nz = 3;
  std::vector<double> h(nx * nz);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) h[i + nx * k] = 0.001 * static_cast<double>(i) + 0.01 * static_cast<double>(k);
  lesdem::io::VtkImage img;
  img.points[0] = nx;
  img.points[2] = nz;
  img.origin[0] = 0.001;
  img.spacing[0] = 0.002;
  img.spacing[2] = 0.001;
  const fs::path dir = scratch("series");
  fs::create_directories(dir);
  lesdem::io::PvdCollection pvd(dir / "bed.pvd");
  for (int s = 0; s < 3; ++s) {
    const fs::path f = dir / ("bed_" + std::to_string(s) + ".vti");
    lesdem::io::write_vti(f, img, {{"h", h}});
    pvd.add(0.5 * s, f);
  }
  const VtkFile v(dir / "bed_2.vti");
  CHECK(v.has("WholeExtent=\"0 3 0 0 0 2\""));
  CHECK(v.has("Origin=\"0.001 0 0\""));
  CHECK(v.has("Spacing=\"0.002 1 0.001\""));
  CHECK(v.read<double>("h") == h);
  std::ifstream is(dir / "bed.pvd");
  std::stringstream ss;
  ss << is.rdbuf();
  const std::string pvd_text = ss.str();
  CHECK(pvd_text.find("type=\"Collection\"") != std::string::npos);
  CHECK(pvd_text.find("timestep=\"1\" group=\"\" part=\"0\" file=\"bed_2.vti\"") != std::string::npos);
  // Resume after t = 0.5 keeps the first two entries only.
  lesdem::io::PvdCollection again(dir / "bed.pvd");
  again.resume(0.5);
  REQUIRE(again.entries().size() == 2);
  CHECK(again.entries()[1].file == "bed_1.vti");
  CHECK(again.entries()[1].time == 0.5);
  CHECK_THROWS_AS(lesdem::io::write_vti(dir / "x.vti", img, {{"h", std::span<const double>(h).first(11)}}), lesdem::Error);
}

#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/fluid/sgs/smagorinsky.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/io/channel_vtk.hpp"

TEST_CASE("a channel flow's .vtr holds its face velocities averaged to the cells, p, nu_t and extra arrays",
          "[analysis][io][vtk]") {
  using Grid = lesdem::grid::ChannelGrid<lesdem::grid::UniformStretching>;
  namespace fl = lesdem::fluid;
  const int nx = 4, ny = 4, nz = 2;
  auto vface = [&](int j) { return j > 0 && j < ny ? static_cast<double>(j) : 0.0; };  // 0 on the walls
  auto fill = [&](auto& flow) {
    // Interior values u = 1 + i + 10 j (face i), v = j between the walls, w = 100 k, p = the
    // cell index; refresh() fills the periodic images (face nx = face 0) and nu_t.
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i < nx; ++i) {
          if (j < ny) flow.u()(i, j, k) = 1.0 + i + 10.0 * j, flow.w()(i, j, k) = 100.0 * k, flow.p()(i, j, k) = i + nx * (j + ny * k);
          flow.v()(i, j, k) = vface(j);
        }
    flow.refresh();
  };
  const fl::FluidProperties water{1000.0, 1e-6};
  fl::ChannelFlow<Grid, fl::sgs::Smagorinsky, fl::forcing::ConstantPressureGradient> les(Grid(0.04, 0.03, 0.02, nx, ny, nz), water, {}, {});
  fill(les);
  const std::vector<double> eps(static_cast<std::size_t>(nx * ny * nz), 0.7);
  const fs::path f = scratch("flow.vtr");
  lesdem::io::write_flow_vtr(f, les, {lesdem::io::VtkArray("eps", std::span<const double>(eps))});
  const VtkFile v(f);
  CHECK(v.has("WholeExtent=\"0 4 0 4 0 2\""));
  const std::vector<double> y_faces(les.grid().y_faces().begin(), les.grid().y_faces().end());
  CHECK(v.read<double>("y") == y_faces);
  const auto vel = v.read<double>("velocity"), p = v.read<double>("p"), nut = v.read<double>("nu_t");
  REQUIRE(vel.size() == static_cast<std::size_t>(3 * nx * ny * nz));
  double nut_max = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const auto c = static_cast<std::size_t>(i + nx * (j + ny * k));
        const double u_right = i + 1 < nx ? 2.0 + i + 10.0 * j : 1.0 + 10.0 * j;  // the last cell wraps to face 0
        CHECK(vel[3 * c] == Approx(0.5 * (1.0 + i + 10.0 * j + u_right)));
        CHECK(vel[3 * c + 1] == Approx(0.5 * (vface(j) + vface(j + 1))));
        CHECK(vel[3 * c + 2] == Approx(50.0 * (k + (k + 1) % nz)));
        CHECK(p[c] == static_cast<double>(c));
        CHECK(nut[c] == les.nu_t()(i, j, k));
        nut_max = std::max(nut_max, nut[c]);
      }
  CHECK(nut_max > 0.0);  // the sheared field has an eddy viscosity, and it is written
  CHECK(v.read<double>("eps") == eps);
  // Without an eddy viscosity there is no nu_t array; a wrongly sized extra array is refused.
  fl::ChannelFlow<Grid, fl::sgs::None, fl::forcing::ConstantPressureGradient> dns(Grid(0.04, 0.03, 0.02, nx, ny, nz), water, {}, {});
  fill(dns);
  const fs::path g = scratch("dns.vtr");
  lesdem::io::write_flow_vtr(g, dns);
  CHECK_FALSE(VtkFile(g).has("Name=\"nu_t\""));
  const fs::path h = scratch("bad_flow.vtr");
  CHECK_THROWS_WITH(lesdem::io::write_flow_vtr(h, dns, {lesdem::io::VtkArray("eps", std::span<const double>(eps).first(5))}),
                    Catch::Contains("'eps'"));
  CHECK_FALSE(fs::exists(h));

  // The same frame as pieces: a serial flow is one piece, its arrays the .vtr's bit for bit,
  // listed by a .pvtr that declares them.
  const fs::path pv = scratch("flow_pieces.pvtr");
  lesdem::io::write_flow_pieces(pv, les, {lesdem::io::VtkArray("eps", std::span<const double>(eps))});
  const VtkFile piece(scratch("flow_pieces_0.vtr"));
  for (const char* name : {"velocity", "p", "nu_t", "eps", "x", "y", "z"}) CHECK(piece.read<double>(name) == v.read<double>(name));
  std::ifstream is(pv);
  const std::string list{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  CHECK(list.find("type=\"PRectilinearGrid\"") != std::string::npos);
  CHECK(list.find("WholeExtent=\"0 4 0 4 0 2\"") != std::string::npos);
  CHECK(list.find("<Piece Extent=\"0 4 0 4 0 2\" Source=\"flow_pieces_0.vtr\"/>") != std::string::npos);
  for (const char* decl : {"Name=\"velocity\" NumberOfComponents=\"3\"", "Name=\"p\" NumberOfComponents=\"1\"", "Name=\"nu_t\"", "Name=\"eps\"", "Name=\"z\""})
    CHECK(list.find(decl) != std::string::npos);
  // A wrongly sized array: refused before any piece, and no list.
  const fs::path bad = scratch("bad_pieces.pvtr");
  CHECK_THROWS_WITH(lesdem::io::write_flow_pieces(bad, les, {lesdem::io::VtkArray("eps", std::span<const double>(eps).first(5))}),
                    Catch::Contains("'eps'"));
  CHECK_FALSE(fs::exists(bad));
  CHECK_FALSE(fs::exists(scratch("bad_pieces_0.vtr")));
}

TEST_CASE("pvtr: pieces of a grid listed with their extents; a piece's own file counts from its first point; bad pieces refused",
          "[analysis][io][vtk]") {
  namespace io = lesdem::io;
  // Two pieces of a 3 x 2 x 5-point grid, split along z at point 2 (they share the z = 2 plane of points).
  const std::vector<double> x{0.0, 1.0, 2.0}, y{0.0, 0.5}, z_lower{0.0, 0.1, 0.2}, z_upper{0.2, 0.3, 0.4};
  const std::vector<double> lower(2 * 1 * 2, 1.0), upper(2 * 1 * 2, 2.0);
  const fs::path dir = scratch("pvtr");
  fs::create_directories(dir);
  io::write_vtr(dir / "g_0.vtr", x, y, z_lower, {{"q", lower}}, {}, {0, 0, 0});
  io::write_vtr(dir / "g_1.vtr", x, y, z_upper, {{"q", upper}}, {}, {0, 0, 2});
  const VtkFile second(dir / "g_1.vtr");
  CHECK(second.has("<Piece Extent=\"0 2 0 1 2 4\">"));  // counted from the whole grid's point 2
  CHECK(second.read<double>("z") == z_upper);
  const std::vector<io::VtkPiece> pieces{{{0, 0, 0}, {3, 2, 3}, "g_0.vtr"}, {{0, 0, 2}, {3, 2, 3}, "g_1.vtr"}};
  io::write_pvtr(dir / "g.pvtr", {3, 2, 5}, {{"q", "Float64", 1}}, pieces);
  std::ifstream is(dir / "g.pvtr");
  const std::string list{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  CHECK(list.find("<PRectilinearGrid WholeExtent=\"0 2 0 1 0 4\" GhostLevel=\"0\">") != std::string::npos);
  CHECK(list.find("<PDataArray type=\"Float64\" Name=\"q\" NumberOfComponents=\"1\"/>") != std::string::npos);
  CHECK(list.find("<Piece Extent=\"0 2 0 1 0 2\" Source=\"g_0.vtr\"/>") != std::string::npos);
  CHECK(list.find("<Piece Extent=\"0 2 0 1 2 4\" Source=\"g_1.vtr\"/>") != std::string::npos);
  // A piece past the whole grid, none at all, or one without a file: refused, nothing written.
  const fs::path bad = dir / "bad.pvtr";
  CHECK_THROWS_WITH(io::write_pvtr(bad, {3, 2, 4}, {}, pieces), Catch::Contains("'g_1.vtr' points along axis 2") && Catch::Contains("4 points"));
  CHECK_THROWS_WITH(io::write_pvtr(bad, {3, 2, 5}, {}, {}), Catch::Contains("at least one piece"));
  CHECK_THROWS_WITH(io::write_pvtr(bad, {3, 2, 5}, {}, {{{0, 0, 0}, {3, 2, 5}, ""}}), Catch::Contains("piece source"));
  CHECK_FALSE(fs::exists(bad));
}

#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/sgs/wale.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"

TEST_CASE("a flow seed gives a fresh flow of the same grid, or of one it repeats spanwise, its velocity to single precision, and refuses another grid",
          "[analysis][io][seed]") {
  using Grid = lesdem::grid::ChannelGrid<lesdem::grid::GeometricStretching>;
  namespace fl = lesdem::fluid;
  using Flow = fl::ChannelFlow<Grid, fl::sgs::Wale, fl::forcing::ConstantFlowRate>;
  const fl::FluidProperties water{1000.0, 1e-6};
  auto make = [&](int ny) { return Flow(Grid(0.04, 0.02, 0.02, 8, ny, 6, lesdem::grid::GeometricStretching{1.1}), water, {}, {}); };
  Flow developed = make(12);
  developed.set_turbulent(0.2, 0.012, 0.15, 7);
  for (int s = 0; s < 5; ++s) developed.step(0.5 * developed.stable_dt(0.5));
  const fs::path f = scratch("seed.bin");
  lesdem::io::write_flow_seed(f, developed);

  Flow fresh = make(12);
  REQUIRE(lesdem::io::flow_seed_matches(f, fresh));
  lesdem::io::read_flow_seed(f, fresh);
  auto check = [](const fl::Field& got, const fl::Field& want) {
    double worst = 0.0, scale = 0.0;
    for (std::size_t q = 0; q < want.span().size(); ++q) {
      worst = std::max(worst, std::abs(got.span()[q] - want.span()[q]));
      scale = std::max(scale, std::abs(want.span()[q]));
    }
    CHECK(scale > 0.0);
    CHECK(worst <= 1e-7 * scale);  // float rounding, no more
  };
  check(fresh.u(), developed.u()), check(fresh.v(), developed.v()), check(fresh.w(), developed.w());
  CHECK(fresh.time() == 0.0);  // a starting field, not a restart
  CHECK(std::abs(fresh.bulk_velocity() - developed.bulk_velocity()) < 1e-6 * developed.bulk_velocity());
  fresh.step(0.5 * fresh.stable_dt(0.5));  // it runs on from the seed
  CHECK(std::isfinite(fresh.bulk_velocity()));

  Flow other = make(14);  // another wall-normal grid: refused, the flow untouched
  const double u0 = other.u().span()[100];
  CHECK_FALSE(lesdem::io::flow_seed_matches(f, other));
  CHECK_THROWS_AS(lesdem::io::read_flow_seed(f, other), lesdem::Error);
  CHECK(other.u().span()[100] == u0);
  const fs::path not_seed = scratch("not_seed.bin");  // a checkpoint of something else
  CheckpointWriter w;
  w.put("time", 1.0);
  w.write(not_seed);
  CHECK_THROWS_AS(lesdem::io::flow_seed_matches(not_seed, other), lesdem::Error);

  // A channel three times as wide (18 planes over 0.06 m) takes the seed repeated spanwise,
  // its ghost planes the periodic images; a width that is not a whole number of seeds is refused.
  Flow wide(Grid(0.04, 0.02, 0.06, 8, 12, 18, lesdem::grid::GeometricStretching{1.1}), water, {}, {});
  REQUIRE(lesdem::io::flow_seed_matches(f, wide));
  lesdem::io::read_flow_seed(f, wide);
  double worst = 0.0;
  for (int k = -1; k <= 18; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 8; ++i) {
        const int ks = (k + 6) % 6;  // the seed's plane (a developed field's ghosts are its periodic images)
        worst = std::max({worst, std::abs(wide.u()(i, j, k) - developed.u()(i, j, ks)), std::abs(wide.w()(i, j, k) - developed.w()(i, j, ks)),
                          std::abs(wide.v()(i, j + 1, k) - developed.v()(i, j + 1, ks))});
      }
  CHECK(worst <= 1e-7);  // m/s: float rounding of ~0.2 m/s
  Flow odd(Grid(0.04, 0.02, 0.05, 8, 12, 15, lesdem::grid::GeometricStretching{1.1}), water, {}, {});  // 2.5 seeds
  CHECK_FALSE(lesdem::io::flow_seed_matches(f, odd));
  Flow stretched(Grid(0.04, 0.02, 0.05, 8, 12, 12, lesdem::grid::GeometricStretching{1.1}), water, {}, {});  // 2 x the planes, not the length
  CHECK_FALSE(lesdem::io::flow_seed_matches(f, stretched));
  CHECK_THROWS_WITH(lesdem::io::read_flow_seed(f, stretched), Catch::Contains("repeats spanwise"));
}
