// SPDX-License-Identifier: MIT
// Accuracy vs cost of the fluid knobs on the Re_tau = 180 channel (lesdem-channel's mkm180
// case: 2 pi d x 2 d x pi d, dy1+ = 0.9, held MKM bulk velocity, CFL 0.8): resolution x SGS
// model {None, Smagorinsky + van Driest, WALE}, and explicit vs Crank-Nicolson wall-normal
// diffusion. Error: U+ relative L2 and rms-peak errors against Moser-Kim-Mansour chan180;
// the spread between the two halves of the averaging window estimates the averaging error.
// Cost: wall seconds per step (median over the run) times steps per delta/u_tau, 1 thread.
// Prints markdown, writes fluid_accuracy.csv and fluid_accuracy.json (rewritten after every
// case, so a cut-off study keeps its finished rows) and fluid_step_ab.json (the per-step cost
// of the two y-diffusion treatments, measured interleaved to cancel the load's drift).
// Labels for the filter: <nx>x<ny>x<nz>-<sgs>[-explicit], ab-<nx>x<ny>x<nz>.
//   lesdem_study_fluid_accuracy [full|quick] [spinup_T average_T] [case,case,...]
// (T = delta/u_tau; full: 3 resolutions x {None, Smagorinsky Cs 0.17 and 0.10, WALE, WALE with
// explicit y-diffusion}, 5 + 5 T; quick: the coarsest grid, Cs 0.17 only, 2 + 1 T).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "channel_dns.hpp"
#include "lesdem/core.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/io.hpp"

namespace ld = lesdem;
namespace fl = lesdem::fluid;
using Grid = ld::grid::ChannelGrid<ld::grid::GeometricStretching>;
using Explicit = fl::time::LowStorageRK3<fl::time::ExplicitDiffusion>;
using Implicit = fl::time::LowStorageRK3<fl::time::CrankNicolsonWallNormal>;

