// SPDX-License-Identifier: MIT
// The strict Coulomb limit (CoulombLimit::total) against rigid-body Coulomb mechanics: a
// spinning sphere landing on a plane while sliding (the rebound's tangential velocity and
// spin follow from the normal impulse alone); and the default (LIGGGHTS') limit, which lets
// spring + damping exceed mu |F_n| at a contact's first steps. The block on an incline at the
// friction angle, for both limits, is in test_contact.cpp (its incline helper).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "lesdem/dem.hpp"
#include "common/glass_bead.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;
using dem::contact::CoulombLimit;

namespace {
using lesdem::test::kDensity;
using lesdem::test::kRadius;

struct Landing {
  double vx = 0, vy = 0, wz = 0;  // after the rebound
  double max_ratio = 0;           // max |F_t| / (mu |F_n|) over the contact
};

// A sphere arriving at the floor with (vx0, -vn) and spin wz0 about z, gravity off.
Landing land(CoulombLimit limit, double mu, double vx0, double vn, double wz0) {
  dem::contact::HertzMindlin law;
  law.friction = mu, law.restitution = 0.5, law.coulomb_limit = limit;
  dem::SystemConfig cfg;
  cfg.gravity = Vec3::Zero();
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  dem::System<dem::contact::HertzMindlin> s(law, cfg);
  const double dt = 2e-7;
  s.add_grain(Vec3(0, kRadius + 0.5 * vn * dt, 0), kRadius, kDensity, Vec3(vx0, -vn, 0));
  s.particles().get<dem::field::Omega>(0) = Vec3(0, 0, wz0);
  Landing r;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    s.step(dt);
    const auto& p = s.particles();
    const bool touching = p.get<dem::field::Position>(0).y() < kRadius;
    if (touching) {
      touched = true;
      const Vec3 f = p.get<dem::field::Force>(0);  // normal along y, tangential along x (and z)
      if (f.y() > 0) r.max_ratio = std::max(r.max_ratio, std::hypot(f.x(), f.z()) / (mu * f.y()));
    } else if (touched) {
      break;
    }
  }
  const auto& p = s.particles();
  r.vx = p.get<dem::field::Velocity>(0).x(), r.vy = p.get<dem::field::Velocity>(0).y();
  r.wz = p.get<dem::field::Omega>(0).z();
  return r;
}

}  // namespace

TEST_CASE("strict Coulomb: a spinning sphere landing while sliding rebounds as the rigid-body Coulomb solution",
          "[dem][contact][friction][coulomb]") {
  // Slip at the contact point u = vx + wz R = 0.55 m/s; an impact of normal impulse
  // J_n = m (1 + e) vn changes it by at most 3.5 mu J_n / m = 0.16 m/s: it slides throughout,
  // so J_t = mu J_n exactly: vx1 = vx0 - mu J_n / m, wz1 = wz0 - (5 / 2) mu J_n / (m R).
  const double mu = 0.3, vx0 = 0.5, vn = 0.1, wz0 = 200.0;
  const Landing r = land(CoulombLimit::total, mu, vx0, vn, wz0);
  const double jn = r.vy + vn;  // J_n / m, from the realised rebound
  REQUIRE(r.vy > 0.3 * vn);     // it rebounded (e = 0.5)
  INFO("vx1 " << r.vx << " wz1 " << r.wz << " J_n/m " << jn << " max |F_t|/(mu F_n) " << r.max_ratio);
  CHECK(r.vx == Approx(vx0 - mu * jn).epsilon(1e-3));
  // The torque's arm is the distance to the contact point, R less the overlap (a few per
  // cent of R at the impact's peak): the spin changes ~1 % less than the rigid sphere's.
  CHECK(r.wz == Approx(wz0 - 2.5 * mu * jn / kRadius).epsilon(0.02));
  CHECK(r.wz > wz0 - 2.5 * mu * jn / kRadius);
  CHECK(r.max_ratio <= 1.0 + 1e-9);  // the total never exceeds mu |F_n|
  // The default limit adds the damping at the contact's first steps, where the spring is
  // still below mu F_n but gamma_t |v_t| is not: the total exceeds mu F_n there, and the
  // sphere loses more tangential speed than Coulomb allows.
  const Landing d = land(CoulombLimit::spring, mu, vx0, vn, wz0);
  INFO("default: vx1 " << d.vx << " max ratio " << d.max_ratio);
  CHECK(d.max_ratio > 1.5);
  CHECK(d.vx < r.vx);
}

TEST_CASE("a Coulomb limit outside the enum is refused by name", "[dem][contact][errors]") {
  dem::contact::HertzMindlin hm;
  hm.coulomb_limit = static_cast<CoulombLimit>(7);
  CHECK_THROWS_WITH(hm.validated(), Catch::Contains("dem.contact.coulomb_limit = 7") && Catch::Contains("total"));
  dem::contact::LinearSpringDashpot ls;
  ls.coulomb_limit = static_cast<CoulombLimit>(-1);
  CHECK_THROWS_WITH(ls.validated(), Catch::Contains("dem.contact.coulomb_limit = -1"));
}
