// SPDX-License-Identifier: MIT
// ChannelFlow over z-slabs against the serial solver: the same turbulent start on every rank
// count (the random draws of the planes before a slab skipped), then 20 RK3 steps, with the
// Wale model and explicit diffusion (the barchan scene's fluid) and without a model under
// Crank-Nicolson; grids whose nz divides by the rank count and one that leaves a rank short
// (10 planes: 3, 3, 3, 1 at 4 ranks). Every rank runs the serial solver on the whole grid as
// the reference. Tolerances: the fields to 1e-12 of their maximum after 20 steps (the
// distributed pressure solve and the rank-ordered sums differ from the serial ones in the
// last bits; measured: u, v, w <= 8e-15, p <= 7e-14 at 1, 2 and 4 ranks), the reductions
// (bulk velocity, energy, wall stress, time-step limit, statistics) to 1e-11 relative. A
// restart from per-rank checkpoints continues bit for bit. The volume-averaged equations over
// a moving bed of eps 0.45 (the projection iterating, ~12 CG iterations a step) follow the
// serial solver to 1e-9 (measured: the same iteration counts, fields within 5e-14).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/sgs/wale.hpp"
#include "lesdem/fluid/time/low_storage_rk3.hpp"
#include "lesdem/grid.hpp"
#include "lesdem/io/channel_vtk.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/flow_seed.hpp"
#include "lesdem/parallel.hpp"
#include "lesdem/stepper/watchdog.hpp"

#include "common/vtk_file.hpp"
#include "mpi/slab_compare.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
template <class Sgs, class Time, class Comm>
using Flow = ChannelFlow<Geo, Sgs, forcing::ConstantFlowRate, Time, poisson::DefaultFft, equations::Incompressible, Comm>;

using lesdem::testing::max_abs;
using lesdem::testing::relative_difference;
double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

template <class Sgs, class Time>
void compare(int nz, const char* what) {
  const parallel::Mpi comm;
  const Geo g(2.0, 1.0, 1.0, 16, 16, nz, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1.0 / 2000.0};
  Flow<Sgs, Time, parallel::Serial> serial(g, props);
  Flow<Sgs, Time, parallel::Mpi> slab(g, props, {}, {}, {}, comm);
  REQUIRE(slab.slab().nz_total == nz);
  serial.set_turbulent(1.0, 0.06, 0.2, 777);
  slab.set_turbulent(1.0, 0.06, 0.2, 777);
  const ZSlab& s = slab.slab();
  INFO(what << ", nz " << nz << ", " << comm.size() << " ranks");
  CHECK(relative_difference(comm, slab.u(), s, serial.u()) < 1e-13);
  CHECK(relative_difference(comm, slab.w(), s, serial.w()) < 1e-13);
  const double dt = serial.stable_dt(0.5);
  CHECK(relative(slab.stable_dt(0.5), dt) < 1e-12);
  for (int n = 0; n < 20; ++n) {
    serial.step(dt);
    slab.step(dt);
    if (n % 5 == 4) serial.sample_statistics(), slab.sample_statistics();
  }
  const double du = relative_difference(comm, slab.u(), s, serial.u()), dv = relative_difference(comm, slab.v(), s, serial.v()),
               dw = relative_difference(comm, slab.w(), s, serial.w()), dp = relative_difference(comm, slab.p(), s, serial.p());
  if (comm.rank() == 0)
    std::printf("slab channel, %s, %d ranks, 16 x 16 x %d, 20 steps: max relative difference u %.2e v %.2e w %.2e p %.2e\n",
                what, comm.size(), nz, du, dv, dw, dp);
  CHECK(du < 1e-12);
  CHECK(dv < 1e-12);
  CHECK(dw < 1e-12);
  CHECK(dp < 1e-12);
  CHECK(relative(slab.bulk_velocity(), serial.bulk_velocity()) < 1e-11);
  CHECK(relative(slab.kinetic_energy(), serial.kinetic_energy()) < 1e-11);
  CHECK(relative(slab.wall_shear_stress(), serial.wall_shear_stress()) < 1e-11);
  CHECK(relative(slab.stable_dt(0.5), serial.stable_dt(0.5)) < 1e-11);
  CHECK(slab.max_divergence() < 1e-9);
  const auto ps = serial.profile(), pd = slab.profile();
  REQUIRE(pd.samples == ps.samples);
  double dprof = 0.0;
  for (std::size_t j = 0; j < ps.u.size(); ++j)
    dprof = std::max({dprof, std::abs(pd.u[j] - ps.u[j]), std::abs(pd.uu[j] - ps.uu[j]), std::abs(pd.uv[j] - ps.uv[j])});
  CHECK(dprof < 1e-11);
  CHECK(relative(pd.u_tau, ps.u_tau) < 1e-11);
}
}  // namespace

