// SPDX-License-Identifier: MIT
// The coupling over z slabs (coupling::SlabCoupler) against the whole-grid Coupler: the
// paper's two-way coupling (kernel void fraction; Gidaspow drag, pressure gradient, viscous
// stress, added mass) between a WALE channel from a turbulent start (16 x 16 x 12 cells of
// 2 mm in z) and a bed of 600 grains of 1 mm on its floor, split at 1, 2 and 4 ranks (3
// planes a rank at 4: kernels reach across every face). Every rank runs the serial scene
// beside its slab. Over two coupling intervals of 10 DEM sub-steps (the second with the
// previous interval's velocity for Du/Dt): every grain's explicit force, drag rate and drag
// velocity, eps of every own cell and the face source of every own face agree with the
// serial ones to round-off (the summing halo adds a cell's shares in another order, and the
// extended slab's dz is (nz + 4) dz / (nz + 4)). Measured at 1, 2 and 4 ranks: drag rate and
// velocity <= 1.5e-15, eps <= 4.5e-16, face source <= 8.3e-15 relative; the explicit force
// 1.4e-16 in the first interval and <= 1.1e-13 in the second (its added mass reads du/dt
// from the fluid's last step, which differs by its own round-off). The whole coupled scene
// (CoupledStepper on parallel::Mpi: the grains migrate only between intervals) after 6
// intervals of 215 sub-steps: grain positions within 1.3e-16 m, velocities 2.9e-13 and the
// fluid's u 1.2e-15 relative. A grain whose kernel leaves the halo is refused on every rank.
// A restart of the coupled scene from per-rank checkpoints continues bit for bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/slab_coupler.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/presets.hpp"
#include "lesdem/parallel.hpp"

using namespace lesdem;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
template <class Comm>
using Flow = fluid::ChannelFlow<Geo, fluid::sgs::Wale, fluid::forcing::ConstantFlowRate, fluid::time::LowStorageRK3<fluid::time::ExplicitDiffusion>,
                                fluid::poisson::DefaultFft, fluid::equations::Incompressible, Comm>;
template <class Comm>
using Grains = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque, dem::rotation::Free, Comm>;
using Policy = presets::PaperCoupling;
// The paper's scene rebound onto MPI is the scene these tests run in slabs; rebound back, it
// is the serial one (with_comm rebinds the fluid's and the grains' Comm together).
static_assert(std::is_same_v<presets::PaperBarchanOn<parallel::Mpi>, CoupledStepper<Flow<parallel::Mpi>, Grains<parallel::Mpi>, Policy>>);
static_assert(std::is_same_v<presets::PaperBarchanOn<parallel::Mpi>::with_comm<parallel::Serial>, presets::PaperBarchan>);
static_assert(presets::PaperBarchanOn<parallel::Mpi>::in_slabs && !presets::PaperBarchan::in_slabs);
static_assert(std::is_same_v<presets::PaperDem::with_comm<parallel::Mpi>::fluid_type, NoFluid>);  // a part without a Comm is kept

constexpr double lx = 0.032, ly = 0.02, lz = 0.024;

double hash01(std::uint64_t n, int salt) {
  std::uint64_t h = (n + 1) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(salt) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31, h *= 0x94D049BB133111EBull, h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

template <class Comm>
Grains<Comm> bed(Comm comm, int planes) {
  dem::SystemConfig c;
  c.domain.hi = Vec3(lx, ly, lz);
  c.domain.periodic = {true, false, true};
  c.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(ly)};
  c.gravity = Vec3(0.0, -9.81 * 1.5 / 2.5, 0.0);
  Grains<Comm> g(dem::contact::HertzMindlin{}, c, dem::rolling::ConstantTorque{0.05}, comm, planes);
  std::uint64_t n = 0;
  for (int k = 0; k < 20; ++k)  // 20 x 15 x 2 grains, 1.2 mm apart, jittered
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 15; ++i, ++n) {
        const Vec3 x((i + 0.5 + 0.2 * (hash01(n, 1) - 0.5)) * lx / 15, 0.6e-3 + j * 1.1e-3 + 0.1e-3 * hash01(n, 2),
                     (k + 0.5 + 0.2 * (hash01(n, 3) - 0.5)) * lz / 20);
        g.add_grain(x, 0.5e-3, 2500.0, Vec3(0.01 * (hash01(n, 4) - 0.5), 0.0, 0.01 * (hash01(n, 5) - 0.5)));
      }
  return g;
}

