// SPDX-License-Identifier: MIT
// The grains' z-slab exchanges against a whole-span reference that every rank builds: 3,000
// grains with distinct fields, split as the fluid's planes split (8 and 10 planes; 3 planes
// leave a rank without a slab at 4 ranks), then moved by up to 0.9 of a slab (some across
// the periodic wrap). After migration every grain is on exactly one rank, inside its slab,
// with every field bit for bit (global id, material, velocity, spin, mass, inertia); the
// ghosts of each rank are exactly the neighbours' grains within the width of its faces, their
// z shifted across the wrap; a grain that moved past the neighbouring slab stops every rank
// with an error naming it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/detail/grain_store.hpp"
#include "lesdem/dem/slab_exchange.hpp"
#include "lesdem/parallel.hpp"

using namespace lesdem;
using namespace lesdem::dem;
using Store = dem::detail::grain_store<true>::type;

namespace {
constexpr std::size_t grains = 3000;
double hash01(std::uint64_t n, int salt) {  // a deterministic value in [0, 1)
  std::uint64_t h = (n + 1) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(salt) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 31, h *= 0x94D049BB133111EBull, h ^= h >> 29;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}
// Every rank: the same grains, global ids 0..n-1, z in [0, 1).
Store whole_span() {
  Store p;
  for (std::size_t g = 0; g < grains; ++g) {
    const std::size_t i = p.add();
    p.get<field::Position>(i) = Vec3(hash01(g, 1), hash01(g, 2), hash01(g, 3));
    p.get<field::Velocity>(i) = Vec3(hash01(g, 4), -hash01(g, 5), hash01(g, 6));
    p.get<field::Omega>(i) = Vec3(hash01(g, 7), hash01(g, 8), -hash01(g, 9));
    p.get<field::Radius>(i) = 0.002 + 0.001 * hash01(g, 10);
    p.get<field::Mass>(i) = 1.0 + hash01(g, 11);
    p.get<field::Inertia>(i) = 0.1 + hash01(g, 12);
    p.get<field::Material>(i) = static_cast<std::uint16_t>(g % 7);
  }
  return p;
}
Store keep_owned(const Store& all, const GrainSlab& s) {
  Store p = all;
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (s.holds() && s.owns(p.get<field::Position>(i).z())) mine.push_back(i);
  p.permute(mine);
  return p;
}
double wrap(double z) { return z - std::floor(z); }
// Grain g's move along z: up to 0.9 of the thinnest slab either way.
double move_of(std::uint64_t g, double reach) { return (2.0 * hash01(g, 13) - 1.0) * 0.9 * reach; }
double thinnest(const GrainSlab& s) {
  double t = 1.0;
  for (int r = 0; r < s.holders; ++r) t = std::min(t, s.of(r).z_hi - s.of(r).z_lo);
  return t;
}
// Fields of grain i of a against grain j of b (z compared after a shift).
bool same_grain(const Store& a, std::size_t i, const Store& b, std::size_t j, double z_shift = 0.0) {
  const Vec3 xa = a.get<field::Position>(i), xb = b.get<field::Position>(j);
  return a.get<field::GlobalId>(i) == b.get<field::GlobalId>(j) && xa.x() == xb.x() && xa.y() == xb.y() && xa.z() == xb.z() + z_shift &&
         a.get<field::Velocity>(i) == b.get<field::Velocity>(j) && a.get<field::Omega>(i) == b.get<field::Omega>(j) &&
         a.get<field::Radius>(i) == b.get<field::Radius>(j) && a.get<field::Mass>(i) == b.get<field::Mass>(j) &&
         a.get<field::Inertia>(i) == b.get<field::Inertia>(j) && a.get<field::Material>(i) == b.get<field::Material>(j);
}
}  // namespace

