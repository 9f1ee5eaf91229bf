// SPDX-License-Identifier: MIT
// dem::System over z slabs against the serial System: a sheared bed of 800 grains with the
// barchan's contact law and rolling torque (Hertz-Mindlin with tangential springs,
// ConstantTorque), drifting along the periodic span at 0.5 m/s over a floor at rest, so that
// grains cross every slab face and the periodic wrap, with enduring contacts (their springs
// travel with the migrating grains) and wall contacts (their springs too). Every rank builds
// the scene alike and runs the serial System beside its slab. Pairs with a ghost are evaluated
// on both ranks and every grain's force is summed in another order than the serial one, so
// the results agree to round-off, amplified by the contacts over the run: measured at 2 and
// 4 ranks after 300 steps (23 rebuilds), positions 6e-17 m, velocities 3e-13 m/s, spins
// 9e-10 rad/s; the tolerances are 100-1000 x that, while a run that drops the histories
// arriving with migrated grains is off by 6e-4 m/s and 3.6 rad/s within 150 steps
// (LESDEM_TEST_TRACE=1 prints the growth). A serial run with one velocity changed by 1e-15
// relative diverges alike: the growth is the bed's, not the decomposition's. Restart from
// per-rank checkpoints continues bit for bit; another rank's state is refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/dem/gather_grains.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/parallel.hpp"

using namespace lesdem;
using namespace lesdem::dem;

namespace {
template <class Comm>
using Bed = System<contact::HertzMindlin, rolling::ConstantTorque, rotation::Free, Comm>;

double hash01(std::uint64_t n, int salt) {  // a deterministic value in [0, 1)
  std::uint64_t h = (n + 1) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(salt) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31, h *= 0x94D049BB133111EBull, h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

constexpr double lx = 0.008, ly = 0.01, lz = 0.02, drift = 0.5;

SystemConfig config() {
  SystemConfig c;
  c.domain.lo = Vec3::Zero();
  c.domain.hi = Vec3(lx, ly, lz);
  c.domain.periodic = {true, false, true};
  c.walls = {PlaneWall::floor(0.0), PlaneWall::lid(ly)};
  c.gravity = Vec3(0.0, -9.81, 0.0);
  c.resort_interval = 150;  // re-sorts inside the run, between migrations
  return c;
}

// The same scene on every rank, grains added in the same order (global ids 0..799): a loose
// cubic lattice of 1 mm cells, radii 0.45-0.5 mm, drifting along z with a random jitter.
template <class Comm>
Bed<Comm> make(Comm comm = {}) {
  Bed<Comm> s(contact::HertzMindlin{}, config(), rolling::ConstantTorque{0.05}, comm);
  std::uint64_t g = 0;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 8; ++i, ++g) {
        const Vec3 x((i + 0.5) * 1e-3, (j + 0.55) * 1e-3, (k + 0.5) * 1e-3);
        const Vec3 v(0.05 * (hash01(g, 1) - 0.5), 0.05 * (hash01(g, 2) - 0.5), drift + 0.05 * (hash01(g, 3) - 0.5));
        s.add_grain(x, 4.5e-4 + 5e-5 * hash01(g, 4), 2500.0, v, Vec3::Zero(), static_cast<std::uint16_t>(g % 3));
      }
  return s;
}

// The largest difference over every rank's grains from the serial grains with the same ids,
// of positions (m, across the wrap), velocities and spins, and whether every id is on exactly
// one rank.
struct Difference {
  double x = 0.0, v = 0.0, w = 0.0;
  bool each_once = false;
};
template <class Split, class Whole>
Difference difference(const Split& split, const Whole& whole) {
  std::unordered_map<std::uint64_t, std::size_t> at;
  const auto& q = whole.particles();
  for (std::size_t i = 0; i < whole.size(); ++i) at.emplace(q.template get<field::GlobalId>(i), i);
  Difference d;
  const auto& p = split.particles();
  std::int64_t missing = 0, id_sum = 0;
  for (std::size_t i = 0; i < split.size(); ++i) {
    const auto it = at.find(p.template get<field::GlobalId>(i));
    if (it == at.end()) {
      ++missing;
      continue;
    }
    id_sum += static_cast<std::int64_t>(it->first);
    Vec3 dx = p.template get<field::Position>(i) - q.template get<field::Position>(it->second);
    dx.x() -= lx * std::round(dx.x() / lx);
    dx.z() -= lz * std::round(dx.z() / lz);
    d.x = std::max(d.x, dx.cwiseAbs().maxCoeff());
    d.v = std::max(d.v, (p.template get<field::Velocity>(i) - q.template get<field::Velocity>(it->second)).cwiseAbs().maxCoeff());
    d.w = std::max(d.w, (p.template get<field::Omega>(i) - q.template get<field::Omega>(it->second)).cwiseAbs().maxCoeff());
  }
  const auto& comm = split.comm();
  const auto n = static_cast<std::int64_t>(whole.size());
  d.each_once = comm.sum(missing) == 0 && comm.sum(static_cast<std::int64_t>(split.size())) == n &&
                comm.sum(id_sum) == n * (n - 1) / 2;
  d.x = comm.max(d.x), d.v = comm.max(d.v), d.w = comm.max(d.w);
  return d;
}

template <class S>
std::vector<double> state_bits(const S& s) {  // every owned grain's moving fields, in storage order
  std::vector<double> out;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.push_back(static_cast<double>(p.template get<field::GlobalId>(i)));
    for (int d = 0; d < 3; ++d)
      out.insert(out.end(), {p.template get<field::Position>(i)[d], p.template get<field::Velocity>(i)[d], p.template get<field::Omega>(i)[d]});
  }
  return out;
}
}  // namespace