// max over own faces (interior of the slab's planes) of |slab - serial| / max |serial|.
double field_difference(const parallel::Mpi& comm, const fluid::Field& part, const fluid::ZSlab& s, const fluid::Field& whole) {
  double d = 0.0, m = 0.0;
  for (int k = 0; k < whole.nz(); ++k)
    for (int j = 0; j < whole.ny(); ++j)
      for (int i = 0; i < whole.nx(); ++i) m = std::max(m, std::abs(whole(i, j, k)));
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < part.ny(); ++j)
      for (int i = 0; i < part.nx(); ++i) d = std::max(d, std::abs(part(i, j, k) - whole(i, j, s.k_begin + k)));
  return comm.max(d) / std::max(m, 1e-300);
}
}  // namespace

TEST_CASE("coupling over z slabs: forces, eps and face source match the whole-grid coupler", "[mpi][coupling][slab]") {
  const parallel::Mpi comm;
  const Geo g(lx, ly, lz, 16, 16, 12, grid::GeometricStretching{2.0});
  const fluid::FluidProperties props{1000.0, 1e-6};
  Flow<parallel::Serial> serial_flow(g, props);
  Flow<parallel::Mpi> slab_flow(g, props, {}, {}, {}, comm);
  serial_flow.set_turbulent(0.2, 0.012, 0.2, 4242);
  slab_flow.set_turbulent(0.2, 0.012, 0.2, 4242);
  auto serial_grains = bed(parallel::Serial{}, 12);
  auto slab_grains = bed(comm, 12);
  slab_grains.defer_migration(true);  // the grains stay on their rank within an interval
  const Policy policy{};
  coupling::Coupler<Policy, Flow<parallel::Serial>, Grains<parallel::Serial>> serial(policy, serial_flow, serial_grains);
  coupling::SlabCoupler<Policy, Flow<parallel::Mpi>, Grains<parallel::Mpi>> slab(policy, slab_flow, slab_grains, 2);
  const fluid::ZSlab& s = slab_flow.slab();
  const double dt_dem = 0.9 * serial_grains.stable_dt(), dt = 10 * dt_dem;
  INFO(comm.size() << " ranks, rank " << comm.rank() << ": planes " << s.k_begin << "+" << s.nz << ", " << slab_grains.size() << " grains");
  for (int interval = 0; interval < 2; ++interval) {
    serial.begin(serial_flow, serial_grains, dt, dt_dem);
    slab.begin(slab_flow, slab_grains, dt, dt_dem);
    // Every grain's hook against the serial grain with its id.
    std::unordered_map<std::uint64_t, std::size_t> at;
    for (std::size_t i = 0; i < serial_grains.size(); ++i) at.emplace(serial_grains.particles().get<dem::field::GlobalId>(i), i);
    auto se = serial.external();
    auto pe = slab.external();
    double df = 0.0, dk = 0.0, du = 0.0, fmax = 0.0, kmax = 0.0, umax = 0.0;
    std::int64_t found = 0;
    for (std::size_t i = 0; i < serial_grains.size(); ++i)
      fmax = std::max(fmax, se.force(i).norm()), kmax = std::max(kmax, se.drag_rate(i)), umax = std::max(umax, se.drag_velocity(i).norm());
    for (std::size_t i = 0; i < slab_grains.size(); ++i) {
      const auto it = at.find(slab_grains.particles().get<dem::field::GlobalId>(i));
      if (it == at.end()) continue;
      ++found;
      df = std::max(df, (pe.force(i) - se.force(it->second)).norm());
      dk = std::max(dk, std::abs(pe.drag_rate(i) - se.drag_rate(it->second)));
      du = std::max(du, (pe.drag_velocity(i) - se.drag_velocity(it->second)).norm());
    }
    CHECK(comm.sum(found) == 600);
    df = comm.max(df) / fmax, dk = comm.max(dk) / kmax, du = comm.max(du) / umax;
    // eps of the own cells.
    const auto& es = serial.void_fraction().eps;
    const auto& ep = slab.void_fraction().eps;
    const std::size_t plane = 16 * 16;
    REQUIRE(ep.size() == plane * static_cast<std::size_t>(s.nz));
    double de = 0.0, solid_min = 1.0;
    for (std::size_t c = 0; c < ep.size(); ++c) {
      de = std::max(de, std::abs(ep[c] - es[c + plane * static_cast<std::size_t>(s.k_begin)]));
      solid_min = std::min(solid_min, ep[c]);
    }
    de = comm.max(de);
    CHECK(-comm.max(-solid_min) < 0.9);  // the bed fills some cells
    // Sub-steps, then the face source.
    for (int n = 0; n < 10; ++n) {
      serial_grains.step(dt_dem, se), serial.after_substep(serial_grains);
      slab_grains.step(dt_dem, pe), slab.after_substep(slab_grains);
    }
    serial.end(serial_flow, serial_grains);
    slab.end(slab_flow, slab_grains);
    const double dax = field_difference(comm, slab.source().ax, s, serial.source().ax);
    const double day = field_difference(comm, slab.source().ay, s, serial.source().ay);
    const double daz = field_difference(comm, slab.source().az, s, serial.source().az);
    if (comm.rank() == 0)
      std::printf("slab coupling, %d ranks, interval %d: force %.2e, drag rate %.2e, drag velocity %.2e, eps %.2e, source x %.2e y %.2e z %.2e\n",
                  comm.size(), interval, df, dk, du, de, dax, day, daz);
    CHECK(df < 1e-12);
    CHECK(dk < 1e-12);
    CHECK(du < 1e-12);
    CHECK(de < 1e-13);
    CHECK(dax < 1e-12);
    CHECK(day < 1e-12);
    CHECK(daz < 1e-12);
    serial_flow.step(dt, serial.source());
    slab_flow.step(dt, slab.source());
  }
}

