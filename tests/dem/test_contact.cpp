// SPDX-License-Identifier: MIT
// Contact physics of the DEM engine against analytic results: Hertz impact (duration,
// maximum overlap and force), realised restitution, Coulomb sliding on an incline, sliding
// to rolling at 5/7 v0, rolling resistance (deceleration 5/7 mu_r g), energy conservation, and
// the particle store's invariants.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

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
double grain_mass(double r = kRadius) { return kDensity * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Integral int_0^1 dx / sqrt(1 - x^(5/2)) by the substitution x = 1 - s^2 (smooth integrand).
double hertz_duration_integral() {
  const int n = 200000;
  double s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n, x = 1.0 - u * u;
    s += 2.0 * u / std::sqrt(1.0 - std::pow(x, 2.5));
  }
  return s / n;
}

struct ImpactResult {
  double duration = 0, max_overlap = 0, max_force = 0, restitution = 0;
};

/// Head-on impact at relative speed v of two grains (wall = false) or a grain on a floor.
template <class Law>
ImpactResult impact(const Law& law, double v, bool wall, double dt_fraction_of_th) {
  dem::SystemConfig cfg;
  cfg.gravity = Vec3::Zero();
  cfg.resort_interval = 0;
  if (wall) cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<Law> s(law, cfg);
  const Law lv = law.validated();
  const double m = grain_mass();
  const double m_eff = wall ? m : 0.5 * m, r_eff = wall ? kRadius : 0.5 * kRadius;
  double th;
  if constexpr (requires { lv.effective_youngs(wall); })
    th = dem::hertz_contact_time(m_eff, r_eff, lv.effective_youngs(wall), v);
  else
    th = std::numbers::pi * std::sqrt(m_eff / lv.normal_stiffness);
  const double dt = dt_fraction_of_th * th;
  if (wall) {
    s.add_grain(Vec3(0, kRadius + 0.5 * v * dt, 0), kRadius, kDensity, Vec3(0, -v, 0));
  } else {
    s.add_grain(Vec3(0, 0, 0), kRadius, kDensity, Vec3(0.5 * v, 0, 0));
    s.add_grain(Vec3(2 * kRadius + v * dt, 0, 0), kRadius, kDensity, Vec3(-0.5 * v, 0, 0));
  }
  ImpactResult r;
  int in_contact = 0;
  bool started = false;
  for (int k = 0; k < 100000; ++k) {
    s.step(dt);
    auto& p = s.particles();
    const double overlap = wall ? kRadius - p.template get<Position>(0).y()
                                : 2 * kRadius - (p.template get<Position>(1) - p.template get<Position>(0)).norm();
    if (overlap > 0) {
      started = true;
      ++in_contact;
      r.max_overlap = std::max(r.max_overlap, overlap);
      r.max_force = std::max(r.max_force, p.template get<dem::field::Force>(0).norm());
    } else if (started) {
      break;
    }
  }
  r.duration = in_contact * dt;
  const auto& p = s.particles();
  r.restitution = wall ? p.template get<Velocity>(0).y() / v
                       : (p.template get<Velocity>(1).x() - p.template get<Velocity>(0).x()) / v;
  return r;
}
}  // namespace

TEST_CASE("Particles: SoA access by tag, growth, removal keeps global ids", "[dem][particles]") {
  dem::Particles<Position, Velocity, dem::field::Radius, GlobalId> p;
  static_assert(decltype(p)::has<Velocity> && !decltype(p)::has<dem::field::Omega>);
  for (int i = 0; i < 5; ++i) {
    const auto k = p.add();
    p.get<Position>(k) = Vec3(i, 2.0 * i, 0);
    p.get<dem::field::Radius>(k) = 0.1 * (i + 1);
  }
  REQUIRE(p.size() == 5);
  CHECK(p.get<Position>(3).y() == 6.0);
  CHECK(p.get<GlobalId>(4) == 4u);
  const std::vector<std::size_t> keep{4, 0, 2};  // remove 1 and 3, reorder the rest
  p.permute(keep);
  REQUIRE(p.size() == 3);
  CHECK(p.get<GlobalId>(0) == 4u);
  CHECK(p.get<Position>(0).x() == 4.0);
  CHECK(p.get<dem::field::Radius>(2) == Approx(0.3));
  CHECK(p.find(2) == 2);
  CHECK(p.find(3) == p.size());
  CHECK(p.add() == 3);
  CHECK(p.get<GlobalId>(3) == 5u);  // ids are never reused
  CHECK_THROWS_AS(p.permute(std::vector<std::size_t>{7}), lesdem::Error);
}

