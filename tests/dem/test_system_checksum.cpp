// SPDX-License-Identifier: MIT
// The DEM System's arithmetic pinned by a checksum of a whole run: a sheared, rolling,
// draining bed in the barchan's configuration (x open with an inlet wall and an outflow face,
// z periodic, a floor; Hertz-Mindlin with history, constant rolling torque, an implicit drag
// hook) run through rebuilds, Morton re-sorts and removals, on 1 and 2 threads. A change that
// only moves code (splitting System along its seams) must leave every bit of the state
// unchanged; a change of arithmetic must update the stored values on purpose, and say why
// in its commit. Built with -ffp-contract=off (tests/dem/CMakeLists.txt) so that the values
// do not depend on whether the compiler fuses a multiply-add across a moved line or on the
// machine's SIMD width.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/dem.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;

namespace {

/// FNV-1a over bytes: a stable 64-bit digest (std::hash is not specified to be stable).
struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  }
  template <class T>
  void values(const T* p, std::size_t n) { bytes(p, n * sizeof(T)); }
};

/// A checkpoint writer that digests only the contact histories (the rest of the dynamic
/// state is digested from the grains directly, so that storage-only records such as a cached
/// per-grain reciprocal may be added without changing the digest).
struct HistoryDigest {
  Digest* d;
  template <class T>
  void put(const std::string& name, const std::vector<T>& v) {
    if (name.size() >= 7 && name.compare(name.size() - 7, 7, "history") == 0) {
      d->bytes(name.data(), name.size());
      d->values(v.data(), v.size());
    }
  }
  template <class T>
  void put(const std::string&, const T&) {}
};

/// An imposed shear flow u = (U y / H, 0, 0) acting through the implicit drag hook and a
/// small explicit lift, as a coupler would.
template <class Scene>
struct ShearFlow {
  static constexpr bool has_force = true, has_drag = true, has_added_mass = false;
  const Scene* sys;
  double U, H, rate;
  Vec3 impulse = Vec3::Zero();
  Vec3 force(std::size_t i) const {
    const double m = sys->particles().template get<dem::field::Mass>(i);
    return Vec3(0.0, 0.05 * 9.81 * m, 0.0);
  }
  double drag_rate(std::size_t) const { return rate; }
  Vec3 drag_velocity(std::size_t i) const {
    const double y = sys->particles().template get<dem::field::Position>(i)[1];
    return Vec3(U * std::min(1.0, std::max(0.0, y / H)), 0.0, 0.0);
  }
  void add_drag_impulse(std::size_t, const Vec3&) {}
};

struct RunDigest {
  std::uint64_t state;
  std::size_t grains, removed;
  long long rebuilds;
  std::size_t contacts;
};

template <class Rolling>
RunDigest run_draining_bed(int threads) {
  using Scene = dem::System<dem::contact::HertzMindlin, Rolling>;
  const int previous_threads = lesdem::max_threads();
  lesdem::set_threads(threads);
  dem::SystemConfig cfg;
  cfg.domain.lo = Vec3(0.0, 0.0, 0.0);
  cfg.domain.hi = Vec3(8e-3, 8e-3, 3e-3);
  cfg.domain.periodic = {false, false, true};
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.walls.push_back({Vec3(0.0, 0.0, 0.0), Vec3::UnitX(), Vec3::Zero()});  // inlet wall
  cfg.outflow = {true, 0, 4.8e-3};
  cfg.gravity = Vec3(0.0, -9.81 * (1.0 - 1000.0 / 2500.0), 0.0);
  cfg.resort_interval = 150;
  cfg.parallel_threshold = 0;  // the threaded paths even for this small bed
  dem::contact::HertzMindlin law;
  law.wall_friction = 0.6;
  Rolling rolling{};
  if constexpr (Rolling::enabled) rolling.coefficient = 0.05;
  Scene sys(law, cfg, rolling);

  // A loose jittered lattice of polydisperse grains over the first 4.4 mm, moving downstream.
  dem::insertion::Random rng(7);
  const double a = 0.5e-3;
  for (int ix = 0; ix < 9; ++ix)
    for (int iy = 0; iy < 6; ++iy)
      for (int iz = 0; iz < 5; ++iz) {
        const Vec3 x(0.4e-3 + a * ix + rng.uniform(-2e-5, 2e-5), 0.3e-3 + a * iy + rng.uniform(-2e-5, 2e-5),
                     0.3e-3 + a * iz + rng.uniform(-2e-5, 2e-5));
        const Vec3 v(rng.uniform(0.0, 0.05), rng.uniform(-0.05, 0.0), rng.uniform(-0.02, 0.02));
        const Vec3 w(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50));
        sys.add_grain(x, rng.uniform(0.2e-3, 0.25e-3), 2500.0, v, w);
      }
  ShearFlow<Scene> flow{&sys, 1.0, 3e-3, 60.0};
  const double dt = 0.5 * sys.stable_dt();
  for (int s = 0; s < 3000; ++s) sys.step(dt, flow);

  Digest d;
  const auto& p = sys.particles();
  const std::size_t n = p.size();
  d.values(p.template data<dem::field::Position>(), 3 * n);
  d.values(p.template data<dem::field::Velocity>(), 3 * n);
  d.values(p.template data<dem::field::Force>(), 3 * n);
  d.values(p.template data<dem::field::Omega>(), 3 * n);
  d.values(p.template data<dem::field::Torque>(), 3 * n);
  d.values(p.template data<dem::field::GlobalId>(), n);
  d.values(sys.outflow().ids.data(), sys.outflow().ids.size());
  HistoryDigest hw{&d};
  sys.save(hw);
  lesdem::set_threads(previous_threads);
  return {d.h, n, sys.outflow().size(), sys.rebuild_count(), sys.contact_count()};
}

}  // namespace

TEST_CASE("A draining, rolling bed ends in the stored state, bit for bit", "[dem][checksum]") {
  // Stored from the run before System was split along its seams (see the file comment). The
  // rolling digests were stored anew when the rolling torque's cap became one division
  // (the same formula, rounded differently).
  struct Expected {
    bool rolling;
    int threads;
    std::uint64_t state;
  };
  const Expected expected[] = {{false, 1, 0x8748d97b714cf10bull}, {false, 2, 0xefb4a71f0c7682f0ull},
                                {true, 1, 0xfccba4cd738fbc2dull}, {true, 2, 0xfccba4cd738fbc2dull}};
  for (const auto& e : expected) {
    const RunDigest r = e.rolling ? run_draining_bed<dem::rolling::ConstantTorque>(e.threads)
                                  : run_draining_bed<dem::rolling::None>(e.threads);
    char hex[32];
    std::snprintf(hex, sizeof hex, "0x%016llxull", static_cast<unsigned long long>(r.state));
    INFO((e.rolling ? "rolling, " : "no rolling, ") << e.threads << " thread(s): digest " << hex << ", " << r.grains << " grains left, " << r.removed
                   << " removed, " << r.rebuilds << " rebuilds, " << r.contacts << " contacts");
    // The run must exercise what the digest pins: removals, rebuilds and contacts.
    CHECK(r.removed > 0);
    CHECK(r.rebuilds > 5);
    CHECK(r.contacts > 50);
    CHECK(r.state == e.state);
  }
}