TEST_CASE("DEM over z slabs: a drifting sheared bed matches the serial System", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  auto whole = make<parallel::Serial>();
  auto split = make(comm);
  const double dt = 0.9 * whole.stable_dt();  // ~1.3e-5 s
  constexpr int steps = 300;
  CHECK(split.stable_dt() == whole.stable_dt());  // the smallest over ranks
  INFO(comm.size() << " ranks, rank " << comm.rank() << ", " << split.size() << " grains owned, " << split.ghost_count() << " ghosts");
  whole.step(dt);
  split.step(dt);
  const Difference first = difference(split, whole);
  CHECK(first.each_once);
  CHECK(first.x <= 1e-18);  // measured 0 (the first drift uses the initial forces' kick)
  CHECK(first.v <= 1e-15);  // the first step's forces summed in another order (measured <= 1e-17 m/s)
  CHECK(first.w <= 1e-11);  // rad/s: ~1e4 rad/s per N m of torque on a 0.5 mm bead
  const std::int64_t owned_at_start = comm.sum(static_cast<std::int64_t>(split.size()));
  std::vector<std::uint64_t> mine_at_start;
  for (std::size_t i = 0; i < split.size(); ++i) mine_at_start.push_back(split.particles().get<field::GlobalId>(i));
  for (int n = 1; n < steps; ++n) {
    whole.step(dt), split.step(dt);
    if (std::getenv("LESDEM_TEST_TRACE") && n % 50 == 0) {  // the growth of the difference, for the comment above
      const Difference d = difference(split, whole);
      if (comm.rank() == 0) std::printf("step %d: x %.3e m, v %.3e m/s, w %.3e rad/s\n", n, d.x, d.v, d.w);
    }
  }
  const Difference end = difference(split, whole);
  CHECK(end.each_once);
  CHECK(owned_at_start == 800);
  // A drift of 300 dt x 0.5 m/s ~ 2 mm: grains crossed faces; count those that changed rank.
  std::int64_t left = 0;
  for (std::uint64_t g : mine_at_start) left += split.particles().find(g) >= split.size();
  if (split.slab().holders > 1) CHECK(comm.sum(left) > 50);
  CHECK(whole.contact_count() > 150);  // enduring contacts (and their springs) across the migrations
  CHECK(split.rebuild_count() > 15);    // rebuilds (every ~14 steps at this drift) migrate the grains
  CHECK(end.x <= 1e-14);  // m, of 1 mm grains
  CHECK(end.v <= 1e-10);  // m/s, of 0.5 m/s
  CHECK(end.w <= 1e-6);   // rad/s, of ~100 rad/s
  CHECK(std::abs(split.kinetic_energy() - whole.kinetic_energy()) <= 1e-12 * whole.kinetic_energy());
}