namespace {

// The mkm180 case (examples/channel/main.cpp, preset mkm180), SI units.
constexpr double nu = 1e-6, delta = 0.025, u_tau = 180.0 * nu / delta;  // 0.0072 m/s
constexpr double T = delta / u_tau;                                      // time unit, s
constexpr double ub = 15.68 * u_tau;                                     // MKM 180 bulk velocity
constexpr double cfl = 0.8;
constexpr int sample_every = 10;

struct Case {
  std::string label;
  int nx, ny, nz;
  std::string sgs;  // none | smagorinsky | wale
  bool implicit_y;
  double cs = 0.17;  // Smagorinsky constant (sgs = smagorinsky only)
};

struct Row {
  Case c;
  bool ok = false;
  std::string failure;
  long long steps = 0;
  double sim_T = 0, dt_plus_mean = 0, viscous_bound = 0, s_per_step = 0, s_per_T = 0, wall_s = 0;
  double re_tau = 0, dx_plus = 0, dz_plus = 0, dyc_plus = 0;
  ld::examples::DnsErrors e, h[2];
  double re_tau_half[2] = {0, 0};
  double load_start = 0, load_end = 0;
};

double load_average() {
  std::ifstream is("/proc/loadavg");
  double a = -1;
  is >> a;
  return a;
}

std::string cpu_model() {
  std::ifstream is("/proc/cpuinfo");
  std::string line;
  while (std::getline(is, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

/// MKM's box (2 pi delta x 2 delta x pi delta), first cell at y+ = 0.9, geometric grading.
Grid mkm180_grid(int nx, int ny, int nz) {
  return Grid(2.0 * M_PI * delta, 2.0 * delta, M_PI * delta, nx, ny, nz, ld::grid::GeometricStretching{1.0, 0.9 * nu / u_tau});
}

template <class Sgs, class Scheme>
void run(Row& r, Sgs sgs, double spinup_T, double average_T, const ld::examples::ChannelDns& dns) {
  using Flow = fl::ChannelFlow<Grid, Sgs, fl::forcing::ConstantFlowRate, Scheme>;
  const Grid grid = mkm180_grid(r.c.nx, r.c.ny, r.c.nz);
  Flow flow(grid, fl::FluidProperties{1000.0, nu}, sgs, fl::forcing::ConstantFlowRate{ub});
  flow.set_turbulent(ub, u_tau, 0.25, 12345);
  fl::Statistics half[2] = {fl::Statistics(r.c.ny), fl::Statistics(r.c.ny)};
  const double t_spin = spinup_T * T, t_end = (spinup_T + average_T) * T, t_mid = 0.5 * (t_spin + t_end);
  std::vector<double> step_s;
  double dt_sum = 0, visc = 0;
  const double w0 = ld::wall_seconds();
  while (flow.time() < t_end * (1.0 - 1e-12)) {
    const double dt = std::min(cfl * flow.stable_dt(1.0), t_end - flow.time());
    if (flow.last_viscous_dt() < flow.last_advective_dt()) visc += 1;
    const double s0 = ld::wall_seconds();
    flow.step(dt);
    step_s.push_back(ld::wall_seconds() - s0);
    dt_sum += dt;
    if (!std::isfinite(flow.bulk_velocity()) || !std::isfinite(flow.kinetic_energy()))
      throw ld::Error("flow", "non-finite at t = " + std::to_string(flow.time()) + " s", "a stable run");
    if (flow.time() > t_spin && flow.steps() % sample_every == 0) {
      flow.sample_statistics();
      half[flow.time() > t_mid ? 1 : 0].sample(flow.metrics(), flow.u(), flow.v(), flow.w());
    }
  }
  r.wall_s = ld::wall_seconds() - w0;
  r.steps = flow.steps();
  r.sim_T = flow.time() / T;
  r.dt_plus_mean = dt_sum / static_cast<double>(r.steps) * u_tau * u_tau / nu;
  r.viscous_bound = visc / static_cast<double>(r.steps);
  r.s_per_step = ld::examples::median_of(step_s);
  r.s_per_T = r.s_per_step * static_cast<double>(r.steps) / r.sim_T;
  if (flow.statistics().samples() < 2)
    throw ld::Error("average_T", std::to_string(average_T), "a window of at least 2 samples (every 10 steps)");
  const auto prof = flow.profile();
  r.re_tau = prof.re_tau;
  r.dx_plus = grid.dx() * prof.u_tau / nu;
  r.dz_plus = grid.dz() * prof.u_tau / nu;
  r.dyc_plus = grid.dy(r.c.ny / 2) * prof.u_tau / nu;
  r.e = ld::examples::compare_with_dns(ld::examples::wall_units(prof, nu), prof.re_tau, dns);
  for (int k = 0; k < 2; ++k) {
    const auto ph = half[k].profile(flow.metrics(), nu);
    r.re_tau_half[k] = ph.re_tau;
    r.h[k] = ld::examples::compare_with_dns(ld::examples::wall_units(ph, nu), ph.re_tau, dns);
  }
  r.ok = true;
}

// Per-step cost of Crank-Nicolson vs explicit y-diffusion (WALE), measured interleaved so that
// the machine's load drifts over both alike: rounds of `steps` steps of one, then the other,
// each from the same vortex-pair start at its own dt; medians over the rounds.
struct AbTiming {
  int nx, ny, nz, rounds, steps;
  double s_cn = 0, s_explicit = 0, load_start = 0, load_end = 0;
};

AbTiming ab_timing(int nx, int ny, int nz, int rounds = 11, int steps = 20) {
  AbTiming a{nx, ny, nz, rounds, steps};
  a.load_start = load_average();
  auto make = [&]<class Scheme>(Scheme) {
    const Grid grid = mkm180_grid(nx, ny, nz);
    fl::ChannelFlow<Grid, fl::sgs::Wale, fl::forcing::ConstantFlowRate, Scheme> f(grid, fl::FluidProperties{1000.0, nu},
                                                                                   fl::sgs::Wale{0.325}, fl::forcing::ConstantFlowRate{ub});
    f.set_turbulent(ub, u_tau, 0.25, 12345);
    return f;
  };
  auto cn = make(Implicit{});
  auto ex = make(Explicit{});
  auto advance = [&](auto& f) {
    const double w0 = ld::wall_seconds();
    for (int n = 0; n < steps; ++n) f.step(cfl * f.stable_dt(1.0));
    return (ld::wall_seconds() - w0) / steps;
  };
  advance(cn), advance(ex);  // warm-up round
  std::vector<double> tc, te;
  for (int r = 0; r < rounds; ++r) tc.push_back(advance(cn)), te.push_back(advance(ex));
  a.s_cn = ld::examples::median_of(tc);
  a.s_explicit = ld::examples::median_of(te);
  a.load_end = load_average();
  return a;
}

void write_ab(const std::vector<AbTiming>& ab) {
  ld::io::JsonObject o, rows;
  o.set("machine", cpu_model()).set("threads", 1).set("what", "wall s per WALE step, Crank-Nicolson vs explicit y-diffusion, "
                                                            "interleaved rounds, median over rounds");
  for (const auto& a : ab) {
    ld::io::JsonObject r;
    r.set("nx", a.nx).set("ny", a.ny).set("nz", a.nz).set("rounds", a.rounds).set("steps_per_round", a.steps);
    r.set("s_per_step_cn", a.s_cn).set("s_per_step_explicit", a.s_explicit).set("ratio_cn_over_explicit", a.s_cn / a.s_explicit);
    r.set("load_average_start", a.load_start).set("load_average_end", a.load_end);
    rows.set(std::to_string(a.nx) + "x" + std::to_string(a.ny) + "x" + std::to_string(a.nz), r);
  }
  o.set("rows", rows);
  ld::io::write_text_atomically("fluid_step_ab.json", o.str() + "\n");
}

int sgs_code(const std::string& s) { return s == "none" ? 0 : s == "smagorinsky" ? 1 : 2; }

void write_outputs(const std::vector<Row>& rows, const std::string& mode, double spinup_T, double average_T) {
  ld::io::CsvTable csv({"nx", "ny", "nz", "cells", "sgs", "cs", "implicit_y", "ok", "steps", "simulated_T", "dt_plus_mean",
                        "viscous_bound_fraction", "s_per_step_median", "s_per_T", "wall_s", "re_tau", "dx_plus", "dz_plus",
                        "dy_centre_plus", "u_plus_rel_l2", "urms_peak_rel", "uv_peak_rel", "u_plus_rel_l2_half1",
                        "u_plus_rel_l2_half2", "urms_peak_rel_half1", "urms_peak_rel_half2", "re_tau_half1", "re_tau_half2",
                        "load_start", "load_end"});
  ld::io::JsonObject by_label;
  for (const auto& r : rows) {
    const double cells = static_cast<double>(r.c.nx) * r.c.ny * r.c.nz;
    const double cs = r.c.sgs == "smagorinsky" ? r.c.cs : 0.0;
    csv.add_row({double(r.c.nx), double(r.c.ny), double(r.c.nz), cells, double(sgs_code(r.c.sgs)), cs, r.c.implicit_y ? 1.0 : 0.0,
                 r.ok ? 1.0 : 0.0, double(r.steps), r.sim_T, r.dt_plus_mean, r.viscous_bound, r.s_per_step, r.s_per_T, r.wall_s,
                 r.re_tau, r.dx_plus, r.dz_plus, r.dyc_plus, r.e.u_plus_rel_l2, r.e.urms_peak_rel, r.e.uv_peak_rel,
                 r.h[0].u_plus_rel_l2, r.h[1].u_plus_rel_l2, r.h[0].urms_peak_rel, r.h[1].urms_peak_rel, r.re_tau_half[0],
                 r.re_tau_half[1], r.load_start, r.load_end});
    ld::io::JsonObject o;
    o.set("label", r.c.label).set("nx", r.c.nx).set("ny", r.c.ny).set("nz", r.c.nz).set("sgs", r.c.sgs);
    if (r.c.sgs == "smagorinsky") o.set("cs", r.c.cs);
    o.set("wall_normal_diffusion", r.c.implicit_y ? "crank-nicolson" : "explicit").set("ok", r.ok);
    if (!r.ok) o.set("failure", r.failure);
    o.set("steps", r.steps).set("simulated_T", r.sim_T).set("dt_plus_mean", r.dt_plus_mean);
    o.set("viscous_bound_fraction", r.viscous_bound).set("s_per_step_median", r.s_per_step).set("s_per_T", r.s_per_T);
    o.set("wall_s", r.wall_s).set("re_tau", r.re_tau).set("dx_plus", r.dx_plus).set("dz_plus", r.dz_plus);
    o.set("dy_centre_plus", r.dyc_plus).set("u_plus_rel_l2", r.e.u_plus_rel_l2).set("urms_peak_rel", r.e.urms_peak_rel);
    o.set("uv_peak_rel", r.e.uv_peak_rel).set("urms_peak_les", r.e.urms_peak_les).set("uv_peak_les", r.e.uv_peak_les);
    o.set("u_plus_rel_l2_halves", std::vector<double>{r.h[0].u_plus_rel_l2, r.h[1].u_plus_rel_l2});
    o.set("urms_peak_rel_halves", std::vector<double>{r.h[0].urms_peak_rel, r.h[1].urms_peak_rel});
    o.set("uv_peak_rel_halves", std::vector<double>{r.h[0].uv_peak_rel, r.h[1].uv_peak_rel});
    o.set("re_tau_halves", std::vector<double>{r.re_tau_half[0], r.re_tau_half[1]});
    o.set("load_average_start", r.load_start).set("load_average_end", r.load_end);
    by_label.set(r.c.label, o);
  }
  csv.write("fluid_accuracy.csv");
  ld::io::JsonObject meta;
  meta.set("mode", mode).set("machine", cpu_model()).set("threads", 1).set("repetitions", 1);
  meta.set("spinup_T", spinup_T).set("average_T", average_T).set("time_unit_s", T).set("cfl", cfl);
  meta.set("sample_every", sample_every).set("dns_file", "chan180.means").set("dy1_plus_nominal", 0.9);
  meta.set("case", "Re_tau 180 channel, 2 pi d x 2 d x pi d, held U_b+ = 15.68, vortex-pair start, seed 12345");
  meta.set("rows", by_label);
  ld::io::write_text_atomically("fluid_accuracy.json", meta.str() + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "full";
  if (mode != "full" && mode != "quick") {
    std::fprintf(stderr, "usage: %s [full|quick] [spinup_T average_T] [label,label,...]\n", argv[0]);
    return 2;
  }
  const bool quick = mode == "quick";
  const double spinup_T = argc > 3 ? std::atof(argv[2]) : (quick ? 2.0 : 5.0);
  const double average_T = argc > 3 ? std::atof(argv[3]) : (quick ? 1.0 : 5.0);
  std::set<std::string> only;
  if (argc > 4) {
    std::stringstream ss(argv[4]);
    for (std::string s; std::getline(ss, s, ',');) only.insert(s);
  }
  ld::set_threads(1);
  // Coarse to fine; explicit WALE beside the Crank-Nicolson WALE on every grid.
  std::vector<Case> cases;
  const int res[3][3] = {{32, 48, 32}, {48, 64, 48}, {64, 80, 64}};
  for (int k = 0; k < (quick ? 1 : 3); ++k) {
    const std::string g = std::to_string(res[k][0]) + "x" + std::to_string(res[k][1]) + "x" + std::to_string(res[k][2]);
    for (const char* s : {"none", "smagorinsky", "wale"}) cases.push_back({g + "-" + s, res[k][0], res[k][1], res[k][2], s, true});
    // Cs = 0.17 is the textbook isotropic value; channel LES usually takes ~0.1 with van Driest damping.
    if (!quick) cases.insert(cases.end() - 1, {g + "-smagorinsky-cs0.10", res[k][0], res[k][1], res[k][2], "smagorinsky", true, 0.10});
    cases.push_back({g + "-wale-explicit", res[k][0], res[k][1], res[k][2], "wale", false});
  }
  const auto dns = ld::examples::load_channel_dns(LESDEM_CHANNEL_DNS_DIR, 180.0);
  if (dns.yp.empty()) {
    std::fprintf(stderr, "study_fluid_accuracy: DNS profiles not found in %s\n", LESDEM_CHANNEL_DNS_DIR);
    return 1;
  }
  std::vector<Row> rows;
  const char* table_header =
      "### Resolution x SGS model, explicit vs Crank-Nicolson (Re_tau = 180 channel vs MKM chan180)\n\n"
      "| case | SGS | wall-normal diffusion | Re_tau | U+ rel. L2 (halves) | u_rms+ peak err (halves) | -u'v'+ peak err | "
      "dt+ (viscous-bound steps) | s/step (median) | wall s per delta/u_tau | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases) {
    if (!only.empty() && !only.count(c.label)) continue;
    if (rows.empty()) std::printf("%s", table_header);
    Row r;
    r.c = c;
    r.load_start = load_average();
    std::fprintf(stderr, "study_fluid_accuracy: %s ...\n", c.label.c_str());
    try {
      if (!c.implicit_y) run<fl::sgs::Wale, Explicit>(r, fl::sgs::Wale{0.325}, spinup_T, average_T, dns);
      else if (c.sgs == "none") run<fl::sgs::None, Implicit>(r, fl::sgs::None{}, spinup_T, average_T, dns);
      else if (c.sgs == "smagorinsky") run<fl::sgs::Smagorinsky, Implicit>(r, fl::sgs::Smagorinsky{c.cs}, spinup_T, average_T, dns);
      else run<fl::sgs::Wale, Implicit>(r, fl::sgs::Wale{0.325}, spinup_T, average_T, dns);
    } catch (const std::exception& ex) {
      r.failure = ex.what();
    }
    r.load_end = load_average();
    rows.push_back(r);
    write_outputs(rows, mode, spinup_T, average_T);  // after every case: a cut-off study keeps its rows
    if (!r.ok) {
      std::printf("| %dx%dx%d | %s | %s | failed: %s |||||||\n", c.nx, c.ny, c.nz, c.sgs.c_str(), c.implicit_y ? "CN" : "explicit",
                  r.failure.c_str());
      continue;
    }
    std::printf("| %dx%dx%d | %s%s | %s | %.1f | %.3f (%.3f, %.3f) | %.3f (%.3f, %.3f) | %.3f | %.3f (%.0f %%) | %.4f | %.1f | %.0f |\n",
                c.nx, c.ny, c.nz, c.sgs.c_str(), c.cs != 0.17 ? " (Cs 0.10)" : "", c.implicit_y ? "CN" : "explicit", r.re_tau,
                r.e.u_plus_rel_l2, r.h[0].u_plus_rel_l2,
                r.h[1].u_plus_rel_l2, r.e.urms_peak_rel, r.h[0].urms_peak_rel, r.h[1].urms_peak_rel, r.e.uv_peak_rel, r.dt_plus_mean,
                100.0 * r.viscous_bound, r.s_per_step, r.s_per_T, r.wall_s);
    std::fflush(stdout);
  }
  // Interleaved per-step cost of the two y-diffusion treatments on the grids compared above.
  std::vector<AbTiming> ab;
  for (int k = 0; k < (quick ? 1 : 3); ++k) {
    const std::string label = "ab-" + std::to_string(res[k][0]) + "x" + std::to_string(res[k][1]) + "x" + std::to_string(res[k][2]);
    if (!only.empty() && !only.count(label)) continue;
    std::fprintf(stderr, "study_fluid_accuracy: %s ...\n", label.c_str());
    ab.push_back(ab_timing(res[k][0], res[k][1], res[k][2]));
  }
  if (!ab.empty()) {
    write_ab(ab);
    std::printf("\n### Per-step cost, Crank-Nicolson vs explicit y-diffusion (WALE, interleaved rounds, median)\n\n"
                "| grid | s/step CN | s/step explicit | ratio |\n|---|---|---|---|\n");
    for (const auto& a : ab)
      std::printf("| %dx%dx%d | %.4f | %.4f | %.2f |\n", a.nx, a.ny, a.nz, a.s_cn, a.s_explicit, a.s_cn / a.s_explicit);
  }
  // A failed case (blow-up, bad input) is reported in the table and fails the program.
  for (const auto& r : rows)
    if (!r.ok) return 1;
  return 0;
}