TEST_CASE("Angular velocity and torque exist only when the scene rotates", "[dem][particles]") {
  using Rotating = dem::System<dem::contact::HertzMindlin>;
  using Sliding = dem::System<dem::contact::HertzMindlin, dem::rolling::None, dem::rotation::None>;
  static_assert(Rotating::particles_type::has<dem::field::Omega> && Rotating::particles_type::has<dem::field::Torque>);
  static_assert(!Sliding::particles_type::has<dem::field::Omega> && !Sliding::particles_type::has<dem::field::Torque> &&
                !Sliding::particles_type::has<dem::field::Inertia>);
  static_assert(!dem::System<dem::contact::HertzFrictionless>::has_history);
  static_assert(dem::System<dem::contact::HertzMindlin>::has_history);
  static_assert(std::is_empty_v<dem::NoExternal> && std::is_empty_v<dem::rolling::None>);
  // An empty history type costs no storage.
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<dem::contact::HertzFrictionless> s({}, cfg);
  for (int i = 0; i < 10; ++i) s.add_grain(Vec3(0.4e-3 * i, kRadius * 0.99, 0), kRadius, kDensity);
  s.step(1e-6);
  CHECK(s.history_bytes() == 0);
  dem::System<dem::contact::HertzMindlin> h({}, cfg);
  for (int i = 0; i < 10; ++i) h.add_grain(Vec3(0.4e-3 * i, kRadius * 0.99, 0), kRadius, kDensity);
  h.step(1e-6);
  CHECK(h.history_bytes() > 0);
}

TEST_CASE("Elastic Hertz impact: duration, max overlap and max force within 1%", "[dem][contact][hertz]") {
  const double c_int = hertz_duration_integral();  // 1.4716...
  CHECK(c_int == Approx(1.4716).epsilon(1e-3));
  dem::contact::HertzFrictionless law;
  law.restitution = 1.0;
  const double v = 0.5;
  for (bool wall : {false, true}) {
    const auto lv = law.validated();
    const double m = grain_mass(), m_eff = wall ? m : 0.5 * m, r_eff = wall ? kRadius : 0.5 * kRadius;
    const double e_eff = lv.effective_youngs(wall);
    // Analytic (Hertz): d_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5), t = 2 (d_max / v) int, F_max = 4/3 E* sqrt(R*) d_max^1.5
    const double d_max = std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
    const double t_c = 2.0 * d_max / v * c_int;
    const double f_max = 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(d_max, 1.5);
    CHECK(dem::hertz_contact_time(m_eff, r_eff, e_eff, v) == Approx(t_c).epsilon(2e-3));
    const auto r = impact(law, v, wall, 1.0 / 2000.0);
    INFO("wall = " << wall << " duration " << r.duration << " vs " << t_c << ", overlap " << r.max_overlap << " vs " << d_max);
    CHECK(std::abs(r.duration / t_c - 1) < 0.01);
    CHECK(std::abs(r.max_overlap / d_max - 1) < 0.01);
    CHECK(std::abs(r.max_force / f_max - 1) < 0.01);
    CHECK(std::abs(r.restitution - 1.0) < 1e-3);
  }
}

TEST_CASE("Realised restitution equals the set value (exact mapping, no attraction)", "[dem][contact][restitution]") {
  for (double e : {0.1, 0.5, 0.9}) {
    for (bool wall : {false, true}) {
      dem::contact::HertzMindlin hm;
      hm.restitution = e;
      const auto rh = impact(hm, 0.3, wall, 1.0 / 1000.0);
      INFO("Hertz e = " << e << " wall = " << wall << " realised " << rh.restitution);
      CHECK(std::abs(rh.restitution / e - 1) < 0.02);
      dem::contact::LinearSpringDashpot ls;
      ls.restitution = e;
      ls.normal_stiffness = 500.0;
      const auto rl = impact(ls, 0.3, wall, 1.0 / 1000.0);
      INFO("linear e = " << e << " realised " << rl.restitution);
      CHECK(std::abs(rl.restitution / e - 1) < 0.02);
    }
  }
  // Velocity independence of the Hertz mapping.
  dem::contact::HertzMindlin hm;
  hm.restitution = 0.5;
  CHECK(impact(hm, 0.05, false, 1e-3).restitution == Approx(impact(hm, 1.0, false, 1e-3).restitution).epsilon(5e-3));
}

