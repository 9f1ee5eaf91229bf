// SPDX-License-Identifier: MIT
// Sleeping grains (dem/sleeping.hpp): on with nobody quiet it is the plain step bit for bit;
// a poured bed falls asleep where it would come to rest, sleepers do not move (also across
// re-sorts), an impact, a change of load and a grain pressing on them wake them, a restart
// continues bit for bit, bad thresholds are named.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "common/glass_bead.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;
using dem::field::GlobalId;
using dem::field::Position;
using dem::field::Velocity;

namespace {
using RollingHertz = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque>;
using lesdem::test::kDensity;
constexpr double kDt = 5e-6;

dem::Sleeping sleeping_on() {
  dem::Sleeping s;
  s.enabled = true;
  return s;
}

RollingHertz poured_bed(const dem::Sleeping& sleep, int steps, int threads = 1) {
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(4e-3, 0.012, 4e-3);
  cfg.domain.periodic = {true, false, true};
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.resort_interval = 1000;
  cfg.parallel_threshold = threads > 1 ? 0 : 4096;
  cfg.sleep = sleep;
  dem::contact::HertzMindlin law;
  law.restitution = 0.1;  // the barchan's glass beads
  RollingHertz s(law, cfg, dem::rolling::ConstantTorque{0.05, 0.05});
  for (const auto& g : dem::insertion::random_fill(dem::insertion::Box{Vec3(0, 0, 0), Vec3(4e-3, 6e-3, 4e-3)}, 250,
                                                   dem::insertion::Diameters{0.45e-3, 0.55e-3}, 11))
    s.add_grain(g.centre, g.radius, kDensity);
  for (int k = 0; k < steps; ++k) s.step(kDt);
  return s;
}

std::map<std::uint64_t, Vec3> positions_by_id(const RollingHertz& s, bool sleepers_only) {
  std::map<std::uint64_t, Vec3> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!sleepers_only || s.asleep()[i]) out[s.particles().get<GlobalId>(i)] = s.particles().get<Position>(i);
  return out;
}

double mean_height(const RollingHertz& s) {
  double y = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) y += s.particles().get<Position>(i).y();
  return y / static_cast<double>(s.size());
}

// A horizontal force on every grain above a height, switched on by the test: a fluid load.
struct ShearLoad {
  static constexpr bool has_force = true, has_drag = false, has_added_mass = false;
  const RollingHertz* s = nullptr;
  double above = 0.0, fx = 0.0;
  Vec3 force(std::size_t i) const {
    return s->particles().get<Position>(i).y() > above ? Vec3(fx, 0.0, 0.0) : Vec3::Zero();
  }
};
static_assert(dem::ExternalForcing<ShearLoad>);

// A horizontal force on one grain (by global id).
struct PushOne {
  static constexpr bool has_force = true, has_drag = false, has_added_mass = false;
  const RollingHertz* s = nullptr;
  std::uint64_t id = 0;
  double fx = 0.0;
  Vec3 force(std::size_t i) const { return s->particles().get<GlobalId>(i) == id ? Vec3(fx, 0.0, 0.0) : Vec3::Zero(); }
};
static_assert(dem::ExternalForcing<PushOne>);
}  // namespace

TEST_CASE("Sleeping on with no grain ever quiet is the plain step bit for bit", "[dem][sleep]") {
  dem::Sleeping never = sleeping_on();
  never.sleep_speed = 1e-200;  // squares to 0: no grain is ever slower
  never.wake_speed = 1e-200;
  never.check_interval = 7;
  const int nt = lesdem::max_threads();
  for (int threads : {1, 2}) {
    lesdem::set_threads(threads);
    const RollingHertz off = poured_bed(dem::Sleeping{}, 3000, threads);
    const RollingHertz on = poured_bed(never, 3000, threads);
    INFO(threads << " threads");
    CHECK(on.sleeping_count() == 0);
    CHECK(std::equal(off.particles().column<Position>().begin(), off.particles().column<Position>().end(),
                     on.particles().column<Position>().begin()));
    CHECK(std::equal(off.particles().column<Velocity>().begin(), off.particles().column<Velocity>().end(),
                     on.particles().column<Velocity>().begin()));
  }
  lesdem::set_threads(nt);
}