TEST_CASE("slab channel: the Wale channel over ranks follows the serial one", "[mpi][channel]") {
  for (int nz : {12, 10}) compare<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>>(nz, "Wale, explicit diffusion");
}

TEST_CASE("slab channel: the Crank-Nicolson channel over ranks follows the serial one", "[mpi][channel]") {
  for (int nz : {12, 10}) compare<sgs::None, time::LowStorageRK3<time::CrankNicolsonWallNormal>>(nz, "no model, Crank-Nicolson");
}

TEST_CASE("slab channel: a restart from per-rank checkpoints continues bit for bit", "[mpi][channel][restart]") {
  const parallel::Mpi comm;
  const Geo g(2.0, 1.0, 1.0, 16, 16, 10, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1.0 / 2000.0};
  using F = Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Mpi>;
  F run(g, props, {}, {}, {}, comm);
  run.set_turbulent(1.0, 0.06, 0.2, 99);
  const double dt = run.stable_dt(0.5);
  for (int n = 0; n < 10; ++n) run.step(dt);
  // One file per rank, named by the rank count too (the 1-, 2- and 4-rank runs may overlap).
  const auto path = std::filesystem::temp_directory_path() /
                    ("lesdem_slab_channel_" + std::to_string(comm.size()) + "_" + std::to_string(comm.rank()) + ".ckpt");
  io::save_checkpoint(path, run);
  F resumed(g, props, {}, {}, {}, comm);
  io::load_checkpoint(path, resumed);
  std::filesystem::remove(path);
  for (int n = 0; n < 10; ++n) run.step(dt), resumed.step(dt);
  std::int64_t differ = 0;
  for (const auto& [a, b] : {std::pair{&run.u(), &resumed.u()}, {&run.v(), &resumed.v()}, {&run.w(), &resumed.w()}, {&run.p(), &resumed.p()}})
    for (std::size_t c = 0; c < a->size(); ++c) differ += a->span()[c] != b->span()[c];
  CHECK(comm.sum(differ) == 0);
  CHECK(resumed.time() == run.time());
  CHECK(resumed.steps() == run.steps());
}