TEST_CASE("DEM over z slabs: gather_grains puts every rank's grains on the root, sorted by id, bit for bit", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  auto whole = make<parallel::Serial>();
  auto split = make(comm);
  const double dt = 0.9 * whole.stable_dt();
  for (int n = 0; n < 60; ++n) whole.step(dt), split.step(dt);  // grains have changed rank; ghosts are stored
  if (split.slab().holders > 1) CHECK(comm.sum(static_cast<std::int64_t>(split.ghost_count())) > 0);
  Bed<parallel::Mpi>::particles_type all;
  gather_grains(split.particles(), split.size(), comm, all, comm.size() - 1);  // onto the last rank
  if (comm.rank() != comm.size() - 1) {
    CHECK(all.size() == 0);
    return;
  }
  REQUIRE(all.size() == whole.size());
  const auto& q = whole.particles();
  double dv = 0.0;
  bool fields_equal = true;
  for (std::size_t k = 0; k < all.size(); ++k) {
    REQUIRE(all.get<field::GlobalId>(k) == k);  // ids 0..799 in order, each once
    const std::size_t i = q.find(k), own = split.particles().find(k);
    dv = std::max(dv, (all.get<field::Velocity>(k) - q.get<field::Velocity>(i)).cwiseAbs().maxCoeff());
    if (own < split.size())  // this rank's own grain: copied bit for bit, every field
      fields_equal = fields_equal && all.get<field::Position>(k) == split.particles().get<field::Position>(own) &&
                     all.get<field::Omega>(k) == split.particles().get<field::Omega>(own) &&
                     all.get<field::Material>(k) == split.particles().get<field::Material>(own) &&
                     all.get<field::Mass>(k) == split.particles().get<field::Mass>(own);
  }
  CHECK(fields_equal);
  CHECK(dv <= 1e-11);  // the serial run's grains (summation order only; measured below 1e-13 m/s)
}

TEST_CASE("DEM over z slabs: a restart from per-rank checkpoints continues bit for bit", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  auto a = make(comm);
  const double dt = 0.9 * a.stable_dt();
  for (int n = 0; n < 400; ++n) a.step(dt);
  const auto path = std::filesystem::temp_directory_path() /
                    ("lesdem_slab_dem.rank" + std::to_string(comm.rank()) + "of" + std::to_string(comm.size()) + ".ckpt");
  {
    io::CheckpointWriter w;
    a.save(w);
    w.write(path);
  }
  for (int n = 0; n < 300; ++n) a.step(dt);
  auto b = make(comm);
  b.load(io::CheckpointReader(path));
  for (int n = 0; n < 300; ++n) b.step(dt);
  CHECK(state_bits(a) == state_bits(b));
  CHECK(a.rebuild_count() == b.rebuild_count());
  // Another rank's state is refused, naming the slab record (every rank tries its neighbour's).
  if (a.slab().holders > 1) {
    comm.barrier();
    const auto other = std::filesystem::temp_directory_path() /
                       ("lesdem_slab_dem.rank" + std::to_string((comm.rank() + 1) % comm.size()) + "of" + std::to_string(comm.size()) + ".ckpt");
    auto c = make(comm);
    CHECK_THROWS_WITH(c.load(io::CheckpointReader(other)), Catch::Contains("slab"));
    comm.barrier();
  }
  std::filesystem::remove(path);
}

TEST_CASE("DEM over z slabs: configurations it cannot split are refused by name", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  if (comm.size() == 1) return;  // one rank is the serial System
  SystemConfig c = config();
  c.domain.periodic[2] = false;
  CHECK_THROWS_WITH((Bed<parallel::Mpi>(contact::HertzMindlin{}, c, rolling::ConstantTorque{0.05}, comm)), Catch::Contains("dem.domain.periodic[2]"));
  c = config();
  c.sleep.enabled = true;
  CHECK_THROWS_WITH((Bed<parallel::Mpi>(contact::HertzMindlin{}, c, rolling::ConstantTorque{0.05}, comm)), Catch::Contains("dem.sleep.enabled"));
}