TEST_CASE("A poured bed falls asleep where it comes to rest, and sleepers stay put across re-sorts", "[dem][sleep]") {
  RollingHertz awake = poured_bed(dem::Sleeping{}, 60000);
  RollingHertz s = poured_bed(sleeping_on(), 60000);
  const double frac = static_cast<double>(s.sleeping_count()) / static_cast<double>(s.size());
  INFO("asleep " << s.sleeping_count() << " of " << s.size() << "; mean height " << mean_height(s) << " m, awake run "
                 << mean_height(awake) << " m");
  CHECK(frac > 0.8);
  // The same packing to within a tenth of a grain (the pour is chaotic: not bit for bit).
  CHECK(std::abs(mean_height(s) - mean_height(awake)) < 0.05e-3);
  // Sleep states change only at checks (every 100 steps): a grain asleep at every check
  // was asleep throughout, and must not have moved.
  const auto before = positions_by_id(s, true);
  std::map<std::uint64_t, int> asleep_checks;
  int checks = 0;
  double vmax = 0.0;
  for (int k = 1; k <= 20000; ++k) {  // 20 re-sorts
    s.step(kDt);
    vmax = std::max(vmax, s.max_speed());
    if (k % 100 == 0) {
      ++checks;
      for (const auto& [id, x] : positions_by_id(s, true)) ++asleep_checks[id];
    }
  }
  const auto after = positions_by_id(s, true);
  int same = 0, kept = 0;
  for (const auto& [id, x] : after)
    if (auto it = before.find(id); it != before.end() && asleep_checks[id] == checks) ++kept, same += (it->second == x);
  INFO("asleep throughout: " << kept << ", of which unmoved " << same << "; max speed " << vmax << " m/s");
  CHECK(kept > static_cast<int>(0.7 * static_cast<double>(s.size())));
  CHECK(same == kept);  // a sleeper is held where it is, whatever the storage order did
  CHECK(vmax < 0.01);   // nothing is launched by grains resting on sleepers
  CHECK(s.max_overlap_ratio() < 0.02);
}

TEST_CASE("An impact wakes the sleepers it reaches and the grain comes to rest on the bed", "[dem][sleep]") {
  RollingHertz s = poured_bed(sleeping_on(), 60000);
  double top = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.particles().get<Position>(i).y() + s.particles().get<dem::field::Radius>(i));
  const std::size_t asleep0 = s.sleeping_count();
  REQUIRE(asleep0 > s.size() / 2);
  s.add_grain(Vec3(2e-3, top + 1e-3, 2e-3), 0.25e-3, kDensity, Vec3(0.0, -0.3, 0.0));
  std::size_t fewest = asleep0;
  double worst_overlap = 0.0;
  for (int k = 0; k < 40000; ++k) {
    s.step(kDt);
    fewest = std::min(fewest, s.sleeping_count());
    if (k % 100 == 0) worst_overlap = std::max(worst_overlap, s.max_overlap_ratio());
  }
  const std::size_t last = s.particles().find(s.particles().next_global_id() - 1);
  REQUIRE(last < s.size());
  const double y = s.particles().get<Position>(last).y();
  INFO("asleep before the impact " << asleep0 << ", fewest after " << fewest << ", at the end " << s.sleeping_count()
                                   << "; impactor at y = " << y << " m, bed top " << top << " m, worst overlap " << worst_overlap);
  CHECK(fewest < asleep0);                     // the impact woke grains
  CHECK(y > top - 0.5e-3);                     // it rests on the bed, not inside it
  CHECK(y < top + 0.5e-3);
  CHECK(s.particles().get<Velocity>(last).norm() < 1e-3);
  CHECK(worst_overlap < 0.05);                 // sleepers push back like the packing they are
  CHECK(s.sleeping_count() > s.size() / 2);    // and the bed goes back to sleep
}

TEST_CASE("A change of fluid load wakes sleepers and sets them moving", "[dem][sleep]") {
  RollingHertz s = poured_bed(sleeping_on(), 60000);
  const std::size_t asleep0 = s.sleeping_count();
  REQUIRE(asleep0 > s.size() / 2);
  ShearLoad load{&s, mean_height(s), 0.0};
  for (int k = 0; k < 2000; ++k) s.step(kDt, load);  // the hook present, no load: nothing changes
  CHECK(s.sleeping_count() >= asleep0 * 9 / 10);
  const double m = kDensity * 4.0 / 3.0 * 3.14159 * std::pow(0.25e-3, 3);
  load.fx = 2.0 * m * 9.81;  // twice a grain's weight: the upper grains must move
  for (int k = 0; k < 4000; ++k) s.step(kDt, load);
  double ux = 0.0;
  int upper = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.particles().get<Position>(i).y() > load.above) ux += s.particles().get<Velocity>(i).x(), ++upper;
  INFO("asleep before " << asleep0 << ", after the load " << s.sleeping_count() << "; mean u_x above " << ux / upper << " m/s");
  CHECK(s.sleeping_count() < asleep0 - static_cast<std::size_t>(upper) / 2);
  CHECK(ux / upper > 0.01);
}

