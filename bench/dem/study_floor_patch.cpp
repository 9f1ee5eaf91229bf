// SPDX-License-Identifier: MIT
// Study (docs/barchan-experiments.md, floor rolling resistance): a 12 x 12 hexagonal patch of the paper's grains
// (d = 0.5 mm, touching) resting on a smooth floor, pushed by a horizontal force F on each
// grain's centre (uniformly, or only on the upstream half, which then pushes the rest), for
// 0.1 s. Prints the patch's mean speed for the floor's rolling resistance mu_r (0.05 = the
// barchan preset's, or 0) and the grain-grain friction: whether the floor rolling threshold
// F > mu_r N, or the patch's own contacts, hold a packed floor layer at the wall shear of
// theta 0.040 (F = rho u*^2 (sqrt(3)/2) d^2 = 0.066 of the submerged weight).
// Usage: lesdem_study_floor_patch [F / (m g')] (default 0.066).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "lesdem/dem.hpp"

namespace {
namespace dem = lesdem::dem;
using lesdem::Vec3;

/// F on every grain's centre, or only on those upstream of x_mid.
struct Push {
  static constexpr bool has_force = true, has_drag = false, has_added_mass = false;
  double f = 0.0;
  const double* x = nullptr;
  double x_mid = 0.0;
  bool upstream_only = false;
  Vec3 force(std::size_t i) const { return Vec3(!upstream_only || x[3 * i] < x_mid ? f : 0.0, 0, 0); }
};

/// Mean x speed of the patch over 0.1 s of pushing, m/s.
double patch_speed(double floor_mu_r, double friction, double force_ratio, bool upstream_only) {
  const double r = 0.25e-3, rho = 2500.0, g = 9.81 * (1.0 - 1000.0 / rho);  // submerged weight
  dem::contact::HertzMindlin law;
  law.youngs_modulus = 5e6, law.poisson_ratio = 0.45, law.restitution = 0.1, law.friction = friction;
  dem::SystemConfig cfg;
  cfg.gravity = Vec3(0, -g, 0);
  cfg.walls.push_back(dem::PlaneWall::floor(0.0));
  cfg.domain.lo = Vec3(-0.05, 0, -0.05), cfg.domain.hi = Vec3(0.05, 0.01, 0.05);
  dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque> s(law, cfg, dem::rolling::ConstantTorque{0.05, floor_mu_r});
  const int n = 12;
  const double dx = 2.0 * r * 0.9999;  // touching
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) s.add_grain(Vec3(a * dx + (b % 2) * 0.5 * dx, r, b * dx * std::sqrt(3.0) / 2), r, rho);
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r, dt = 5e-6;
  for (int k = 0; k < 4000; ++k) s.step(dt);  // settle on the floor
  auto& p = s.particles();
  Push push{force_ratio * m * g, p.data<dem::field::Position>(), (n - 1) * dx / 2, upstream_only};
  double x0 = 0;
  for (std::size_t i = 0; i < s.size(); ++i) x0 += p.get<dem::field::Position>(i).x();
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    push.x = p.data<dem::field::Position>();  // storage may be re-sorted
    s.step(dt, push);
  }
  double x1 = 0;
  for (std::size_t i = 0; i < s.size(); ++i) x1 += p.get<dem::field::Position>(i).x();
  return (x1 - x0) / static_cast<double>(s.size()) / (steps * dt);
}
}  // namespace

int main(int argc, char** argv) {
  const double ratio = argc > 1 ? std::atof(argv[1]) : 0.066;
  std::printf("| push | floor mu_r | grain-grain mu | mean speed over 0.1 s (mm/s) |\n|---|---|---|---|\n");
  struct Case {
    bool upstream;
    double mu_r, mu;
  };
  for (const Case c : {Case{false, 0.05, 0.6}, Case{false, 0.0, 0.6}, Case{true, 0.0, 0.6}, Case{true, 0.0, 0.2}})
    std::printf("| %s, F = %.3f m g' | %.2f | %.1f | %.2f |\n", c.upstream ? "upstream half" : "uniform", ratio, c.mu_r, c.mu,
                1e3 * patch_speed(c.mu_r, c.mu, ratio, c.upstream));
}
