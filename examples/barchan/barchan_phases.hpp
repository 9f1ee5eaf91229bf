// SPDX-License-Identifier: MIT
// The barchan run's phases beside the coupled one: the pile's fill, the pour in still water with the hold that
// imposes the spin-up field on the settled pile, the whole run's state file, and the dune's
// analysis after the coupled run (final bed, t_c, horn grains, force PDFs).
#pragma once
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "lesdem/analysis/grain_displacement.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/dem/insertion/random_fill.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "barchan_params.hpp"
#include "barchan_pile.hpp"
#include "barchan_report.hpp"
#include "bedform_output.hpp"
#include "dune_study.hpp"
#include "horn_grains.hpp"
#include "phases.hpp"
#include "grains_on_root.hpp"
#include "run_record.hpp"
#include "spinup.hpp"

namespace lesdem::examples::barchan {

/// The pile's grains: a random fill of a cone with the pour's packing (p.pour_packing); what
/// does not fit rains from a column above it. p.piles > 1: one such pile centred in each of
/// p.piles equal spanwise strips, each with its own random numbers.
template <class Grains>
void fill_pile(Grains& grains, const Params& p, bool quiet) {
  const double vp = std::numbers::pi * p.d * p.d * p.d / 6.0;
  const double h_fill = 3.0 * static_cast<double>(p.grains) * vp / (p.pour_packing * std::numbers::pi * p.pile_radius * p.pile_radius);
  const dem::insertion::Diameters diameters{p.d * (1.0 - p.d_spread), p.d * (1.0 + p.d_spread)};
  const auto n = static_cast<std::size_t>(p.grains);
  double height = 0.0;
  for (int q = 0; q < p.piles; ++q) {
    const double zc = (q + 0.5) * p.lz / p.piles;
    const auto seed = static_cast<std::uint64_t>(p.seed + 2 * q);
    const Cone cone{Vec3(p.pile_x, 0.0, zc), p.pile_radius, std::min(h_fill, 0.9 * p.ly)};
    auto spheres = dem::insertion::random_fill(cone, n, diameters, seed, {}, 200000);
    if (spheres.size() < n) {
      const dem::insertion::Cylinder col{Vec3(p.pile_x, 0.0, zc), 0.6 * p.pile_radius, cone.height, 0.95 * p.ly};
      auto more = dem::insertion::random_fill(col, n - spheres.size(), diameters, seed + 1, spheres, 200000);
      spheres.insert(spheres.end(), more.begin(), more.end());
    }
    for (const auto& s : spheres) grains.add_grain(s.centre, s.radius, p.rho_p);
    height = cone.height;
  }
  const auto added = grains.comm().sum(static_cast<std::int64_t>(grains.size()));  // over the ranks of a split scene
  if (!quiet)
    std::cerr << "lesdem-barchan: " << added << " grains in " << (p.piles > 1 ? std::to_string(p.piles) + " cone fills " : "a cone fill ")
              << height * 1e3 << " mm high\n";
}

/// The spin-up of the preset's channel into `file` (a given spinup_from is reused as it is).
inline SpinupOptions spinup_options(const Params& p, const std::filesystem::path& file, const ProgressOptions& popt) {
  return SpinupOptions{.file = file, .file_given = !p.spinup_from.empty(), .t_end = p.t_spinup, .u_bulk = p.u_bulk,
                       .u_tau_guess = p.u_tau_guess, .seed = static_cast<std::uint64_t>(p.seed), .cfl = p.cfl,
                       .max_fluid_dt = p.max_fluid_dt, .checkpoint_minutes = p.checkpoint_minutes, .seed_file = p.spinup_seed,
                       .t_after_seed = p.t_after_seed, .label = p.preset, .progress = popt};
}

/// The start of the first counting interval at or after `from` (s), or when none is, of the
/// first at or after `otherwise`: where the section means begin.
inline double section_window(const analysis::PlaneFluxCounter& c, double from, double otherwise) {
  for (double t : {from, otherwise})
    for (std::size_t m = 0; m < c.intervals(); ++m)
      if (c.interval_start(m) >= t) return c.interval_start(m);
  return otherwise;
}

/// Mean grains per counting interval through each cross section over the intervals that
/// start at or after `from` (s): downstream only, or net.
inline std::vector<double> section_means(const analysis::PlaneFluxCounter& c, double from, bool net) {
  std::vector<double> mean(c.planes().size(), 0.0);
  std::size_t n = 0;
  for (std::size_t m = 0; m < c.intervals(); ++m) {
    if (c.interval_start(m) < from) continue;
    ++n;
    for (std::size_t q = 0; q < mean.size(); ++q) mean[q] += net ? c.net(q, m) : c.down(q, m);
  }
  for (double& v : mean) v = n ? v / static_cast<double>(n) : 0.0;
  return mean;
}

/// The measurements of the coupled run: the bed map, the dune's footprint threshold, four
/// flux planes fixed across the pile (upstream half radius, centre, downstream half and one
/// radius), and four cross sections that go with the dune (a quarter, half, three quarters
/// of the way from its stoss toe to its crest, and the crest), starting on the pile's.
inline StudyOptions study_options(const Params& p) {
  StudyOptions so{.bed = bed_grid(p.lx, p.lz, p.bed_bin), .threshold = p.threshold, .bed_bin = p.bed_bin, .planes = {},
                  .flux_interval = p.flux_interval, .lx = p.recirculate ? p.lx : 0.0, .lx_outlet = p.lx};
  for (double f : {-0.5, 0.0, 0.5, 1.0}) so.planes.push_back(p.pile_x + f * p.pile_radius);
  so.stoss0 = p.pile_x - p.pile_radius, so.crest0 = p.pile_x;
  return so;
}

/// A run resumed into another directory takes its pile and (when it has one) its spin-up along:
/// `spinup` (this rank's file of the run resumed) becomes `spinup_copy`; the pile is copied
/// by the root (`copy_pile`).
inline void copy_run_files(const std::filesystem::path& from, const std::filesystem::path& to, const std::filesystem::path& spinup,
                           const std::filesystem::path& spinup_copy, bool copy_pile) {
  namespace fs = std::filesystem;
  if (from == to) return;
  if (!fs::exists(from / "pile.bin"))
    throw Error("--resume " + from.string(), "no pile.bin", "the directory of a coupled lesdem-barchan run");
  if (fs::exists(spinup)) fs::copy_file(spinup, spinup_copy, fs::copy_options::overwrite_existing);
  if (copy_pile) fs::copy_file(from / "pile.bin", to / "pile.bin", fs::copy_options::overwrite_existing);
}

/// Pours the pile in still water (with the pour's own floor friction when one is set), saves it
/// as `pile_file` (the root, from `all`: every rank's grains), imposes the spin-up field
/// `spinup_file` (this rank's) and, for t_hold > 0, holds the pile while that field adjusts to
/// it. Records the phases' wall times and (the root) the hold's largest displacement in `rec`;
/// the coupled phase starts at rec.t0. Every rank calls it.
template <class Scene, class All>
void pour_and_impose(Scene& sim, All& all, const Params& p, RunRecord& rec, const std::filesystem::path& pile_file,
                     const std::filesystem::path& spinup_file, const Vec3& gravity, const ProgressOptions& popt) {
  auto& grains = sim.grains();
  const bool root = grains.comm().rank() == 0;
  const double w0 = wall_seconds();
  const auto flow_law = grains.law();
  auto pour_law = flow_law;
  if (p.pour_wall_friction >= 0) pour_law.wall_friction = p.pour_wall_friction, grains.set_law(pour_law);
  run_phase(sim, p.t_pour, p.preset + " pour", popt, [&](Scene&) { return "max speed " + detail::num(grains.max_speed(), "%.4g") + " m/s"; });
  rec.pour_wall = wall_seconds() - w0;
  all.refresh(), all.refresh_outflow();
  if (root) {
    io::CheckpointWriter w;
    save_grains(w, "pile", all);
    w.write(pile_file);
  }
  grains.set_law(flow_law);
  io::load_checkpoint(spinup_file, sim.fluid());  // the spin-up field replaces the still water
  if (p.t_hold > 0) {
    const double w1 = wall_seconds();
    const analysis::DisplacementSince frozen(all.particles());
    hold_grains(sim, p.t_hold, p.fixed_bed_mass, gravity, p.preset + " hold", popt, [](Scene&) { return std::string("pile held"); });
    all.refresh();
    rec.hold_disp = frozen.max_displacement(all.particles(), p.recirculate ? p.lx : 0.0, p.lz);
    rec.hold_wall = wall_seconds() - w1;
  }
  rec.t0 = sim.time(), rec.next_frame = rec.next_vtk = rec.next_vtk_fluid = rec.t0;
}

/// The run's VTK frames, each listed in its .pvd collection (continued on a resume): the
/// grains with their resultant forces and the bed map, and the flow with the void fraction.
struct VtkFrames {
  std::filesystem::path out;
  io::PvdCollection grains{out / "grains.pvd"}, bed{out / "bed.pvd"}, fluid{out / "fluid.pvd"};