TEST_CASE("A grain pressing on sleepers wakes them, however slowly it moves", "[dem][sleep]") {
  RollingHertz s = poured_bed(sleeping_on(), 60000);
  REQUIRE(s.sleeping_count() > s.size() / 2);
  dem::Sleeping by_force_only = sleeping_on();
  by_force_only.wake_speed = 1.0;  // no neighbour is that fast: only net forces wake
  s.set_sleeping(by_force_only);
  // The highest sleeper is pushed sideways by half its weight: its neighbours feel it
  // through their contacts, not through any speed.
  std::size_t top = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.asleep()[i] && s.particles().get<Position>(i).y() > s.particles().get<Position>(top).y()) top = i;
  REQUIRE(s.asleep()[top]);
  const std::uint64_t id = s.particles().get<GlobalId>(top);
  std::vector<std::uint64_t> touching;  // the grains it touches
  for (std::size_t j = 0; j < s.size(); ++j) {
    const Vec3 d = s.particles().get<Position>(j) - s.particles().get<Position>(top);
    const double reach = s.particles().get<dem::field::Radius>(j) + s.particles().get<dem::field::Radius>(top);
    if (j != top && d.norm() < reach) touching.push_back(s.particles().get<GlobalId>(j));
  }
  REQUIRE(!touching.empty());
  const double m = kDensity * 4.0 / 3.0 * 3.14159 * std::pow(s.particles().get<dem::field::Radius>(top), 3);
  PushOne push{&s, id, 0.5 * m * 9.81};
  std::size_t woken = 0;
  for (int k = 0; k < 1000; ++k) {
    s.step(kDt, push);
    if (k % 100 == 99)
      for (const auto nid : touching)
        if (const std::size_t j = s.particles().find(nid); j < s.size() && !s.asleep()[j]) ++woken;
  }
  INFO("touching grains " << touching.size() << ", awake at the checks (summed) " << woken);
  CHECK(woken > 0);
}

TEST_CASE("A restart with sleeping grains continues bit for bit", "[dem][sleep][checkpoint]") {
  RollingHertz a = poured_bed(sleeping_on(), 30000);
  REQUIRE(a.sleeping_count() > 0);
  const auto path = std::filesystem::temp_directory_path() / "lesdem_sleep.ckpt";
  {
    lesdem::io::CheckpointWriter w;
    a.save(w);
    w.write(path);
  }
  for (int k = 0; k < 3000; ++k) a.step(kDt);
  RollingHertz b = poured_bed(sleeping_on(), 0);
  b.load(lesdem::io::CheckpointReader(path));
  for (int k = 0; k < 3000; ++k) b.step(kDt);
  std::filesystem::remove(path);
  CHECK(a.sleeping_count() == b.sleeping_count());
  CHECK(std::equal(a.particles().column<Position>().begin(), a.particles().column<Position>().end(),
                   b.particles().column<Position>().begin()));
  CHECK(std::equal(a.particles().column<Velocity>().begin(), a.particles().column<Velocity>().end(),
                   b.particles().column<Velocity>().begin()));
}

TEST_CASE("Sleeping thresholds out of range are named", "[dem][sleep][errors]") {
  RollingHertz s = poured_bed(dem::Sleeping{}, 0);
  dem::Sleeping bad = sleeping_on();
  bad.wake_speed = 0.5 * bad.sleep_speed;
  CHECK_THROWS_WITH(s.set_sleeping(bad), Catch::Contains("dem.sleep.wake_speed"));
  bad = sleeping_on();
  bad.check_interval = 0;
  CHECK_THROWS_WITH(s.set_sleeping(bad), Catch::Contains("dem.sleep.check_interval"));
  bad = sleeping_on();
  bad.quiet_time = -1.0;
  CHECK_THROWS_WITH(s.set_sleeping(bad), Catch::Contains("dem.sleep.quiet_time"));
  CHECK(s.sleeping_count() == 0);
}
