// SPDX-License-Identifier: MIT
// The DEM System as a whole: neighbour list vs brute force with periodic images, contact
// history across rebuilds and re-sorts, outflow, the external-forcing hook (implicit drag,
// added mass), a settled pile that stays at rest, insertion, determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "lesdem/dem.hpp"
#include "common/glass_bead.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;
using dem::field::GlobalId;
using dem::field::Position;
using dem::field::Velocity;

namespace {
using lesdem::test::kDensity;
using lesdem::test::kRadius;
using Hertz = dem::System<dem::contact::HertzMindlin>;
}  // namespace

TEST_CASE("Neighbour list equals brute force on random periodic configurations", "[dem][neighbor]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    dem::Domain dom;
    dom.lo = Vec3(-1e-3, 0, 0.5e-3);
    dom.hi = Vec3(3e-3, 2.5e-3, 4.0e-3);
    dom.periodic = {true, seed == 3, true};
    const double skin = 0.1e-3;
    dem::insertion::Random rng(seed);
    const std::size_t n = 400;
    std::vector<double> x(3 * n), r(n);
    for (std::size_t i = 0; i < n; ++i) {  // overlaps allowed: a pure geometry test
      for (int d = 0; d < 3; ++d) x[3 * i + d] = rng.uniform(dom.lo[d], dom.hi[d]);
      r[i] = rng.uniform(0.1e-3, 0.3e-3);
    }
    dem::NeighborList list;
    list.build(x.data(), r.data(), n, dom, skin);
    std::set<std::pair<std::size_t, std::size_t>> got, want;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < list.num_neighbors(i); ++k) {
        const std::size_t j = list.neighbor(i, k);
        REQUIRE(j > i);
        REQUIRE(got.insert({i, j}).second);  // no duplicates
        Vec3 d = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - Vec3(x[3 * j], x[3 * j + 1], x[3 * j + 2]) + list.shift(i, k);
        CHECK(d.norm() < r[i] + r[j] + skin);  // the image shift gives the short vector
      }
    const Vec3 len = dom.length();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        Vec3 d;
        for (int a = 0; a < 3; ++a) {
          d[a] = x[3 * i + a] - x[3 * j + a];
          if (dom.periodic[static_cast<std::size_t>(a)]) d[a] -= len[a] * std::round(d[a] / len[a]);
        }
        if (d.norm() < r[i] + r[j] + skin) want.insert({i, j});
      }
    INFO("seed " << seed << ": " << got.size() << " listed, " << want.size() << " brute force");
    CHECK(want.size() > 200);
    CHECK(got == want);
  }
  dem::Domain tiny;
  tiny.hi = Vec3(1e-3, 1, 1);
  tiny.periodic = {true, false, false};
  std::vector<double> x{0.5e-3, 0.5, 0.5}, r{0.25e-3};
  dem::NeighborList list;
  CHECK_THROWS_AS(list.build(x.data(), r.data(), 1, tiny, 1e-4), lesdem::Error);
}