TEST_CASE("LIGGGHTS restitution mapping: attraction allowed, realised e as the ODE predicts", "[dem][contact][restitution]") {
  for (double e : {0.1, 0.5, 0.9}) {
    dem::contact::HertzMindlin hm;
    hm.restitution = e;
    hm.restitution_model = dem::RestitutionModel::liggghts;
    const double beta = dem::detail::restitution_beta(e);
    const double predicted = dem::detail::realised_restitution(-std::sqrt(5.0) * beta, true, true);
    const auto r = impact(hm, 0.3, false, 1.0 / 1000.0);
    INFO("e = " << e << " LIGGGHTS-mode realised " << r.restitution << " ODE " << predicted);
    CHECK(r.restitution == Approx(predicted).epsilon(0.01));
    // The linear law with attraction allowed realises e exactly (analytic mapping).
    dem::contact::LinearSpringDashpot ls;
    ls.restitution = e;
    ls.restitution_model = dem::RestitutionModel::liggghts;
    CHECK(impact(ls, 0.3, false, 1.0 / 2000.0).restitution == Approx(e).epsilon(0.01));
  }
}

// One non-rotating grain on a floor tilted by `angle_deg` (gravity in the incline's frame):
// after 0.04 s to settle the normal oscillation, its mean acceleration down the slope over
// 0.02 s and its final speed. Only the wall contact acts, so the Coulomb limit is the law's
// grain-wall one.
struct InclineRun { double a = 0, v = 0; };
template <class Law>
InclineRun slide_on_incline(Law law, double angle_deg, double g) {
  using Block = dem::System<Law, dem::rolling::None, dem::rotation::None>;
  const double th = angle_deg * std::numbers::pi / 180.0;
  law.restitution = 0.3;
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.gravity = Vec3(g * std::sin(th), -g * std::cos(th), 0.0);
  Block s(law, cfg);
  s.add_grain(Vec3(0, kRadius * 0.999, 0), kRadius, kDensity);
  const double dt = 2e-6;
  for (int k = 0; k < 20000; ++k) s.step(dt);
  const double v0 = s.particles().template get<Velocity>(0).x();
  for (int k = 0; k < 10000; ++k) s.step(dt);
  const double v = s.particles().template get<Velocity>(0).x();
  return {(v - v0) / (10000 * dt), v};
}

TEST_CASE("Coulomb sliding of a block on an incline below and above the friction angle, for both Coulomb limits",
          "[dem][contact][friction][coulomb]") {
  const double mu = 0.5, g = 9.81;  // friction angle atan(0.5) = 26.57 deg
  for (const auto limit : {dem::contact::CoulombLimit::spring, dem::contact::CoulombLimit::total})
    for (double angle_deg : {20.0, 26.0, 27.5, 35.0}) {
      const double th = angle_deg * std::numbers::pi / 180.0;
      dem::contact::HertzMindlin law;
      law.friction = mu;
      law.coulomb_limit = limit;
      const InclineRun r = slide_on_incline(law, angle_deg, g);
      const double expected = std::max(0.0, g * (std::sin(th) - mu * std::cos(th)));
      INFO("limit " << static_cast<int>(limit) << " angle " << angle_deg << " a = " << r.a << " expected " << expected);
      if (expected == 0.0) {
        CHECK(std::abs(r.a) < 1e-3 * g);
        CHECK(std::abs(r.v) < 1e-4);
      } else {
        CHECK(r.a == Approx(expected).epsilon(0.01));
      }
    }
}