TEST_CASE("coupling over z slabs: a grain beyond the halo is refused on every rank", "[mpi][coupling][slab]") {
  const parallel::Mpi comm;
  const Geo g(lx, ly, lz, 16, 16, 12, grid::GeometricStretching{2.0});
  Flow<parallel::Mpi> flow(g, fluid::FluidProperties{1000.0, 1e-6}, {}, {}, {}, comm);
  auto grains = bed(comm, 12);
  grains.defer_migration(true);
  CHECK_THROWS_WITH((coupling::SlabCoupler<Policy, Flow<parallel::Mpi>, Grains<parallel::Mpi>>(Policy{}, flow, grains, 0)),
                    Catch::Contains("coupling halo_planes"));
  coupling::SlabCoupler<Policy, Flow<parallel::Mpi>, Grains<parallel::Mpi>> c(Policy{}, flow, grains, 1);
  // One grain of rank 0 moved 3 mm below its slab (1.5 planes): its kernel leaves the
  // one-plane halo.
  if (comm.rank() == 0 && grains.size() > 0) grains.particles().get<dem::field::Position>(0).z() -= 3e-3;
  CHECK_THROWS_WITH(c.begin(flow, grains, 1e-4, 1e-5), Catch::Contains("coupling halo_planes"));
}

TEST_CASE("coupling over z slabs: the coupled scene steps as the serial one", "[mpi][coupling][slab]") {
  const parallel::Mpi comm;
  const Geo g(lx, ly, lz, 16, 16, 12, grid::GeometricStretching{2.0});
  const fluid::FluidProperties props{1000.0, 1e-6};
  using Serial = CoupledStepper<Flow<parallel::Serial>, Grains<parallel::Serial>, Policy>;
  using Slabs = CoupledStepper<Flow<parallel::Mpi>, Grains<parallel::Mpi>, Policy>;
  static_assert(Slabs::in_slabs && !Serial::in_slabs);
  StepperConfig cfg;
  cfg.dem_dt = 1.5e-5;
  Serial serial([&] { return Flow<parallel::Serial>(g, props); }, [&] { return bed(parallel::Serial{}, 12); }, Policy{}, cfg);
  Slabs slabs([&] { return Flow<parallel::Mpi>(g, props, {}, {}, {}, comm); }, [&] { return bed(comm, 12); }, Policy{}, cfg);
  serial.fluid().set_turbulent(0.2, 0.012, 0.2, 4242);
  slabs.fluid().set_turbulent(0.2, 0.012, 0.2, 4242);
  for (int n = 0; n < 6; ++n) serial.step(), slabs.step();
  CHECK(slabs.time() == serial.time());
  // Grains by id; the fluid's own planes.
  std::unordered_map<std::uint64_t, std::size_t> at;
  const auto& q = serial.grains().particles();
  for (std::size_t i = 0; i < serial.grains().size(); ++i) at.emplace(q.get<dem::field::GlobalId>(i), i);
  double dx = 0.0, dv = 0.0, vmax = 0.0;
  std::int64_t found = 0;
  const auto& p = slabs.grains().particles();
  for (std::size_t i = 0; i < serial.grains().size(); ++i) vmax = std::max(vmax, q.get<dem::field::Velocity>(i).norm());
  for (std::size_t i = 0; i < slabs.grains().size(); ++i) {
    const auto it = at.find(p.get<dem::field::GlobalId>(i));
    if (it == at.end()) continue;
    ++found;
    Vec3 d = p.get<dem::field::Position>(i) - q.get<dem::field::Position>(it->second);
    d.z() -= lz * std::round(d.z() / lz);
    dx = std::max(dx, d.norm());
    dv = std::max(dv, (p.get<dem::field::Velocity>(i) - q.get<dem::field::Velocity>(it->second)).norm());
  }
  CHECK(comm.sum(found) == 600);
  dx = comm.max(dx), dv = comm.max(dv) / vmax;
  const double du = field_difference(comm, slabs.fluid().u(), slabs.fluid().slab(), serial.fluid().u());
  if (comm.rank() == 0)
    std::printf("slab coupled scene, %d ranks, 6 intervals (%d sub-steps each): grains x %.2e m, v %.2e (relative), fluid u %.2e (relative)\n",
                comm.size(), serial.substeps(), dx, dv, du);
  CHECK(dx < 1e-12);
  CHECK(dv < 1e-9);
  CHECK(du < 1e-11);
}