TEST_CASE("Grains streaming far along an open axis keep cut-off-wide cells and the brute-force list", "[dem][neighbor]") {
  // A dense clump and a sparse stream 2,000 cut-offs long on an open x axis (z periodic): a
  // grid that coarsened to bound its memory would test far more candidates; the occupied
  // cells alone are stored, so it does not.
  dem::Domain dom;
  dom.hi = Vec3(2.0, 2e-3, 2e-3);
  dom.periodic = {false, false, true};
  const double skin = 0.1e-3, radius = 0.25e-3, cut = 2 * radius + skin;
  dem::insertion::Random rng(4);
  std::vector<double> x, r;
  for (int i = 0; i < 600; ++i) {  // the clump
    x.insert(x.end(), {rng.uniform(0.0, 4e-3), rng.uniform(0.0, 2e-3), rng.uniform(0.0, 2e-3)});
    r.push_back(radius);
  }
  for (int i = 0; i < 60; ++i) {  // the stream, some in pairs
    const double xs = rng.uniform(4e-3, 1.2);
    x.insert(x.end(), {xs, rng.uniform(0.0, 2e-3), rng.uniform(0.0, 2e-3)});
    r.push_back(radius);
    if (i % 3 == 0) x.insert(x.end(), {xs + 0.5 * radius, rng.uniform(0.0, 2e-3), rng.uniform(0.0, 2e-3)}), r.push_back(radius);
  }
  const std::size_t n = r.size();
  dem::NeighborList list;
  list.build(x.data(), r.data(), n, dom, skin);
  double lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < n; ++i) lo = std::min(lo, x[3 * i]), hi = std::max(hi, x[3 * i]);
  CHECK(list.cells()[0] == static_cast<int>(std::floor((hi - lo) / cut)));  // not coarsened
  std::set<std::pair<std::size_t, std::size_t>> got, want;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < list.num_neighbors(i); ++k) REQUIRE(got.insert({i, list.neighbor(i, k)}).second);
  const double lz = dom.length()[2];
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      Vec3 d(x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]);
      d[2] -= lz * std::round(d[2] / lz);
      if (d.norm() < r[i] + r[j] + skin) want.insert({i, j});
    }
  CHECK(want.size() > 1000);
  CHECK(got == want);
}

namespace {
/// Two grains pressed on a floor by gravity, one pushed sideways: a sustained contact with
/// a growing tangential spring. Returns (tangential force history) for the first grain id.
std::vector<double> sheared_pair(double skin, long long resort_interval) {
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.skin = skin;
  cfg.resort_interval = resort_interval;
  cfg.domain.hi = Vec3(0.02, 0.02, 0.02);
  cfg.domain.periodic = {true, false, true};
  dem::contact::HertzMindlin law;
  law.friction = 0.6;
  Hertz s(law, cfg);
  // A column of two grains whose top grain slides slowly along x: the pair stays in contact.
  for (int k = 0; k < 6; ++k) s.add_grain(Vec3(0.002 + 0.003 * k, kRadius, 0.01), kRadius, kDensity);  // spectators
  s.add_grain(Vec3(0.01, kRadius, 0.01), kRadius, kDensity);
  s.add_grain(Vec3(0.01 + 0.2 * kRadius, kRadius * (1 + std::sqrt(4 - 0.04)), 0.01), kRadius, kDensity, Vec3(0.002, 0, 0));
  std::vector<double> out;
  for (int step = 0; step < 3000; ++step) {
    s.step(4e-6);
    const auto& p = s.particles();
    const std::size_t top = p.find(7);
    out.push_back(p.get<dem::field::Force>(top).x());
    out.push_back(p.get<Position>(top).x());
  }
  return out;
}
}  // namespace

TEST_CASE("Contact history is carried across neighbour rebuilds and re-sorts", "[dem][neighbor][history]") {
  const auto ref = sheared_pair(5e-3, 0);     // huge skin: one build, never rebuilt
  const auto reb = sheared_pair(2e-6, 0);     // tiny skin: rebuilt every few steps
  const auto sorted = sheared_pair(2e-6, 7);  // plus a Morton re-sort every 7 steps
  REQUIRE(ref.size() == reb.size());
  double fmax = 0, diff_reb = 0, diff_sort = 0;
  for (std::size_t k = 0; k < ref.size(); k += 2) {
    fmax = std::max(fmax, std::abs(ref[k]));
    diff_reb = std::max(diff_reb, std::abs(ref[k] - reb[k]));
    diff_sort = std::max(diff_sort, std::abs(ref[k] - sorted[k]));
  }
  INFO("max |Fx| " << fmax << ", rebuild diff " << diff_reb << ", resort diff " << diff_sort);
  CHECK(fmax > 1e-7);  // the tangential spring carries load
  CHECK(diff_reb <= 1e-9 * fmax);
  CHECK(diff_sort <= 1e-9 * fmax);
}