TEMPLATE_TEST_CASE("wall_friction sets the grain-wall Coulomb limit apart from the grain-grain one", "[dem][contact][friction]",
                   dem::contact::HertzMindlin, dem::contact::LinearSpringDashpot) {
  // The grain touches only the wall: its sliding follows wall_friction, not friction (a
  // glass bead on an acrylic floor, say).
  const double g = 9.81;
  struct Case { double angle_deg, grain_mu, wall_mu; };
  for (const Case c : {Case{20.0, 0.9, 0.2}, Case{35.0, 0.1, 0.9}}) {
    const double th = c.angle_deg * std::numbers::pi / 180.0;
    TestType law;
    law.friction = c.grain_mu;
    law.wall_friction = c.wall_mu;
    const InclineRun r = slide_on_incline(law, c.angle_deg, g);
    const double expected = std::max(0.0, g * (std::sin(th) - c.wall_mu * std::cos(th)));
    INFO("angle " << c.angle_deg << " a = " << r.a << " expected " << expected);
    if (expected == 0.0) CHECK(std::abs(r.v) < 1e-4);
    else CHECK(r.a == Approx(expected).epsilon(0.01));
  }
  // "< 0 = friction" is the only sentinel: a NaN is refused, naming the parameter.
  TestType bad;
  bad.wall_friction = std::nan("");
  CHECK_THROWS_WITH(bad.validated(), Catch::Contains("wall_friction"));
}

TEST_CASE("set_law between steps: a block held by the floor's friction slides once it is lowered", "[dem][contact][friction]") {
  // 20 deg incline: wall mu 0.5 holds the block (tan 20 deg = 0.36), then mu 0.2 lets it
  // accelerate at g (sin - 0.2 cos); the stable step follows a stiffer law.
  using Block = dem::System<dem::contact::HertzMindlin, dem::rolling::None, dem::rotation::None>;
  const double g = 9.81, th = 20.0 * std::numbers::pi / 180.0, dt = 2e-6;
  dem::contact::HertzMindlin law;
  law.restitution = 0.3, law.wall_friction = 0.5;
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.gravity = Vec3(g * std::sin(th), -g * std::cos(th), 0.0);
  Block s(law, cfg);
  s.add_grain(Vec3(0, kRadius * 0.999, 0), kRadius, kDensity);
  for (int k = 0; k < 20000; ++k) s.step(dt);
  CHECK(std::abs(s.particles().get<Velocity>(0).x()) < 1e-4);
  const double dt_soft = s.stable_dt();
  law.wall_friction = 0.2;
  s.set_law(law);
  CHECK(s.law().wall_friction == 0.2);
  for (int k = 0; k < 10000; ++k) s.step(dt);  // the held tangential spring is capped anew
  const double v0 = s.particles().get<Velocity>(0).x();
  for (int k = 0; k < 10000; ++k) s.step(dt);
  const double a = (s.particles().get<Velocity>(0).x() - v0) / (10000 * dt);
  CHECK(a == Approx(g * (std::sin(th) - 0.2 * std::cos(th))).epsilon(0.01));
  law.youngs_modulus *= 100.0;
  s.set_law(law);
  CHECK(s.stable_dt() < dt_soft);
  law.wall_friction = std::nan("");
  CHECK_THROWS_WITH(s.set_law(law), Catch::Contains("wall_friction"));
  CHECK(s.law().wall_friction == 0.2);  // a refused law leaves the old one
}

TEST_CASE("A sliding sphere starts rolling without slip at 5/7 of its speed", "[dem][contact][friction]") {
  dem::contact::HertzMindlin law;
  law.friction = 0.3;
  law.restitution = 0.3;
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<dem::contact::HertzMindlin> s(law, cfg);
  s.add_grain(Vec3(0, kRadius, 0), kRadius, kDensity);
  const double dt = 2e-6;
  for (int k = 0; k < 5000; ++k) s.step(dt);  // rest on the floor
  const double v0 = 0.1;
  s.particles().get<Velocity>(0) = Vec3(v0, 0, 0);
  for (int k = 0; k < 20000; ++k) s.step(dt);  // slip ends after 2 v0 / (7 mu g) = 9.7 ms
  const auto& p = s.particles();
  const double v = p.get<Velocity>(0).x(), w = p.get<dem::field::Omega>(0).z();
  INFO("v = " << v << " (5/7 v0 = " << 5.0 / 7.0 * v0 << "), R w = " << -w * kRadius);
  CHECK(v == Approx(5.0 / 7.0 * v0).epsilon(0.01));
  CHECK(-w * kRadius == Approx(v).epsilon(0.01));  // no slip: v = -w R
}