TEST_CASE("grain slabs: migration leaves every grain once, in its slab, with every field", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  for (int nz : {8, 10, 3}) {
    const GrainSlab s = grain_slab(nz, 1.0, comm);
    Store all = whole_span();
    Store mine = keep_owned(all, s);
    const double reach = thinnest(s);
    for (Store* p : {&all, &mine})
      for (std::size_t i = 0; i < p->size(); ++i) p->get<field::Position>(i).z() += move_of(p->get<field::GlobalId>(i), reach);
    for (std::size_t i = 0; i < all.size(); ++i) all.get<field::Position>(i).z() = wrap(all.get<field::Position>(i).z());
    const std::size_t before = mine.size();
    const MigrationCount moved = migrate(mine, s, comm);
    INFO(nz << " planes, " << comm.size() << " ranks, rank " << comm.rank());
    CHECK(mine.size() == before - moved.sent_down - moved.sent_up + moved.received);
    std::int64_t bad = 0, ids = 0, crossed = static_cast<std::int64_t>(moved.sent_down + moved.sent_up);
    std::uint64_t id_sum = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const std::uint64_t gid = mine.get<field::GlobalId>(i);
      bad += !s.owns(mine.get<field::Position>(i).z());
      bad += gid >= grains || !same_grain(mine, i, all, static_cast<std::size_t>(gid));
      id_sum += gid * gid;
      ++ids;
    }
    CHECK(comm.sum(bad) == 0);
    CHECK(comm.sum(ids) == static_cast<std::int64_t>(grains));
    // Each id once: the sum of squares of 0..n-1 (a duplicate with a missing id would change it).
    CHECK(comm.sum(static_cast<std::int64_t>(id_sum)) == static_cast<std::int64_t>((grains - 1) * grains * (2 * grains - 1) / 6));
    if (comm.size() > 1 && s.holders > 1) CHECK(comm.sum(crossed) > 100);  // the moves did cross faces
    // The kept grains first, in their order (ascending ids, as split).
    const std::size_t kept = before - moved.sent_down - moved.sent_up;
    for (std::size_t i = 1; i < kept; ++i) CHECK(mine.get<field::GlobalId>(i - 1) < mine.get<field::GlobalId>(i));
  }
}

TEST_CASE("grain slabs: the ghosts are the neighbours' grains within the width, shifted across the wrap", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  const double width = 0.05;
  for (int nz : {8, 10, 3}) {
    const GrainSlab s = grain_slab(nz, 1.0, comm);
    const Store all = whole_span();
    const Store mine = keep_owned(all, s);
    Store ghosts;
    exchange_ghosts(mine, s, width, comm, ghosts);
    // The expected ghosts from the whole span: (id, shifted z) of the previous slab's grains
    // within the width of its upper face and of the next slab's near its lower face.
    std::vector<std::tuple<std::uint64_t, double>> want, got;
    if (s.holds() && s.holders > 1) {
      const GrainSlab below = s.of(s.prev()), above = s.of(s.next());
      for (std::size_t i = 0; i < all.size(); ++i) {
        const double z = all.get<field::Position>(i).z();
        const std::uint64_t gid = all.get<field::GlobalId>(i);
        if (below.owns(z) && z >= below.z_hi - width) want.emplace_back(gid, z + (s.rank == 0 ? -1.0 : 0.0));
        if (above.owns(z) && z < above.z_lo + width) want.emplace_back(gid, z + (s.rank == s.holders - 1 ? 1.0 : 0.0));
      }
    }
    std::int64_t bad = 0;
    for (std::size_t i = 0; i < ghosts.size(); ++i) {
      const std::uint64_t gid = ghosts.get<field::GlobalId>(i);
      const double z = ghosts.get<field::Position>(i).z();
      got.emplace_back(gid, z);
      bad += gid >= grains || !same_grain(ghosts, i, all, static_cast<std::size_t>(gid), z - all.get<field::Position>(gid).z());
      bad += z >= s.z_lo && z < s.z_hi;  // a ghost lies outside the slab
    }
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    INFO(nz << " planes, " << comm.size() << " ranks, rank " << comm.rank() << ": " << got.size() << " ghosts, " << want.size() << " expected");
    CHECK(got == want);
    CHECK(comm.sum(bad) == 0);
    if (comm.size() > 1 && s.holders > 1) CHECK(comm.sum(static_cast<std::int64_t>(ghosts.size())) > 100);
  }
}

TEST_CASE("grain slabs: a grain moved past the neighbouring slab stops every rank", "[mpi][dem][slab]") {
  const parallel::Mpi comm;
  const GrainSlab s = grain_slab(8, 1.0, comm);
  if (s.holders < 4) return;  // with three slabs or fewer every other slab is a neighbour
  Store mine = keep_owned(whole_span(), s);
  // Rank 0's first grain into the middle of slab 2 (rank 0's neighbours are 1 and the last).
  if (comm.rank() == 0 && !mine.empty()) mine.get<field::Position>(0).z() = 0.5 * (s.of(2).z_lo + s.of(2).z_hi);
  CHECK_THROWS_AS(migrate(mine, s, comm), Error);  // on every rank: none is left waiting
  Store ghosts;
  CHECK_THROWS_AS(exchange_ghosts(mine, s, 0.3, comm, ghosts), Error);  // a width thicker than a slab (0.25)
}