TEST_CASE("Grains leaving through the outflow face are counted, recorded and removed", "[dem][outflow]") {
  dem::SystemConfig cfg;
  cfg.gravity = Vec3::Zero();
  cfg.outflow = {true, 0, 0.01};
  cfg.resort_interval = 50;
  Hertz s({}, cfg);
  double mass_out = 0.0;
  std::set<std::uint64_t> expect;
  for (int i = 0; i < 20; ++i) {
    const double vx = i % 2 ? 0.5 : -0.1;  // odd grains head for the face
    const auto k = s.add_grain(Vec3(0.002 + 0.0003 * i, 0.001 * (i % 5), 0.001 * (i / 5)), 0.1e-3, kDensity, Vec3(vx, 0, 0));
    if (i % 2) expect.insert(s.particles().get<GlobalId>(k)), mass_out += s.particles().get<dem::field::Mass>(k);
  }
  const double dt = 2e-6;
  bool saw_reorder = false;
  for (int k = 0; k < 20000; ++k) {
    s.step(dt);
    saw_reorder |= s.reordered();
  }
  CHECK(saw_reorder);
  const auto& out = s.outflow();
  REQUIRE(out.size() == 10);
  CHECK(std::set<std::uint64_t>(out.ids.begin(), out.ids.end()) == expect);
  CHECK(out.total_mass() == Approx(mass_out));
  CHECK(s.size() == 10);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(s.particles().get<GlobalId>(i) % 2 == 0);
  // The first grain to leave (x0 = 0.0077 m, 0.5 m/s) crosses 0.01 m at t = 0.0046 s.
  CHECK(*std::min_element(out.times.begin(), out.times.end()) == Approx((0.01 - 0.0077) / 0.5).margin(2 * dt));
}

namespace {
struct Drag {
  static constexpr bool has_force = false, has_drag = true, has_added_mass = false;
  double k;
  Vec3 u;
  Vec3 impulse = Vec3::Zero();
  double drag_rate(std::size_t) const { return k; }
  Vec3 drag_velocity(std::size_t) const { return u; }
  void add_drag_impulse(std::size_t, const Vec3& j) { impulse += j; }
};
struct DragAddedMass : Drag {
  static constexpr bool has_force = true, has_added_mass = true;
  double m_eff;
  Vec3 f;
  double effective_mass(std::size_t) const { return m_eff; }
  Vec3 force(std::size_t) const { return f; }
};
static_assert(dem::ExternalForcing<Drag> && dem::ExternalForcing<DragAddedMass>);
}  // namespace

TEST_CASE("External drag is implicit: exact discrete relaxation, stable at k dt = 100", "[dem][external]") {
  for (double kdt : {0.1, 100.0}) {
    dem::SystemConfig cfg;
    cfg.gravity = Vec3::Zero();
    Hertz s({}, cfg);
    const Vec3 v0(0.3, -0.2, 0.1);
    s.add_grain(Vec3::Zero(), kRadius, kDensity, v0);
    const double dt = 5e-6, m = s.particles().get<dem::field::Mass>(0);
    Drag ext{kdt / dt, Vec3(0.05, 0.0, -0.02)};
    const double factor = 1.0 / (1.0 + 0.5 * kdt);  // each half kick: (v - u) -> (v - u) / (1 + h k)
    Vec3 expect = v0 - ext.u;
    double prev = (v0 - ext.u).norm();
    for (int k = 0; k < 50; ++k) {
      s.step(dt, ext);
      expect *= factor * factor;
      const Vec3 v = s.particles().get<Velocity>(0);
      CHECK((v - ext.u - expect).norm() <= 1e-13 * v0.norm());
      CHECK((v - ext.u).norm() <= prev + 1e-15 * v0.norm());  // monotone (to round-off), no overshoot even for k dt >> 1
      prev = (v - ext.u).norm();
    }
    // The impulse handed to the fluid is exactly the momentum the grain gained from drag.
    CHECK((ext.impulse - m * (s.particles().get<Velocity>(0) - v0)).norm() <= 1e-12 * m * v0.norm());
  }
}