TEST_CASE("Constant rolling resistance decelerates a rolling sphere at 5/7 mu_r g, per contact kind", "[dem][contact][rolling]") {
  // Rolling without slip under a resisting torque mu_r R m g: m a = -f, I a / R = f R - mu_r R m g,
  // so a = mu_r g / (1 + I / (m R^2)) = 5/7 mu_r g until the sphere stops, then it stays at rest
  // (the torque is capped so it never reverses the rotation). The floor is a wall contact, so
  // wall_coefficient, when set, replaces the grain-grain coefficient.
  struct Case {
    double coefficient, wall_coefficient, expected_mu_r;
  };
  const auto c = GENERATE(Case{0.1, -1.0, 0.1}, Case{0.1, 0.02, 0.02}, Case{0.0, 0.1, 0.1});
  dem::contact::HertzMindlin law;
  law.friction = 0.6;  // > 5/7 mu_r: no slip
  law.restitution = 0.3;
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque> s(law, cfg, dem::rolling::ConstantTorque{c.coefficient, c.wall_coefficient});
  s.add_grain(Vec3(0, kRadius, 0), kRadius, kDensity);
  const double dt = 2e-6, g = 9.81, v0 = 0.05;
  for (int k = 0; k < 5000; ++k) s.step(dt);  // rest on the floor
  auto& p = s.particles();
  p.get<Velocity>(0) = Vec3(v0, 0, 0);
  p.get<dem::field::Omega>(0) = Vec3(0, 0, -v0 / kRadius);  // rolling without slip
  const double t1 = 0.04;
  for (int k = 0; k < static_cast<int>(t1 / dt); ++k) s.step(dt);
  const double a = 5.0 / 7.0 * c.expected_mu_r * g, v_expected = std::max(0.0, v0 - a * t1);
  INFO("mu_r " << c.coefficient << ", wall " << c.wall_coefficient << ": v(40 ms) = " << p.get<Velocity>(0).x() << ", expected " << v_expected);
  CHECK(p.get<Velocity>(0).x() == Approx(v_expected).epsilon(0.02).margin(1e-4));
  CHECK(-p.get<dem::field::Omega>(0).z() * kRadius == Approx(p.get<Velocity>(0).x()).epsilon(0.02).margin(1e-4));
  const double t_stop = v0 / a;
  for (int k = 0; k < static_cast<int>((1.3 * t_stop - t1) / dt); ++k) s.step(dt);  // past the stop
  CHECK(std::abs(p.get<Velocity>(0).x()) < 1e-4);
  CHECK(std::abs(p.get<dem::field::Omega>(0).z() * kRadius) < 1e-4);
}

namespace {
/// A horizontal force on every grain's centre (a stand-in for the flow's drag).
struct HorizontalPush {
  static constexpr bool has_force = true, has_drag = false, has_added_mass = false;
  double f = 0.0;  ///< N
  Vec3 force(std::size_t) const { return Vec3(f, 0, 0); }
};
}  // namespace

TEST_CASE("A grain on the floor pushed at its centre rolls only above mu_r of its weight", "[dem][contact][rolling]") {
  // Torque balance about the contact point: F R > mu_r R N starts rolling; then
  // a = (F - mu_r N) / (m + I / R^2) = (F - mu_r N) / (1.4 m). Below the threshold the
  // grain stays put. This sets how strong a flow must be to roll a grain off a smooth floor.
  const double mu_r = 0.05, g = 9.81;
  const double ratio = GENERATE(0.8, 1.5, 3.0);  // F / (mu_r m g)
  dem::contact::HertzMindlin law;
  law.restitution = 0.3;
  dem::SystemConfig cfg;
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque> s(law, cfg, dem::rolling::ConstantTorque{0.5, mu_r});
  s.add_grain(Vec3(0, kRadius, 0), kRadius, kDensity);
  const double dt = 2e-6, m = grain_mass();
  dem::NoExternal none;
  for (int k = 0; k < 5000; ++k) s.step(dt, none);  // rest on the floor
  HorizontalPush push{ratio * mu_r * m * g};
  const double t = 0.02;
  for (int k = 0; k < static_cast<int>(t / dt); ++k) s.step(dt, push);
  const double a = std::max(0.0, (push.f - mu_r * m * g) / (1.4 * m));
  INFO("F / (mu_r m g) = " << ratio << ": v = " << s.particles().get<Velocity>(0).x() << ", expected " << a * t);
  CHECK(s.particles().get<Velocity>(0).x() == Approx(a * t).epsilon(0.02).margin(1e-5));
}