namespace {
// The VTK frame of a flow of nz planes over the ranks: gathered, and as per-rank pieces.
void check_vtk_frames(int nz) {
  const parallel::Mpi comm;
  INFO("nz " << nz << ", " << comm.size() << " ranks");
  const Geo g(2.0, 1.0, 1.0, 8, 6, nz, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1e-3};
  Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Serial> whole(g, props);
  Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Mpi> slab(g, props, {}, {}, {}, comm);
  // The same velocity on both, a function of the global cell (ghosts included), so that the
  // files can be compared byte for byte (a projected start differs in the last bits over ranks).
  auto lay = [](auto& flow, int k_begin) {
    auto value = [](int c, int i, int j, int k) { return std::sin(0.3 * i + 0.7 * j + 1.1 * k + c) + 0.01 * k; };
    for (int k = -1; k <= flow.slab().nz; ++k)
      for (int j = -1; j <= 7; ++j)
        for (int i = -1; i <= 8; ++i) {
          flow.u()(i, j, k) = value(0, i, j, k + k_begin), flow.w()(i, j, k) = value(2, i, j, k + k_begin);
          if (j <= 6) flow.v()(i, j, k) = value(1, i, j, k + k_begin);
        }
  };
  lay(whole, 0), lay(slab, slab.slab().k_begin);
  // An extra cell array (a void fraction, say) of each rank's own cells, the global cell index in it.
  const std::size_t plane = 8 * 6, first = static_cast<std::size_t>(slab.slab().k_begin) * plane;
  std::vector<double> eps_whole(static_cast<std::size_t>(nz) * plane), eps_mine(static_cast<std::size_t>(slab.slab().nz) * plane);
  for (std::size_t c = 0; c < eps_whole.size(); ++c) eps_whole[c] = 0.4 + 1e-3 * static_cast<double>(c);
  for (std::size_t c = 0; c < eps_mine.size(); ++c) eps_mine[c] = eps_whole[first + c];
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(nz) + "_" + std::to_string(comm.size());
  const auto one = dir / ("lesdem_vtk_one_" + tag + ".vtr"), split = dir / ("lesdem_vtk_split_" + tag + ".vtr");
  if (comm.rank() == 0) io::write_flow_vtr(one, whole, {io::VtkArray("eps", std::span<const double>(eps_whole))});
  io::write_flow_vtr(split, slab, {io::VtkArray("eps", std::span<const double>(eps_mine))});  // every rank
  if (comm.rank() == 0) {
    auto bytes = [](const std::filesystem::path& f) {
      std::ifstream in(f, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string a = bytes(one), b = bytes(split);
    CHECK(a.size() > 10000);
    CHECK(a == b);
    std::filesystem::remove(split);
  }
  // The same frame as pieces, each rank writing its own planes: end to end, in z order, the
  // pieces hold the one-rank file's arrays bit for bit, and the .pvtr lists each piece with
  // its planes (12 planes: 12, 6 + 6, 3 x 4 at 1, 2, 4 ranks; 9 planes: 9, 5 + 4, and at
  // 4 ranks 3 + 3 + 3 with none on the last rank, which writes no piece and is not listed).
  const auto listed = dir / ("lesdem_vtk_pieces_" + tag + ".pvtr");
  io::write_flow_pieces(listed, slab, {io::VtkArray("eps", std::span<const double>(eps_mine))});  // every rank
  if (comm.rank() == 0) {
    const test::VtkFile whole_file(one);
    std::ifstream is(listed);
    const std::string list{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
    CHECK(list.find("WholeExtent=\"0 8 0 6 0 " + std::to_string(nz) + "\"") != std::string::npos);
    const std::vector<std::string> cell_arrays{"velocity", "p", "nu_t", "eps"};
    std::vector<std::vector<double>> joined(cell_arrays.size());
    std::vector<double> z_faces;
    for (int r = 0; r < comm.size(); ++r) {
      const ZSlab s = z_slab(nz, comm.size(), r);
      const std::string name = listed.stem().string() + "_" + std::to_string(r) + ".vtr";
      if (s.nz == 0) {
        CHECK(list.find(name) == std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir / name));
        continue;
      }
      CHECK(list.find("<Piece Extent=\"0 8 0 6 " + std::to_string(s.k_begin) + " " + std::to_string(s.k_end()) + "\" Source=\"" +
                      name + "\"/>") != std::string::npos);
      const test::VtkFile piece(dir / name);
      // the piece's own extents count from its first plane (ParaView reads it at its place)
      CHECK(piece.has("<Piece Extent=\"0 8 0 6 " + std::to_string(s.k_begin) + " " + std::to_string(s.k_end()) + "\">"));
      CHECK(piece.read<double>("x") == whole_file.read<double>("x"));
      CHECK(piece.read<double>("y") == whole_file.read<double>("y"));
      const auto z = piece.read<double>("z");
      REQUIRE(z.size() == static_cast<std::size_t>(s.nz) + 1);
      z_faces.insert(z_faces.end(), z.begin() + (z_faces.empty() ? 0 : 1), z.end());  // neighbours share a face
      for (std::size_t a = 0; a < cell_arrays.size(); ++a) {
        const auto v = piece.read<double>(cell_arrays[a]);
        joined[a].insert(joined[a].end(), v.begin(), v.end());
      }
      std::filesystem::remove(dir / name);
    }
    CHECK(z_faces == whole_file.read<double>("z"));
    for (std::size_t a = 0; a < cell_arrays.size(); ++a) CHECK(joined[a] == whole_file.read<double>(cell_arrays[a]));
    std::filesystem::remove(one), std::filesystem::remove(listed);
  }
  // An extra array of the whole grid's cells on a split flow is refused on every rank, nothing written.
  if (comm.size() > 1) {
    CHECK_THROWS_WITH(io::write_flow_vtr(dir / "lesdem_vtk_bad.vtr", slab, {io::VtkArray("eps", std::span<const double>(eps_whole))}),
                      Catch::Contains("one tuple per cell of this rank's planes"));
    CHECK_FALSE(std::filesystem::exists(dir / "lesdem_vtk_bad.vtr"));
  }
}
}  // namespace

TEST_CASE("slab channel: the VTK of a flow over ranks is the one-rank file, written by rank 0, or its planes in per-rank pieces", "[mpi][channel][vtk]") {
  check_vtk_frames(12);
  check_vtk_frames(9);  // at 4 ranks the last holds no plane
}

TEST_CASE("slab channel: the watchdog scans each rank's planes and stops every rank, naming the global cell", "[mpi][channel][watchdog]") {
  const parallel::Mpi comm;
  const Geo g(2.0, 1.0, 1.0, 8, 8, 12, grid::GeometricStretching{2.0});
  Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Mpi> flow(g, FluidProperties{1000.0, 1e-3}, {}, {}, {}, comm);
  flow.set_turbulent(1.0, 0.06, 0.2, 5);
  Watchdog dog;
  CHECK_NOTHROW(dog.check_fluid(flow, 0.0, 0.0));  // a finite field (every plane of the slab scanned, none past it)
  // A NaN in global plane 10, held by the last rank only: every rank stops, the holder names it.
  const ZSlab& s = flow.slab();
  if (s.holds(10)) flow.u()(3, 2, 10 - s.k_begin) = std::nan("");
  const std::string named = "cell (3, 2, 10)";
  if (s.holds(10)) CHECK_THROWS_WITH(dog.check_fluid(flow, 0.0, 0.0), Catch::Contains(named));
  else CHECK_THROWS_WITH(dog.check_fluid(flow, 0.0, 0.0), Catch::Contains("another rank"));
}

TEST_CASE("slab channel: a flow seed of the whole grid gives each rank its planes and their ghosts", "[mpi][channel][seed]") {
  const parallel::Mpi comm;
  const Geo g(2.0, 1.0, 1.0, 8, 8, 12, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1e-3};
  using S = Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Serial>;
  S whole(g, props);
  whole.set_turbulent(1.0, 0.06, 0.2, 11);
  const auto path = std::filesystem::temp_directory_path() / ("lesdem_slab_seed_" + std::to_string(comm.size()) + ".seed");
  if (comm.rank() == 0) io::write_flow_seed(path, whole);
  comm.barrier();
  S from_seed(g, props);
  io::read_flow_seed(path, from_seed);  // the serial reading: the seed in single precision
  Flow<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>, parallel::Mpi> slab(g, props, {}, {}, {}, comm);
  io::read_flow_seed(path, slab);
  const ZSlab& s = slab.slab();
  std::int64_t differ = 0;
  for (int k = -1; k <= s.nz; ++k)  // own planes and both ghost planes
    for (int j = -1; j <= g.ny(); ++j)
      for (int i = -1; i <= g.nx(); ++i)
        differ += slab.u()(i, j, k) != from_seed.u()(i, j, k + s.k_begin) || slab.w()(i, j, k) != from_seed.w()(i, j, k + s.k_begin) ||
                  slab.v()(i, j + 1, k) != from_seed.v()(i, j + 1, k + s.k_begin);
  CHECK(comm.sum(differ) == 0);
  if (comm.size() > 1) CHECK_THROWS_WITH(io::write_flow_seed(path.string() + ".split", slab), Catch::Contains("ranks"));
  comm.barrier();
  if (comm.rank() == 0) std::filesystem::remove(path);
}

namespace {
// A bed of eps 0.45 below a wavy surface (a pile-like bump), 1 above, smooth over a few
// cells; `shift` moves the bump downstream (a moving bed: d eps / dt != 0).
std::vector<double> bed(const Geo& g, const ZSlab& s, double shift) {
  std::vector<double> e(static_cast<std::size_t>(g.nx()) * g.ny() * s.nz);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double x = (i + 0.5) * g.dx(), z = (s.k_begin + k + 0.5) * g.dz();
        const double top = 0.15 + 0.1 * std::exp(-((x - 1.0 - shift) * (x - 1.0 - shift) + (z - 0.5) * (z - 0.5)) / 0.05);
        const double t = std::clamp((g.yc(j) - top) / 0.05 + 0.5, 0.0, 1.0);
        e[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx()) * (j + static_cast<std::size_t>(g.ny()) * k)] = 0.45 + 0.55 * t;
      }
  return e;
}

template <class Sgs, class Time>
void compare_volume_averaged(int nz, const char* what) {
  const parallel::Mpi comm;
  const Geo g(2.0, 1.0, 1.0, 16, 16, nz, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1.0 / 2000.0};
  using Va = equations::VolumeAveraged;
  ChannelFlow<Geo, Sgs, forcing::ConstantFlowRate, Time, poisson::DefaultFft, Va, parallel::Serial> serial(g, props);
  ChannelFlow<Geo, Sgs, forcing::ConstantFlowRate, Time, poisson::DefaultFft, Va, parallel::Mpi> slab(g, props, {}, {}, {}, comm);
  const ZSlab& s = slab.slab();
  const ZSlab whole{nz, 0, nz};
  serial.set_turbulent(1.0, 0.06, 0.2, 4242);
  slab.set_turbulent(1.0, 0.06, 0.2, 4242);
  const double dt = 0.5 * serial.stable_dt(0.5);
  int iterations_serial = 0, iterations_slab = 0;
  for (int n = 0; n < 10; ++n) {
    const double shift = 0.02 * n;
    serial.set_void_fraction(bed(g, whole, shift), n == 0 ? 0.0 : dt);
    slab.set_void_fraction(bed(g, s, shift), n == 0 ? 0.0 : dt);
    serial.step(dt);
    slab.step(dt);
    iterations_serial += serial.pressure_iterations(), iterations_slab += slab.pressure_iterations();
  }
  const double du = relative_difference(comm, slab.u(), s, serial.u()), dv = relative_difference(comm, slab.v(), s, serial.v()),
               dw = relative_difference(comm, slab.w(), s, serial.w()), dp = relative_difference(comm, slab.p(), s, serial.p());
  if (comm.rank() == 0)
    std::printf("slab channel, volume-averaged, %s, %d ranks, 16 x 16 x %d, 10 steps over a moving bed (CG iterations %d "
                "serial, %d slabs): max relative difference u %.2e v %.2e w %.2e p %.2e\n",
                what, comm.size(), nz, iterations_serial, iterations_slab, du, dv, dw, dp);
  INFO(what << ", nz " << nz << ", " << comm.size() << " ranks");
  CHECK(iterations_serial > 10);  // the bed makes the projection iterate
  CHECK(du < 1e-9);
  CHECK(dv < 1e-9);
  CHECK(dw < 1e-9);
  CHECK(dp < 1e-9);
  CHECK(relative(slab.bulk_velocity(), serial.bulk_velocity()) < 1e-11);
  CHECK(relative(slab.max_mass_residual(), serial.max_mass_residual()) < 1e-6);  // the same continuity residual
}
}  // namespace

TEST_CASE("slab channel: the volume-averaged channel over a moving bed follows the serial one", "[mpi][channel]") {
  for (int nz : {12, 10}) {
    compare_volume_averaged<sgs::Wale, time::LowStorageRK3<time::ExplicitDiffusion>>(nz, "Wale, explicit diffusion");
    compare_volume_averaged<sgs::None, time::LowStorageRK3<time::CrankNicolsonWallNormal>>(nz, "no model, Crank-Nicolson");
  }
}
