// SPDX-License-Identifier: MIT
// The barchan run's results beside the paper's: summary.json (every number, for scripts and
// tests) and report.md (the table a reader compares with Alvarez & Franklin 2020). The
// Shields numbers come from one helper, analysis::bedload::shields_number.
#pragma once
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_load.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/dune_tracker.hpp"
#include "lesdem/core/constants.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/json.hpp"
#include "lesdem/stepper/scene_advisor.hpp"
#include "fixed_bed.hpp"
#include "horn_grains.hpp"
#include "run_record.hpp"
#include "spinup.hpp"

namespace lesdem::examples::barchan {

/// Everything the run measured that the summary and the report show.
struct Outcome {
  long long grains_initial = 0, grains_final = 0;
  bool stopped_early = false;
  double t_final = 0, t_end = 0;         ///< coupled time reached and asked for, s
  double tc = NAN;                       ///< measured t_c, s (NaN: none)
  analysis::DuneTimescales ts;           ///< the tracker's fit
  analysis::DuneGeometry pile, final_geom;
  HornGrains horns;
  double t_dissolved = NAN;              ///< the dune kept < 50 % of its volume from here on, s
  std::vector<double> planes, plane_net; ///< flux planes x (m) and net grains across each
  /// Cross sections that go with the dune (fractions of stoss toe to crest), and their mean
  /// grains per counting interval from `section_from` (s): downstream and net.
  std::vector<double> sections, section_down, section_net;
  std::vector<double> section_fx_median, section_fz_median;  ///< N, of the grains overtaking each section
  double section_from = 0;
  double u_tau_final = 0, tau_final = 0, u_bulk_final = 0;  ///< m/s, m^2/s^2, m/s
  double sec_per_sim_sec = 0, median_step = 0, session_wall = 0;
  long long dem_rebuilds = 0;            ///< DEM neighbour-list builds, all sessions
  int ranks = 1;                         ///< MPI ranks the run was split over (1: serial)
  double asleep_fraction = 0;            ///< mean fraction of grains asleep over this session's coupled intervals
  double dem_rebuild_seconds = 0;        ///< wall s in those builds, this session
  FixedBedResult fixed;
  SceneAdvice advice;
  std::vector<std::pair<std::string, double>> timers;  ///< this session's phase wall times, s
};

namespace detail {
inline std::string num(double v, const char* f = "%.3g") {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
}  // namespace detail

/// Writes summary.json and report.md into `out`; returns the summary. P: the example's Params.
template <class P>
io::JsonObject write_summary_and_report(const P& p, const io::JsonObject& params, const RunRecord& rec, const SpinupResult& spin,
                                        const Outcome& o, const std::filesystem::path& out) {
  using detail::num;
  const double s = p.rho_p / p.rho_f, g = constants::standard_gravity, l_drag = s * p.d;
  const double theta_spin = analysis::bedload::shields_number(spin.u_tau * spin.u_tau, s, g, p.d);
  const double theta_final = analysis::bedload::shields_number(std::abs(o.tau_final), s, g, p.d);
  const auto& ts = o.ts;
  const double tc = o.tc;
  const bool paper = p.preset.rfind("paper", 0) == 0;
  // Extrapolation to the preset's whole run: spin-up and pour at their measured cost per
  // simulated second over the preset's durations, the coupled phase to 3 t_c (measured t_c
  // once a completed run's shape has been stable past 2.5 t_c, the paper's ~8 s otherwise).
  const bool tc_trusted = ts.stable && std::isfinite(tc) && !o.stopped_early && o.t_final >= 2.5 * tc;
  const double tc_for_extrapolation = tc_trusted ? tc : p.full_tc;
  const double spin_rate = spin.time > 0 && !spin.reused ? spin.wall / spin.time : 0.0;
  const double pour_rate = p.t_pour > 0 ? rec.pour_wall / p.t_pour : 0.0;
  const double extrapolated_h =
      (spin_rate * p.full_spinup + pour_rate * p.full_pour + o.sec_per_sim_sec * 3.0 * tc_for_extrapolation) / 3600.0;
  // Whole run over all its sessions: spin-up (0 when reused) + pour + coupled + fixed bed.
  const double run_wall = spin.wall + rec.pour_wall + rec.wall_coupled + o.fixed.wall;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  io::JsonObject j, timers;
  j.set("preset", p.preset).set("equations", p.equations).set("forces", p.forces).set("coupling", p.choice.describe());
  j.set("grains_initial", o.grains_initial).set("grains_final", o.grains_final);
  j.set("t_c", tc).set("celerity", ts.celerity);
  j.set("L_eq_over_Ldrag", ts.length_eq / l_drag).set("W_eq_over_Ldrag", ts.width_eq / l_drag);
  j.set("Lh_eq_over_Ldrag", ts.horn_length_eq / l_drag);
  j.set("horns_detected", o.horns.geometry.horns_detected || o.final_geom.horns_detected);  // at the horn-measurement frame
  j.set("horns_at_end", o.final_geom.horns_detected);
  j.set("wall_seconds", run_wall).set("session_wall_seconds", o.session_wall);
  j.set("seconds_per_simulated_second", o.sec_per_sim_sec);
  if (paper) {
    j.set("extrapolated_wall_hours", extrapolated_h).set("extrapolation_t_c", tc_for_extrapolation);
    j.set("spinup_seconds_per_simulated_second", spin_rate).set("pour_seconds_per_simulated_second", pour_rate);
  }
  j.set("completed", !o.stopped_early).set("simulated_time", o.t_final).set("t_end", o.t_end);
  j.set("t_over_tc_final", std::isfinite(tc) ? o.t_final / tc : nan);
  j.set("t_horns_over_tc", ts.t_horns / tc).set("t_stable_over_tc", ts.t_stable / tc).set("shape_stable", ts.stable);
  j.set("celerity_stderr", ts.celerity_fit.slope_stderr);
  j.set("L_final_over_Ldrag", o.final_geom.length / l_drag).set("W_final_over_Ldrag", o.final_geom.width / l_drag);
  j.set("Lh_final_over_Ldrag", o.final_geom.horn_length / l_drag);
  j.set("fixed_bed_seconds", p.fixed_bed).set("fixed_bed_samples", o.fixed.samples);
  j.set("fixed_bed_max_grain_displacement_m", o.fixed.max_displacement);
  j.set("fixed_bed_max_minus_uv_plus", o.fixed.uv_max).set("fixed_bed_max_minus_uv_at_x_over_L", o.fixed.uv_max_at);
  j.set("fixed_bed_wall_seconds", o.fixed.wall);
  j.set("pile_height_mm", o.pile.h_crest * 1e3).set("pile_L_mm", o.pile.length * 1e3).set("pile_W_mm", o.pile.width * 1e3);
  j.set("pile_radius_target_mm", p.pile_radius * 1e3);
  j.set("horn_grains", static_cast<long long>(o.horns.ids.size())).set("horn_frame_time", o.horns.t_frame);
  j.set("horn_frame_horns_detected", o.horns.geometry.horns_detected);
  j.set("dune_dissolved_at", o.t_dissolved).set("horns_ever_detected", std::isfinite(ts.t_horns));
  j.set("horn_grains_upstream_periphery_fraction", o.horns.upstream_periphery_fraction);
  j.set("mode_dz_path_over_Ldrag", o.horns.mode_dz).set("mode_dx_path_over_Ldrag", o.horns.mode_dx);
  j.set("mode_dz_over_dx", o.horns.mode_ratio);
  j.set("grains_crossing_planes", o.plane_net).set("flux_planes_x", o.planes);
  j.set("section_fractions_stoss_to_crest", o.sections).set("section_mean_from_s", o.section_from);
  j.set("section_down_per_interval", o.section_down).set("section_net_per_interval", o.section_net);
  j.set("section_median_Fpx", o.section_fx_median).set("section_median_Fpz", o.section_fz_median);
  j.set("u_tau_spinup", spin.u_tau).set("u_tau_final", o.u_tau_final);
  j.set("shields_measured", theta_final).set("re_bulk", o.u_bulk_final * p.ly / p.nu);
  j.set("spinup_wall_seconds", spin.wall).set("spinup_reused", spin.reused).set("spinup_seeded", spin.seeded).set("pour_wall_seconds", rec.pour_wall);
  j.set("t_hold", p.t_hold).set("hold_wall_seconds", rec.hold_wall).set("hold_max_grain_displacement_m", rec.hold_disp);
  j.set("coupled_wall_seconds", rec.wall_coupled).set("coupled_steps", rec.steps_coupled);
  j.set("median_step_seconds", o.median_step).set("dem_rebuilds", o.dem_rebuilds).set("asleep_fraction", o.asleep_fraction).set("dem_rebuild_seconds_this_session", o.dem_rebuild_seconds).set("threads", max_threads()).set("ranks", o.ranks);
  j.set("shields_advisor", o.advice.shields).set("galileo", o.advice.galileo).set("impact_number", o.advice.impact_number);
  for (const auto& [name, sec] : o.timers) timers.set(name + "_s", sec);
  j.set("phase_seconds_this_session", timers);
  j.set("parameters", params);
  io::write_text_atomically(out / "summary.json", j.str() + "\n");

  std::ostringstream r;
  r << "# lesdem-barchan report: preset `" << p.preset << "`\n\n";
  r << "Run " << (o.stopped_early ? "**stopped early** (max_wall_minutes) at " : "completed at ") << num(o.t_final) << " s of coupled time";
  if (std::isfinite(tc)) r << " = " << num(o.t_final / tc) << " t_c";
  r << "; " << o.grains_initial << " grains poured, " << o.grains_final << " in the channel at the end"
    << (p.recirculate ? " (recirculating: grains leaving at the outlet re-enter at the inlet; the paper: none enter). " : ". ")
    << "Wall time " << num(run_wall) << " s over all sessions (spin-up " << num(spin.wall) << " s, pour " << num(rec.pour_wall)
    << " s, coupled " << num(rec.wall_coupled) << " s, fixed bed " << num(o.fixed.wall) << " s) on " << max_threads()
    << " thread(s)" << (o.ranks > 1 ? " x " + std::to_string(o.ranks) + " MPI ranks" : std::string()) << ". Coupling: " << p.choice.describe() << ", equations " << p.equations << ", forces " << p.forces
    << ".\n\n";
  r << "| quantity | this run | paper (Alvarez & Franklin 2020) |\n|---|---|---|\n";
  r << "| Shields number theta (spin-up / final) | " << num(theta_spin) << " / " << num(theta_final)
    << " | 0.04 (case 1), 0.06 (case 2) |\n";
  r << "| initial pile: height, L, W (mm) | " << num(o.pile.h_crest * 1e3) << ", " << num(o.pile.length * 1e3) << ", "
    << num(o.pile.width * 1e3) << " | conical, R = 25 mm (L = W = 50 mm) |\n";
  r << "| celerity C (mm/s) | " << num(ts.celerity * 1e3) << " | (Fig. 4; t_c ~ 8 s in case 1) |\n";
  r << "| t_c = L_eq / C (s) | " << num(tc) << " | ~8 s (case 1: 0.13 s = 0.016 t_c) |\n";
  r << "| L_eq / L_drag | " << num(ts.length_eq / l_drag) << " | Fig. 4(a) (graph only) |\n";
  r << "| W_eq / L_drag | " << num(ts.width_eq / l_drag) << " | Fig. 4(b) (graph only) |\n";
  r << "| L_h,eq / L_drag | " << num(ts.horn_length_eq / l_drag) << " | Fig. 5 (graph only) |\n";
  r << "| horns detected (horn-measurement frame t = " << num(o.horns.t_frame) << " s / at the end) | "
    << (o.horns.geometry.horns_detected ? "yes" : "no") << " / " << (o.final_geom.horns_detected ? "yes" : "no") << " | yes / yes |\n";
  r << "| dune keeps > 50 % of its volume until (s) | " << (std::isfinite(o.t_dissolved) ? num(o.t_dissolved) : std::string("the end"))
    << " | the end (\"loses a little mass\") |\n";
  r << "| horns appear, t / t_c | " << num(ts.t_horns / tc) << " | ~0.5 (experiments) |\n";
  r << "| shape stops changing, t / t_c | " << num(ts.t_stable / tc) << (ts.stable ? "" : " (not yet stable)") << " | 2.5 |\n";
  r << "| horn grains from r/R > 1, 0-180 deg | " << num(100 * o.horns.upstream_periphery_fraction) << " % of " << o.horns.ids.size()
    << " | most (15-70 and 120-170 deg) |\n";
  r << "| mode of Delta_z / L_drag (path) | " << num(o.horns.mode_dz) << " | 11-13 |\n";
  r << "| mode of Delta_z / Delta_x | " << num(o.horns.mode_ratio) << " | ~0.5 |\n";
  r << "| grains crossing planes x = ";
  for (double x : o.planes) r << num(x * 1e3) << " ";
  r << "mm (net) | ";
  for (double n : o.plane_net) r << num(n) << " ";
  r << "| fixed in the channel: the pile's departure |\n";
  r << "| grains per " << num(p.flux_interval) << " s through the sections going with the dune at ";
  for (double f : o.sections) r << num(f) << " ";
  r << "of stoss toe to crest, from t = " << num(o.section_from) << " s: downstream / net | ";
  for (double n : o.section_down) r << num(n) << " ";
  r << "/ ";
  for (double n : o.section_net) r << num(n) << " ";
  r << "| Fig. 13: roughly constant after ~1.5 t_c, rising toward the crest |\n";
  r << "| median F_px of the grains overtaking those sections (N) | ";
  for (double f : o.section_fx_median) r << num(f) << " ";
  r << "| Fig. 15: higher upstream, decaying toward the crest |\n";
  if (o.fixed.samples > 0)
    r << "| fixed-bed max of -u'v' / u*^2 over the stoss stations (x/L where) | " << num(o.fixed.uv_max) << " (x/L = "
      << num(o.fixed.uv_max_at) << ", " << o.fixed.samples << " fields, " << num(p.fixed_bed) << " s) | ~1.1 at -1.2 < x/L < -0.6 (10,000 fields) |\n";
  else
    r << "| fixed-bed -u'v' max / u*^2 | not run | ~1.1 at -1.2 < x/L < -0.6 |\n";
  r << "| cost: wall s per simulated s (coupled) | " << num(o.sec_per_sim_sec) << " | |\n";
  if (paper)
    r << "| extrapolated wall hours (spin-up " << num(p.full_spinup) << " s + pour " << num(p.full_pour) << " s + 3 t_c, t_c = "
      << num(tc_for_extrapolation) << " s) | " << num(extrapolated_h) << " | |\n";
  r << "\nPhase wall times (this session): ";
  for (const auto& [name, sec] : o.timers)
    if (name.rfind("fluid_", 0) != 0) r << name << " " << num(sec) << " s; ";
  r << "spin-up " << num(spin.wall) << " s" << (spin.reused ? " (reused)" : "") << "; pour " << num(rec.pour_wall) << " s.\n";
  r << "\nFigures: see the PNG files beside this report (top views, L/W/L_h vs t/t_c, trajectories, PDFs, flux, forces).\n";
  io::write_text_atomically(out / "report.md", r.str());
  return j;
}

}  // namespace lesdem::examples::barchan