TEST_CASE("coupling over z slabs: the coupled scene restarts from per-rank checkpoints bit for bit", "[mpi][coupling][slab]") {
  const parallel::Mpi comm;
  const Geo g(lx, ly, lz, 16, 16, 12, grid::GeometricStretching{2.0});
  const fluid::FluidProperties props{1000.0, 1e-6};
  using Slabs = CoupledStepper<Flow<parallel::Mpi>, Grains<parallel::Mpi>, Policy>;
  StepperConfig cfg;
  cfg.dem_dt = 1.5e-5;
  auto make = [&] { return std::make_unique<Slabs>([&] { return Flow<parallel::Mpi>(g, props, {}, {}, {}, comm); }, [&] { return bed(comm, 12); }, Policy{}, cfg); };
  auto a = make();
  a->fluid().set_turbulent(0.2, 0.012, 0.2, 4242);
  for (int n = 0; n < 3; ++n) a->step();
  const auto path = std::filesystem::temp_directory_path() /
                    ("lesdem_slab_coupled.rank" + std::to_string(comm.rank()) + "of" + std::to_string(comm.size()) + ".ckpt");
  {
    io::CheckpointWriter w;
    a->save(w);
    w.write(path);
  }
  for (int n = 0; n < 3; ++n) a->step();
  auto b = make();
  b->load(io::CheckpointReader(path));
  for (int n = 0; n < 3; ++n) b->step();
  CHECK(b->time() == a->time());
  auto bits = [](const Slabs& s) {
    std::vector<double> out;
    const auto& p = s.grains().particles();
    for (std::size_t i = 0; i < s.grains().size(); ++i)
      for (int d = 0; d < 3; ++d) out.insert(out.end(), {p.get<dem::field::Position>(i)[d], p.get<dem::field::Velocity>(i)[d]});
    const auto& u = s.fluid().u();
    out.insert(out.end(), u.data(), u.data() + u.span().size());
    return out;
  };
  CHECK(bits(*a) == bits(*b));
  std::filesystem::remove(path);
}