TEST_CASE("Rolling resistance refuses a negative or NaN coefficient by name", "[dem][contact][rolling][errors]") {
  CHECK_THROWS_WITH(dem::rolling::ConstantTorque{-0.1}.validated(), Catch::Contains("dem.rolling.coefficient"));
  CHECK_THROWS_WITH((dem::rolling::ConstantTorque{0.1, std::nan("")}.validated()), Catch::Contains("dem.rolling.wall_coefficient"));
  CHECK_THROWS_WITH((dem::rolling::ConstantTorque{0.1, std::numeric_limits<double>::infinity()}.validated()), Catch::Contains("dem.rolling.wall_coefficient"));
  CHECK_NOTHROW((dem::rolling::ConstantTorque{0.1, -1.0}.validated()));  // < 0: same as coefficient
}

TEST_CASE("Energy is conserved with e = 1 and no friction", "[dem][contact][energy]") {
  dem::contact::HertzFrictionless law;
  law.restitution = 1.0;
  dem::SystemConfig cfg;
  cfg.gravity = Vec3::Zero();
  cfg.domain.hi = Vec3(4e-3, 4e-3, 4e-3);
  cfg.domain.periodic = {true, true, true};
  cfg.resort_interval = 200;
  dem::System<dem::contact::HertzFrictionless> s(law, cfg);
  const auto grains = dem::insertion::random_fill(dem::insertion::Box{Vec3::Zero(), Vec3(4e-3, 4e-3, 4e-3)}, 120,
                                                  dem::insertion::Diameters{0.4e-3, 0.6e-3}, 7);
  REQUIRE(grains.size() == 120);
  dem::insertion::Random rng(3);
  for (const auto& g : grains)
    s.add_grain(g.centre, g.radius, kDensity, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 0.2);
  const double e0 = s.kinetic_energy();
  const double dt = 0.02 * s.stable_dt();
  long long contacts = 0;
  for (int k = 0; k < 20000; ++k) {
    s.step(dt);
    contacts += static_cast<long long>(s.contact_count());
  }
  CHECK(contacts > 1000);  // many collisions happened
  CHECK(s.rebuild_count() > 5);
  // Elastic energy stored in the overlaps at the end (brute force, minimum image):
  // U = 8/15 E* sqrt(R*) delta^(5/2) per pair.
  const auto& p = s.particles();
  const double e_eff = law.validated().effective_youngs();
  double u = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      Vec3 d = p.get<Position>(i) - p.get<Position>(j);
      for (int a = 0; a < 3; ++a) d[a] -= 4e-3 * std::round(d[a] / 4e-3);
      const double ri = p.get<dem::field::Radius>(i), rj = p.get<dem::field::Radius>(j);
      const double delta = ri + rj - d.norm();
      if (delta > 0) u += 8.0 / 15.0 * e_eff * std::sqrt(ri * rj / (ri + rj)) * std::pow(delta, 2.5);
    }
  const double err = (s.kinetic_energy() + u) / e0 - 1;
  INFO("relative energy error " << err << " (elastic part " << u / e0 << ")");
  CHECK(std::abs(err) < 1e-3);
}