  /// \param resumed_at the coupled time of the resumed state (< 0: a fresh run)
  VtkFrames(std::filesystem::path dir, double resumed_at) : out(std::move(dir)) {
    if (resumed_at >= 0) for (auto* pvd : {&grains, &bed, &fluid}) pvd->resume(resumed_at);
  }
  /// Frame `count` (then counted on) of the grains and the bed at coupled time t.
  template <class G>
  void grains_and_bed(const G& g, DuneStudy& study, double t, long long& count) {
    const std::string gf = "grains_" + std::to_string(count) + ".vtp", bf = "bed_" + std::to_string(count) + ".vti";
    write_grains_vtp(out / gf, g, study.forces);
    build_bed(study.map, g);
    analysis::write_vti(out / bf, study.map);
    grains.add(t, gf), grains.write(), bed.add(t, bf), bed.write();
    ++count;
  }
  /// Frame `count` (then counted on) of the flow and the void fraction at coupled time t. Over
  /// MPI ranks every rank calls it and writes its planes as a piece; rank 0 writes the
  /// frame's .pvtr and the list.
  template <class Scene>
  void flow(Scene& sim, double t, long long& count) {
    const std::string f = write_fluid_frame(out, "fluid_" + std::to_string(count++), sim.fluid(), &sim.coupling().void_fraction().eps);
    if (sim.fluid().comm().rank() == 0) fluid.add(t, f), fluid.write();
  }
};

/// Puts the session's costs into the outcome: the wall time per simulated second over all
/// sessions, the median interval, the DEM's rebuilds and the scene's phase timers.
template <class Scene>
void record_costs(Outcome& o, Scene& sim, double sec_per_sim_sec, double median_step, double session_wall) {
  o.sec_per_sim_sec = sec_per_sim_sec, o.median_step = median_step, o.session_wall = session_wall;
  o.dem_rebuilds = sim.grains().rebuild_count(), o.dem_rebuild_seconds = sim.grains().rebuild_seconds();
  for (const auto& ph : sim.timers().phases()) o.timers.emplace_back(ph.name, ph.seconds);
  for (const auto& ph : sim.fluid().timers().phases()) o.timers.emplace_back("fluid_" + ph.name, ph.seconds);
  o.tau_final = sim.fluid().wall_shear_stress(), o.u_tau_final = std::sqrt(std::abs(o.tau_final));
  o.u_bulk_final = sim.fluid().bulk_velocity();
}

/// Writes the run's state file: the scene, the measurements and the run's record, with the
/// choices a resume must repeat (check_resumable). Over MPI ranks each rank writes its own
/// (its part of the scene); the root's also holds the grains' public state from `all` and the
/// measurements (`study`, null on the other ranks). Every rank calls it.
template <class Scene, class All>
void save_run_state(const std::filesystem::path& file, const Params& p, const Scene& sim, All& all, const DuneStudy* study,
                    const RunRecord& rec, double coupled_wall) {
  all.refresh_outflow();  // every rank: the record is gathered only to be written
  io::CheckpointWriter w;
  w.put("barchan/preset", p.preset);
  w.put("barchan/recirculate", static_cast<std::int64_t>(p.recirculate ? 1 : 0));
  w.put("barchan/equations", p.equations);
  w.put("barchan/forces", p.forces);
  w.put("barchan/coupling", p.choice.describe());
  if (study) save_grains(w, "grains", all);  // the grains' public state, for scripts
  sim.save(w);
  if (study) study->save(w);
  rec.save(w, coupled_wall);
  w.write(file);
}

/// The dune's analysis after the coupled run: the final bed, the frames while it is a dune,
/// t_c, the tables, the horn grains and (`write_series`: this session stepped, or a fresh run)
/// the per-session series and plane-force PDFs. Fills the measured part of the outcome.
template <class Grains>
Outcome analyse_dune_run(DuneStudy& study, const Grains& grains, const InitialPile& pile, const StudyOptions& so, const Params& p,
                         bool write_series, bool quiet, const std::filesystem::path& out) {
  const double l_drag = p.rho_p / p.rho_f * p.d;
  Outcome o;
  build_bed(study.map, grains);
  o.final_geom = analysis::measure_dune(study.map, study.dune);
  analysis::write_vti(out / "bed_final.vti", study.map);
  // Every frame, also those after the dune dissolved (what is left of it, followed to the
  // run's end); the analysis below reads only the frames while it is a dune.
  study.tracker.table().write(out / "dune_all.csv");
  o.t_dissolved = truncate_at_dissolution(study.tracker);
  if (std::isfinite(o.t_dissolved) && !quiet)
    std::cerr << "lesdem-barchan: the dune kept less than half its volume from t = " << o.t_dissolved
              << " s on; the shape analysis uses the frames before\n";
  o.ts = study.tracker.timescales();
  o.tc = std::isfinite(o.ts.t_c) && o.ts.t_c > 0 ? o.ts.t_c : std::numeric_limits<double>::quiet_NaN();
  write_dune_tables(study.tracker, o.tc, l_drag, out);
  // The per-session series (tracked grain, plane forces, steps) are not in the checkpoint: a
  // --resume that steps rewrites them; one that only analyses keeps the earlier files.
  if (write_series) {
    study.series.write(out / "timeseries.csv");
    study.force_series.write(out / "tracked_grain_force.csv");
  }
  study.flux.table().write(out / "flux.csv");
  o.horns = analyse_horn_grains(study.tracker, study.tracks, pile.ids, pile.xyz, so.bed, study.dune,
                                HornOptions{.grain_radius = 0.5 * p.d, .pile_radius = p.pile_radius, .drag_length = l_drag,
                                            .lz = p.lz, .lx = p.recirculate ? p.lx : 0.0}, out);
  study.section_flux.table(study.sections_from).write(out / "section_flux.csv");
  if (write_series) {
    write_plane_force_pdfs(study.plane_fx, study.plane_fz, out);
    write_plane_force_pdfs(study.section_fx, study.section_fz, out, "section_force_pdf");
  }
  o.grains_initial = static_cast<long long>(pile.ids.size()), o.grains_final = static_cast<long long>(grains.size());
  o.pile = pile.geometry, o.planes = so.planes;
  for (std::size_t q = 0; q < so.planes.size(); ++q) o.plane_net.push_back(study.flux.total_net(q));
  o.sections = study.section_fractions;
  // The paper: a transient up to ~1.5 t_c, then roughly constant.
  o.section_from = section_window(study.section_flux, std::max(study.sections_from, std::isfinite(o.tc) ? 1.5 * o.tc : 0.0),
                                  study.sections_from);
  o.section_down = section_means(study.section_flux, o.section_from, false);
  o.section_net = section_means(study.section_flux, o.section_from, true);
  for (std::size_t q = 0; q < study.section_fx.size(); ++q)
    o.section_fx_median.push_back(median_of(study.section_fx[q])), o.section_fz_median.push_back(median_of(study.section_fz[q]));
  return o;
}

}  // namespace lesdem::examples::barchan
