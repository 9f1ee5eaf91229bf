// SPDX-License-Identifier: MIT
// Accuracy vs cost of the contact laws: one head-on grain-grain impact (the paper's grains,
// 0.3 m/s) integrated with dt = f x (Rayleigh time for Hertz, contact duration for the
// linear law). Prints a markdown table and writes dem_accuracy.csv: errors of the realised
// restitution (e = 0.1, damped; exact mapping), of the elastic contact duration, maximum
// overlap and maximum force (e = 1), and the wall time per simulated second of a 40k-grain
// bed extrapolated from the measured cost per particle-step (given on the command line).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "lesdem/dem.hpp"
#include "lesdem/io/csv.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;

namespace {
constexpr double kR = 0.25e-3, kRho = 2500.0, kV = 0.3;
struct Result { double e, duration, overlap, force; };

template <class Law>
Result impact(const Law& law, double dt) {
  dem::SystemConfig cfg;
  cfg.gravity = Vec3::Zero();
  cfg.resort_interval = 0;
  cfg.allow_unsafe_dt = true;
  dem::System<Law> s(law, cfg);
  s.add_grain(Vec3(0, 0, 0), kR, kRho, Vec3(0.5 * kV, 0, 0));
  s.add_grain(Vec3(2 * kR + 1e-12, 0, 0), kR, kRho, Vec3(-0.5 * kV, 0, 0));
  Result r{0, 0, 0, 0};
  bool started = false;
  double prev = -1e-12, t_start = 0;
  for (long k = 0; k < 10000000; ++k) {
    s.step(dt);
    const auto& p = s.particles();
    const double ov = 2 * kR - (p.template get<dem::field::Position>(1) - p.template get<dem::field::Position>(0)).norm();
    if (ov > 0) {
      if (!started) t_start = s.time() - dt * ov / (ov - prev);  // linear interpolation of the touch
      started = true;
      r.overlap = std::max(r.overlap, ov);
      r.force = std::max(r.force, p.template get<dem::field::Force>(0).norm());
    } else if (started) {
      r.duration = s.time() - dt * ov / (ov - prev) - t_start;
      break;
    }
    prev = ov;
  }
  const auto& p = s.particles();
  r.e = (p.template get<dem::field::Velocity>(1).x() - p.template get<dem::field::Velocity>(0).x()) / kV;
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !(std::atof(argv[1]) > 0.0)) {
    std::fprintf(stderr, "usage: lesdem_study_dem_accuracy NS_PER_PARTICLE_STEP (measured: BM_dem_step/40000)\n");
    return 2;
  }
  const double ns_per_particle_step = std::atof(argv[1]);
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR, m_eff = 0.5 * m, r_eff = 0.5 * kR;
  lesdem::io::CsvTable csv({"law", "dt_fraction", "dt", "restitution_error", "duration_error", "overlap_error", "force_error", "wall_s_per_simulated_s_40k"});
  std::printf("| law | dt / t_crit | dt (s) | e = 0.1 error | duration error | overlap error | force error | wall s per simulated s (40k grains) |\n|---|---|---|---|---|---|---|---|\n");
  for (int law_id = 0; law_id < 2; ++law_id) {
    dem::contact::HertzMindlin hz;
    dem::contact::LinearSpringDashpot ls;
    ls.normal_stiffness = 300.0;  // similar contact duration to Hertz at 0.3 m/s
    const double e_eff = hz.validated().effective_youngs();
    const double t_crit = law_id == 0 ? dem::rayleigh_time(kR, kRho, hz.youngs_modulus, hz.poisson_ratio)
                                      : ls.critical_time({kR, kRho, kV});
    const double d_max = law_id == 0 ? dem::hertz_max_overlap(m_eff, r_eff, e_eff, kV) : kV * std::sqrt(m_eff / ls.normal_stiffness);
    const double t_c = law_id == 0 ? dem::hertz_contact_time(m_eff, r_eff, e_eff, kV) * 1.4716 * 2 * std::pow(15.0 / 16.0, 0.4) / 2.87
                                   : std::numbers::pi * std::sqrt(m_eff / ls.normal_stiffness);
    const double f_max = law_id == 0 ? 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(d_max, 1.5) : ls.normal_stiffness * d_max;
    for (double f : {0.01, 0.02, 0.05, 0.1, 0.16, 0.2, 0.3}) {
      const double dt = f * t_crit;
      Result damped, elastic;
      if (law_id == 0) {
        auto h = hz; h.restitution = 0.1; damped = impact(h, dt);
        h.restitution = 1.0; h.friction = 0.0; elastic = impact(h, dt);
      } else {
        auto l = ls; l.restitution = 0.1; damped = impact(l, dt);
        l.restitution = 1.0; l.friction = 0.0; elastic = impact(l, dt);
      }
      const double cost = ns_per_particle_step * 1e-9 * 40000.0 / dt;
      const double row[] = {static_cast<double>(law_id), f, dt, damped.e / 0.1 - 1, elastic.duration / t_c - 1, elastic.overlap / d_max - 1, elastic.force / f_max - 1, cost};
      csv.add_row(std::vector<double>(row, row + 8));
      std::printf("| %s | %.2f | %.2e | %+.2e | %+.2e | %+.2e | %+.2e | %.0f |\n", law_id == 0 ? "HertzMindlin" : "LinearSpringDashpot", f, dt,
                  row[3], row[4], row[5], row[6], cost);
    }
  }
  csv.write("dem_accuracy.csv");
  std::printf("\nCost column: %.1f ns per particle-step (BM_dem_step/40000 on the settled Hertz-Mindlin bed, "
              "1 thread, measured in this run) x 40,000 grains / dt; the linear law is charged the same cost per "
              "particle-step. Errors: one head-on impact at 0.3 m/s against the analytic Hertz (or linear) solution.\n",
              ns_per_particle_step);
  return 0;
}