TEST_CASE("Bad input gives a clear lesdem::Error", "[dem][errors]") {
  dem::contact::HertzMindlin law;
  dem::System<dem::contact::HertzMindlin> s(law);
  CHECK_THROWS_AS(s.add_grain(Vec3::Zero(), 0.0, kDensity), lesdem::Error);
  CHECK_THROWS_AS(s.add_grain(Vec3::Zero(), -1e-3, kDensity), lesdem::Error);
  CHECK_THROWS_AS(s.add_grain(Vec3::Zero(), 1e-3, 0.0), lesdem::Error);
  for (double e : {0.0, -0.1, 1.1}) {
    auto bad = law;
    bad.restitution = e;
    CHECK_THROWS_AS(bad.validated(), lesdem::Error);
  }
  auto bad = law;
  bad.youngs_modulus = -5e6;
  CHECK_THROWS_AS(dem::System<dem::contact::HertzMindlin>(bad), lesdem::Error);
  bad = law;
  bad.poisson_ratio = 0.7;
  CHECK_THROWS_AS(bad.validated(), lesdem::Error);
  dem::contact::LinearSpringDashpot ls;
  ls.normal_stiffness = 0;
  CHECK_THROWS_AS(ls.validated(), lesdem::Error);
  // a RestitutionModel outside the enum is refused by every law that reads it
  bad = law;
  bad.restitution_model = static_cast<dem::RestitutionModel>(7);
  CHECK_THROWS_WITH(bad.validated(), Catch::Contains("dem.contact.restitution_model = 7") && Catch::Contains("liggghts"));
  CHECK_THROWS_AS(dem::System<dem::contact::HertzMindlin>(bad), lesdem::Error);
  dem::contact::HertzFrictionless hf;
  hf.restitution_model = static_cast<dem::RestitutionModel>(-1);
  CHECK_THROWS_WITH(hf.validated(), Catch::Contains("restitution_model = -1"));
  dem::contact::LinearSpringDashpot ls2;
  ls2.restitution_model = static_cast<dem::RestitutionModel>(2);
  CHECK_THROWS_WITH(ls2.validated(), Catch::Contains("restitution_model = 2"));
  // a wall whose point or velocity is NaN or infinite is refused (only the normal was checked)
  const double nan = std::nan(""), inf = HUGE_VAL;
  for (const Vec3& p : {Vec3(0, nan, 0), Vec3(inf, 0, 0), Vec3(0, 0, -inf)}) {
    CHECK_THROWS_WITH((dem::PlaneWall{p, Vec3::UnitY(), Vec3::Zero()}.validated()), Catch::Contains("dem.wall.point"));
    dem::SystemConfig wc;
    wc.walls = {dem::PlaneWall{p, Vec3::UnitY(), Vec3::Zero()}};
    CHECK_THROWS_WITH(dem::System<dem::contact::HertzMindlin>(law, wc), Catch::Contains("dem.wall.point"));
  }
  CHECK_THROWS_WITH((dem::PlaneWall{Vec3::Zero(), Vec3::UnitY(), Vec3(nan, 0, 0)}.validated()),
                    Catch::Contains("dem.wall.velocity") && Catch::Contains("finite"));
  CHECK_NOTHROW(dem::PlaneWall::floor(0.0).validated());
  // Unsafe dt: the paper's dt = 5e-6 s is 0.16 Rayleigh times and passes; a Rayleigh time does not.
  s.add_grain(Vec3::Zero(), kRadius, kDensity);
  const double tr = dem::rayleigh_time(kRadius, kDensity, 5e6, 0.45);
  CHECK(tr == Approx(3.1e-5).epsilon(0.02));  // DESIGN.md §5
  CHECK_NOTHROW(s.step(5e-6));
  try {
    s.step(tr);
    FAIL("unsafe dt accepted");
  } catch (const lesdem::Error& err) {
    CHECK(err.parameter() == "dem.dt");
    CHECK(std::string(err.what()).find("allow_unsafe_dt") != std::string::npos);
  }
  dem::SystemConfig cfg;
  cfg.allow_unsafe_dt = true;
  dem::System<dem::contact::HertzMindlin> u(law, cfg);
  u.add_grain(Vec3::Zero(), kRadius, kDensity);
  CHECK_NOTHROW(u.step(tr));
  cfg = {};
  cfg.outflow = {true, 0, 1.0};
  cfg.domain.periodic = {true, false, true};
  CHECK_THROWS_AS(dem::System<dem::contact::HertzMindlin>(law, cfg), lesdem::Error);
  cfg = {};
  cfg.dt_safety = 0.0;
  CHECK_THROWS_AS(dem::System<dem::contact::HertzMindlin>(law, cfg), lesdem::Error);
}