TEST_CASE("Added mass replaces m in the kicks, gravity stays m g", "[dem][external]") {
  dem::SystemConfig cfg;
  cfg.gravity = Vec3(0, -9.81, 0);
  Hertz s({}, cfg);
  s.add_grain(Vec3::Zero(), kRadius, kDensity);
  const double m = s.particles().get<dem::field::Mass>(0);
  DragAddedMass ext;
  ext.k = 200.0, ext.u = Vec3(0.01, 0, 0), ext.m_eff = 1.2 * m, ext.f = Vec3(0, 0.4 * m * 9.81, 0);
  for (int k = 0; k < 20000; ++k) s.step(5e-6, ext);  // 0.1 s = 20 relaxation times 1/k
  // Terminal state: m_eff k (u - v) + m g + f = 0.
  const Vec3 terminal = ext.u + (m * cfg.gravity + ext.f) / (ext.m_eff * ext.k);
  CHECK((s.particles().get<Velocity>(0) - terminal).norm() < 1e-3 * terminal.norm());
}

TEST_CASE("Random fill: polydisperse, non-overlapping, inside the region, deterministic", "[dem][insertion]") {
  const dem::insertion::Cylinder cyl{Vec3(0.01, 0, 0.01), 3e-3, 0.0, 4e-3};
  const dem::insertion::Diameters dist{0.3e-3, 0.6e-3};
  const auto a = dem::insertion::random_fill(cyl, 300, dist, 42);
  const auto b = dem::insertion::random_fill(cyl, 300, dist, 42);
  REQUIRE(a.size() == 300);
  double dmin = 1, dmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].centre == b[i].centre);
    dmin = std::min(dmin, 2 * a[i].radius), dmax = std::max(dmax, 2 * a[i].radius);
    const Vec3 c = a[i].centre;
    CHECK(std::hypot(c.x() - 0.01, c.z() - 0.01) <= 3e-3 - a[i].radius);
    CHECK(c.y() >= a[i].radius);
    for (std::size_t j = 0; j < i; ++j) CHECK((a[i].centre - a[j].centre).norm() >= a[i].radius + a[j].radius);
  }
  CHECK(dmin < 0.35e-3);
  CHECK(dmax > 0.55e-3);
  const auto lat = dem::insertion::lattice(dem::insertion::Box{Vec3::Zero(), Vec3(1e-3, 2e-3, 1e-3)}, 0.5e-3, 0.5e-3);
  CHECK(lat.size() == 2 * 4 * 2);
}

namespace {
/// A small dense bed: 250 polydisperse grains dropped on a floor, periodic in x and z, settled
/// for 1 s (2e5 steps of 5e-6 s).
Hertz settled_bed() {
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(4e-3, 0.01, 4e-3);
  cfg.domain.periodic = {true, false, true};
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  Hertz s({}, cfg);
  const auto grains = dem::insertion::random_fill(dem::insertion::Box{Vec3(0, 0, 0), Vec3(4e-3, 6e-3, 4e-3)}, 250,
                                                  dem::insertion::Diameters{0.45e-3, 0.55e-3}, 11);
  for (const auto& g : grains) s.add_grain(g.centre, g.radius, kDensity);
  for (int k = 0; k < 200000; ++k) s.step(5e-6);
  return s;
}
}  // namespace

TEST_CASE("A settled dense bed stays at rest (no creep)", "[dem][pile][stability]") {
  Hertz s = settled_bed();
  const std::size_t n = s.size();
  // LIGGGHTS' settled criterion for its 40,000-grain bed is KE < 2e-9 J, i.e. 5e-14 J per grain.
  INFO("after settling: KE " << s.kinetic_energy() << " J, max speed " << s.max_speed());
  REQUIRE(s.kinetic_energy() < 5e-14 * static_cast<double>(n));
  std::vector<Vec3> x0(n);
  for (std::size_t i = 0; i < n; ++i) x0[s.particles().get<GlobalId>(i)] = s.particles().get<Position>(i);
  double ke_max = 0, vmax = 0;
  for (int k = 0; k < 100000; ++k) {
    s.step(5e-6);
    if (k % 500 == 0) ke_max = std::max(ke_max, s.kinetic_energy()), vmax = std::max(vmax, s.max_speed());
  }
  std::vector<double> moved;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 d = s.particles().get<Position>(i) - x0[s.particles().get<GlobalId>(i)];
    d.x() -= 4e-3 * std::round(d.x() / 4e-3);
    d.z() -= 4e-3 * std::round(d.z() / 4e-3);
    moved.push_back(d.norm());
  }
  std::sort(moved.begin(), moved.end());
  const double p95 = moved[moved.size() * 95 / 100];
  INFO("over 1e5 steps (0.5 s): max KE " << ke_max << " J, max speed " << vmax << " m/s, 95th percentile displacement "
                                        << p95 << " m, max " << moved.back() << " m");
  CHECK(ke_max < 5e-14 * static_cast<double>(n));  // never wakes up beyond the settled level
  CHECK(vmax < 0.02);                              // no grain is launched (an instability would)
  CHECK(p95 < 0.01 * 2 * kRadius);                 // the bed as a whole does not creep
  CHECK(s.contact_count() > n);                    // dense: more than one grain-grain contact per grain
}

TEST_CASE("Results are bit-identical run to run for a given thread count", "[dem][determinism]") {
  auto run = [](int threads) {
    lesdem::set_threads(threads);
    std::size_t steps = 0;
    dem::SystemConfig cfg;
    cfg.domain.hi = Vec3(4e-3, 0.01, 4e-3);
    cfg.domain.periodic = {true, false, true};
    cfg.walls.push_back(dem::PlaneWall::floor(0.0));
    cfg.resort_interval = 300;
    cfg.parallel_threshold = 0;  // exercise the threaded paths even for a small bed
    Hertz s({}, cfg);
    for (const auto& g : dem::insertion::random_fill(dem::insertion::Box{Vec3(0, 0, 0), Vec3(4e-3, 6e-3, 4e-3)}, 250,
                                                     dem::insertion::Diameters{0.45e-3, 0.55e-3}, 5))
      s.add_grain(g.centre, g.radius, kDensity);
    for (; steps < 1500; ++steps) s.step(5e-6);
    std::vector<double> state(s.particles().column<Position>().begin(), s.particles().column<Position>().end());
    return state;
  };
  const int nt = lesdem::max_threads();
  const auto a = run(2), b = run(2), c = run(1);
  lesdem::set_threads(nt);
  CHECK(a == b);
  REQUIRE(a.size() == c.size());
  double diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) diff = std::max(diff, std::abs(a[k] - c[k]));
  CHECK(diff < 1e-3);  // 1 vs 2 threads: same physics (round-off may grow in a chaotic flow)
}

TEST_CASE("A grain far outside an open axis is named as a blown-up step, not as a short periodic axis", "[dem][errors]") {
  // Periodic x and z, open y: one grain 10 km above the others makes the capped cell grid
  // coarsen until x has fewer than 3 cells; the error must say what happened.
  dem::SystemConfig cfg;
  cfg.domain.lo = Vec3::Zero();
  cfg.domain.hi = Vec3(0.01, 0.01, 0.01);
  cfg.domain.periodic = {true, false, true};
  cfg.gravity = Vec3::Zero();
  Hertz s(dem::contact::HertzMindlin{}, cfg);
  for (int a = 0; a < 8; ++a)
    for (int c = 0; c < 8; ++c) s.add_grain(Vec3(1.25e-3 * (a + 0.5), 1e-3, 1.25e-3 * (c + 0.5)), 2.5e-4, 2500.0);
  s.step(5e-6);  // a sane bed builds its grid
  s.add_grain(Vec3(5e-3, 1e4, 5e-3), 2.5e-4, 2500.0);
  CHECK_THROWS_WITH(s.step(5e-6), Catch::Contains("grain positions along axis 1") && Catch::Contains("a grain left it"));
}
