// SPDX-License-Identifier: MIT
// lesdem-barchan: the paper's CFD-DEM barchan (Alvarez & Franklin, PRE 101, 012905, 2020)
// from a conical pile poured in still water to a crescent with horns, with the
// measurements of its Section IV. Phases: (1) single-phase LES spin-up (checkpoint, reused),
// (2) pile poured in still water (coupled solver, fluid at rest), (3) turbulent field
// imposed, coupled run through lesdem::run (grains leave at the outlet, fluid periodic),
// (4) fixed bed. Presets: smoke, reduced (default), paper-case1, paper-case2. README.md
// beside this file documents them; the measurements live in the headers beside it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "lesdem/lesdem.hpp"
#include "barchan_params.hpp"
#include "barchan_pile.hpp"
#include "barchan_report.hpp"
#include "bedform_output.hpp"
#include "dune_study.hpp"
#include "example_support.hpp"
#include "fixed_bed.hpp"
#include "horn_grains.hpp"
#include "run_record.hpp"
#include "spinup.hpp"

namespace fs = std::filesystem;
namespace ld = lesdem;
namespace ex = lesdem::examples;
namespace bx = lesdem::examples::barchan;
using bx::Params;

// ---- the scene: the paper's, one alias -----------------------------------------------------
// presets::PaperBarchan spells it out: WALE LES on a two-sided geometric grid at a held flow
// rate; Hertz-Mindlin grains with a constant rolling torque; two-way coupling with the kernel
// void fraction and drag (Gidaspow), pressure gradient, viscous stress and added mass. Copy
// this file and change one policy with a rebind (with_contact, with_sgs, with_force, ...).
using Barchan = ld::presets::PaperBarchan;
using Fluid = Barchan::fluid_type;
using Grains = Barchan::grains_type;
using Grid = Fluid::grid_type;
// The same scene with the volume-averaged fluid equations (CFDEM's set; the paper writes the
// single-phase ones): `--set equations=volume-averaged`. The spin-up stays single-phase.
using BarchanAveraged = Barchan::with_equations<ld::fluid::equations::VolumeAveraged>;
// The same scene with a shear lift on every grain (absent in the paper's force set):
// `--set forces=paper+lift`, single-phase equations only.
using BarchanLift = Barchan::with_force<ld::coupling::force::SaffmanMeiLift>;
// The same scene with CFDEMcoupling's coupling choices (presets::PaperBarchanCfdem: divided
// void fraction >= 0.1, drag against the held fluid velocity, added mass's fluid part):
// `--set scene=cfdem`; each choice also alone (examples/common/coupling_choices.hpp).
using BarchanCfdem = ld::presets::PaperBarchanCfdem;

namespace {

// ---- the parts of the scene ------------------------------------------------------------------
Grid make_grid(const Params& p) {
  return Grid(p.lx, p.ly, p.lz, p.nx, p.ny, p.nz, ld::grid::GeometricStretching{p.expansion_ratio, p.first_cell});
}

template <class F = Fluid>
F make_fluid(const Params& p, double u_bulk) {
  return F(make_grid(p), ld::fluid::FluidProperties{p.rho_f, p.nu}, ld::fluid::sgs::Wale{p.cw},
           ld::fluid::forcing::ConstantFlowRate{u_bulk});
}

const ld::Vec3 gravity(0.0, -ld::constants::standard_gravity, 0.0);

Grains make_grains(const Params& p) {
  ld::dem::SystemConfig cfg;
  cfg.domain.hi = ld::Vec3(p.lx, p.ly, p.lz);
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(p.ly)};
  if (p.recirculate) {
    cfg.domain.periodic = {true, false, true};  // x and z periodic like the fluid
  } else {
    cfg.domain.periodic = {false, false, true};  // z periodic like the fluid; x open
    cfg.walls.push_back(ld::dem::PlaneWall{ld::Vec3::Zero(), ld::Vec3::UnitX(), ld::Vec3::Zero()});  // inlet: none enter or leave
    cfg.outflow = ld::dem::Outflow{true, 0, p.lx};  // free exit at the outlet
  }
  cfg.gravity = gravity;  // buoyancy comes from PressureGradient
  ld::dem::contact::HertzMindlin law;
  law.youngs_modulus = p.youngs, law.poisson_ratio = p.poisson, law.restitution = p.restitution, law.friction = p.friction;
  law.wall_friction = p.wall_friction;
  law.coulomb_limit = p.choice.limit();
  return Grains(law, cfg, ld::dem::rolling::ConstantTorque{p.rolling, p.wall_rolling});
}

// The pile's grains: a random fill of a cone with the pour's packing; what does not fit rains
// from a column above it.
void fill_pile(Grains& grains, const Params& p, bool quiet) {
  const double vp = std::numbers::pi * p.d * p.d * p.d / 6.0;
  const double h_fill = 3.0 * static_cast<double>(p.grains) * vp / (p.pour_packing * std::numbers::pi * p.pile_radius * p.pile_radius);
  const bx::Cone cone{ld::Vec3(p.pile_x, 0.0, 0.5 * p.lz), p.pile_radius, std::min(h_fill, 0.9 * p.ly)};
  const ld::dem::insertion::Diameters diameters{p.d * (1.0 - p.d_spread), p.d * (1.0 + p.d_spread)};
  const auto n = static_cast<std::size_t>(p.grains);
  auto spheres = ld::dem::insertion::random_fill(cone, n, diameters, static_cast<std::uint64_t>(p.seed), {}, 200000);
  if (spheres.size() < n) {
    const ld::dem::insertion::Cylinder col{ld::Vec3(p.pile_x, 0.0, 0.5 * p.lz), 0.6 * p.pile_radius, cone.height, 0.95 * p.ly};
    auto more = ld::dem::insertion::random_fill(col, n - spheres.size(), diameters, static_cast<std::uint64_t>(p.seed + 1), spheres, 200000);
    spheres.insert(spheres.end(), more.begin(), more.end());
  }
  for (const auto& s : spheres) grains.add_grain(s.centre, s.radius, p.rho_p);
  if (!quiet) std::cerr << "lesdem-barchan: " << grains.size() << " grains in a cone fill " << cone.height * 1e3 << " mm high\n";
}

std::string fmt(double v, const char* f = "%.4g") { return bx::detail::num(v, f); }

// A run resumed into another directory takes its pile and (when it has one) its spin-up along.
void copy_run_files(const fs::path& from, const fs::path& to, const fs::path& spinup) {
  if (from == to) return;
  if (!fs::exists(from / "pile.bin"))
    throw ld::Error("--resume " + from.string(), "no pile.bin", "the directory of a coupled lesdem-barchan run");
  if (fs::exists(spinup)) fs::copy_file(spinup, to / "spinup.bin", fs::copy_options::overwrite_existing);
  fs::copy_file(from / "pile.bin", to / "pile.bin", fs::copy_options::overwrite_existing);
}

// Steps `sim` through lesdem::run for `duration` s of its time with a progress line.
template <class Scene, class Extra>
void run_phase(Scene& sim, double duration, const std::string& label, const ld::ProgressOptions& popt, Extra extra) {
  const double t0 = sim.time();
  ld::ProgressReporter progress(std::cerr, 0.0, duration, label, popt);
  ld::run(sim, t0 + duration, [](auto&, const std::string&) {}, [&](Scene& s) { progress.update(s.time() - t0, s.steps(), extra(s)); });
  progress.finish(sim.time() - t0, sim.steps(), extra(sim));
}

// ---- the driver: the phases in order ----------------------------------------------------------
template <class Scene>
int run(const ld::io::CommandLine& cl, const Params& p) {
  const double wall_start = ld::wall_seconds();
  const fs::path out = cl.out();
  fs::create_directories(out);
  const bool quiet = cl.quiet(), resuming = !cl.resume().empty();
  const fs::path resume_dir = resuming ? fs::path(cl.resume()) : fs::path(), state_file = out / "state.bin", pile_file = out / "pile.bin";
  const ld::ProgressOptions popt{quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic};
  const double l_drag = p.rho_p / p.rho_f * p.d;
  if (!quiet)
    std::cerr << "lesdem-barchan " << p.preset << ": " << p.nx << " x " << p.ny << " x " << p.nz << " cells, " << p.grains
              << " grains, R = " << p.pile_radius * 1e3 << " mm, threads " << ld::max_threads() << "\n";

  // Phase 1: the single-phase spin-up (a resumed run has imposed its own already).
  ex::SpinupResult spin;
  spin.file = p.spinup_from.empty() ? (resuming ? resume_dir : out) / "spinup.bin" : fs::path(p.spinup_from);
  if (!resuming)
    spin = ex::spin_up([&] { return make_fluid(p, p.u_bulk); },
                       ex::SpinupOptions{.file = spin.file, .file_given = !p.spinup_from.empty(), .t_end = p.t_spinup,
                                         .u_bulk = p.u_bulk, .u_tau_guess = p.u_tau_guess, .seed = static_cast<std::uint64_t>(p.seed),
                                         .cfl = p.cfl, .max_fluid_dt = p.max_fluid_dt, .checkpoint_minutes = p.checkpoint_minutes,
                                         .seed_file = p.spinup_seed, .t_after_seed = p.t_after_seed,
                                         .label = p.preset, .progress = popt},
                       std::cerr, quiet);
  if (!resuming && !p.write_seed.empty()) {
    auto flow = make_fluid(p, p.u_bulk);
    ld::io::load_checkpoint(spin.file, flow);
    ld::io::write_flow_seed(p.write_seed, flow);
    if (!quiet) std::cerr << "lesdem-barchan: wrote the flow seed " << p.write_seed << " (t = " << flow.time() << " s)\n";
  }

  // The coupled scene, its fluid at rest (flow rate held at 0) for the pour; a resumed run
  // restores the whole scene and the run's record from its state.bin.
  Scene sim([&] { return make_fluid<typename Scene::fluid_type>(p, 0.0); }, make_grains(p),
            p.choice.template coupling<typename Scene::coupling_type>(), ld::StepperConfig{.dem_dt = p.dem_dt, .fluid_dt = 0.0, .cfl = p.cfl, .max_fluid_dt = p.max_fluid_dt});
  Grains& grains = sim.grains();
  bx::RunRecord rec;
  std::optional<ld::io::CheckpointReader> state;
  if (resuming) {
    state.emplace(resume_dir / "state.bin");
    bx::check_resumable(*state, p);
    sim.load(*state);
    rec.load(*state);
    spin.wall = rec.spinup_wall, spin.u_tau = rec.spinup_u_tau, spin.time = rec.spinup_time;
    copy_run_files(resume_dir, out, spin.file);
  } else {
    fill_pile(grains, p, quiet);
  }
  const ld::SceneAdvice advice = ld::advise(sim, p.u_tau_guess);  // the paper: s = 2.5, Ga = 43, Im = 74, theta = 0.04 / 0.06
  if (!quiet) ld::describe(sim, std::cerr), std::cerr << "  " << advice.str() << "  L_drag = " << l_drag * 1e3 << " mm\n";

  if (!resuming) {
    // Phase 2: the pour in still water, with the pour's own floor friction when one is set.
    const double w0 = ld::wall_seconds();
    const auto flow_law = grains.law();
    auto pour_law = flow_law;
    if (p.pour_wall_friction >= 0) pour_law.wall_friction = p.pour_wall_friction, grains.set_law(pour_law);
    run_phase(sim, p.t_pour, p.preset + " pour", popt, [&](Scene&) { return "max speed " + fmt(grains.max_speed()) + " m/s"; });
    rec.pour_wall = ld::wall_seconds() - w0;
    ld::io::CheckpointWriter w;
    bx::save_grains(w, "pile", grains);
    w.write(pile_file);
    // Phase 3 starts: the spin-up field replaces the still water.
    grains.set_law(flow_law);
    ld::io::load_checkpoint(spin.file, sim.fluid());
    if (p.t_hold > 0) {  // the pile held in place while the imposed field adjusts to it, then released at rest
      const double w1 = ld::wall_seconds();
      const ld::analysis::DisplacementSince frozen(grains.particles());
      ex::scale_grain_inertia(grains, p.fixed_bed_mass);
      grains.set_gravity(ld::Vec3::Zero());
      run_phase(sim, p.t_hold, p.preset + " hold", popt, [](Scene&) { return std::string("pile held"); });
      rec.hold_disp = frozen.max_displacement(grains.particles(), p.recirculate ? p.lx : 0.0, p.lz);
      ex::scale_grain_inertia(grains, 1.0 / p.fixed_bed_mass);
      grains.set_gravity(gravity);
      rec.hold_wall = ld::wall_seconds() - w1;
    }
    rec.t0 = sim.time(), rec.next_frame = rec.next_vtk = rec.next_vtk_fluid = rec.t0;
    rec.spinup_wall = spin.wall, rec.spinup_u_tau = spin.u_tau, rec.spinup_time = spin.time;
  }

  // The measurements: the settled pile (also on resume), then the study of the coupled run.
  bx::StudyOptions so{.bed = ex::bed_grid(p.lx, p.lz, p.bed_bin), .threshold = p.threshold, .bed_bin = p.bed_bin, .planes = {},
                      .flux_interval = p.flux_interval, .lx = p.recirculate ? p.lx : 0.0, .lx_outlet = p.lx};
  for (double f : {-0.5, 0.0, 0.5, 1.0}) so.planes.push_back(p.pile_x + f * p.pile_radius);
  ld::analysis::BedHeightMap pile_map(so.bed);
  const bx::InitialPile pile = bx::read_initial_pile(pile_file, pile_map, ld::analysis::DuneOptions{.threshold = p.threshold}, p.pile_radius, out);
  bx::DuneStudy study(so, pile.ids, std::max<std::size_t>(grains.particles().next_global_id(), pile.ids.size()) + 1);
  if (state) study.load(*state);
  else study.tracked_id = bx::upstream_surface_grain(pile, pile_map, p.d, p.pile_radius);
  study.forces.snapshot(grains.particles());

  // Phase 3: the coupled run. lesdem::run steps the scene; its observers measure and write.
  ld::io::PvdCollection pvd_grains(out / "grains.pvd"), pvd_bed(out / "bed.pvd"), pvd_fluid(out / "fluid.pvd");
  if (resuming) for (auto* pvd : {&pvd_grains, &pvd_bed, &pvd_fluid}) pvd->resume(sim.time() - rec.t0);
  std::vector<double> step_wall;
  double tc_est = study.tc_estimate(p.expected_tc), wall_mark = ld::wall_seconds();
  const double session_wall0 = ld::wall_seconds();
  const long long steps_at_start = rec.steps_coupled;
  auto t_rel = [&](const Scene& s) { return s.time() - rec.t0; };
  double session_end = -1.0;  // wall clock at the end of the coupled run
  auto coupled_wall = [&] { return rec.wall_coupled + ((session_end > 0 ? session_end : ld::wall_seconds()) - session_wall0); };
  auto intervals = [&](Scene& s) {  // every coupling interval: forces, tracked grain, flux planes
    step_wall.push_back(ld::wall_seconds() - wall_mark);
    ++rec.steps_coupled;
    study.interval(grains.particles(), t_rel(s), s.last_dt());
  };
  auto frames = ld::every(p.frame_dt, [&](Scene& s) {  // bed map, dune, tracks, time series
    study.frame(grains, t_rel(s));
    study.series.add_row({t_rel(s), t_rel(s) / tc_est, static_cast<double>(grains.size()), s.last_dt(), static_cast<double>(s.substeps()),
                          s.fluid().bulk_velocity(), std::sqrt(std::abs(s.fluid().wall_shear_stress())), ld::wall_seconds() - wall_start});
    tc_est = study.tc_estimate(p.expected_tc);
  }, rec.next_frame);
  auto vtk = ld::every(p.vtk_dt, [&](Scene& s) {  // grains and bed frames
    const std::string g = "grains_" + std::to_string(rec.vtk_count) + ".vtp", b = "bed_" + std::to_string(rec.vtk_count) + ".vti";
    ex::write_grains_vtp(out / g, grains, study.forces);
    ex::build_bed(study.map, grains);
    ld::analysis::write_vti(out / b, study.map);
    pvd_grains.add(t_rel(s), g), pvd_grains.write(), pvd_bed.add(t_rel(s), b), pvd_bed.write();
    ++rec.vtk_count;
  }, rec.next_vtk);
  auto vtk_fluid = ld::every(p.vtk_fluid_dt, [&](Scene& s) {  // flow frames with the void fraction
    const std::string f = "fluid_" + std::to_string(rec.vtk_fluid_count++) + ".vtr";
    ex::write_fluid_vtr(out / f, s.fluid(), &s.coupling().void_fraction().eps);
    pvd_fluid.add(t_rel(s), f), pvd_fluid.write();
  }, rec.next_vtk_fluid);
  ld::ProgressReporter progress(std::cerr, t_rel(sim), p.t_end, p.preset + " coupled", popt);
  auto progress_line = [&](Scene& s) {
    const double steps_s = (rec.steps_coupled - steps_at_start) / std::max(1e-9, ld::wall_seconds() - session_wall0);
    std::string cg;
    if constexpr (Scene::fluid_type::volume_averaged) cg = "  cg " + std::to_string(s.fluid().pressure_iterations());
    progress.update(t_rel(s), s.steps(), "t/t_c = " + fmt(t_rel(s) / tc_est, "%.3f") + "  " + fmt(steps_s, "%.3g") + " steps/s  grains " +
                                             std::to_string(grains.size()) + "  rebuilds " + std::to_string(grains.rebuild_count()) + cg);
  };
  auto save_state = [&] {  // the whole scene, the measurements and the run's record
    ld::io::CheckpointWriter w;
    w.put("barchan/preset", p.preset);
    w.put("barchan/recirculate", static_cast<std::int64_t>(p.recirculate ? 1 : 0));
    w.put("barchan/equations", p.equations);
    w.put("barchan/forces", p.forces);
    w.put("barchan/coupling", p.choice.describe());
    bx::save_grains(w, "grains", grains);  // the grains' public state, for scripts
    sim.save(w);
    study.save(w);
    rec.next_frame = frames.next, rec.next_vtk = vtk.next, rec.next_vtk_fluid = vtk_fluid.next;
    rec.save(w, coupled_wall());
    w.write(state_file);
  };
  double next_ckpt = session_wall0 + 60.0 * (p.checkpoint_minutes > 0 ? p.checkpoint_minutes : 1e12);
  auto checkpoints = [&](Scene&) {
    if (ld::wall_seconds() > next_ckpt) save_state(), next_ckpt += 60.0 * p.checkpoint_minutes;
  };
  auto wall_limit = [&](Scene&) {
    if (p.max_wall_minutes > 0 && ld::wall_seconds() - wall_start > 60.0 * p.max_wall_minutes)
      throw ld::RunStopped("max_wall_minutes = " + fmt(p.max_wall_minutes) + " reached");
  };
  // Stops a run that has blown up (non-finite fields or grains, CFL far above the step's,
  // grains deep in each other), naming where; its limits are not the step's own.
  ld::Watchdog watchdog({.max_cfl = 2.0, .max_overlap_ratio = 0.1, .every = 100});
  sim.timers().reset();
  wall_mark = ld::wall_seconds();
  const ld::RunResult result = ld::run(
      sim, rec.t0 + p.t_end,
      [&](Scene&, const std::string& why) {
        if (!quiet) std::cerr << "lesdem-barchan: " << why << "; state saved\n";
      },
      intervals, frames, vtk, vtk_fluid, progress_line, checkpoints, watchdog, wall_limit,
      [&](Scene&) { wall_mark = ld::wall_seconds(); });
  const bool stopped_early = !result.completed;
  progress.finish(t_rel(sim), sim.steps());
  session_end = ld::wall_seconds();
  save_state();
  rec.wall_coupled = coupled_wall();
  ld::io::save_checkpoint(out / "fluid.bin", sim.fluid());  // the final flow alone, for comparisons
  const double t_final = t_rel(sim);
  const double sec_per_sim_sec = t_final > 0 ? rec.wall_coupled / t_final : 0.0;  // over all sessions

  // The dune's analysis: final bed, the frames while it is a dune, horn grains, PDFs.
  bx::Outcome o;
  ex::build_bed(study.map, grains);
  o.final_geom = ld::analysis::measure_dune(study.map, study.dune);
  ld::analysis::write_vti(out / "bed_final.vti", study.map);
  o.t_dissolved = bx::truncate_at_dissolution(study.tracker);
  if (std::isfinite(o.t_dissolved) && !quiet)
    std::cerr << "lesdem-barchan: the dune kept less than half its volume from t = " << o.t_dissolved
              << " s on; the shape analysis uses the frames before\n";
  o.ts = study.tracker.timescales();
  o.tc = std::isfinite(o.ts.t_c) && o.ts.t_c > 0 ? o.ts.t_c : std::numeric_limits<double>::quiet_NaN();
  bx::write_dune_tables(study.tracker, o.tc, l_drag, out);
  // The per-session series (tracked grain, plane forces, steps) are not in the checkpoint: a
  // --resume that steps rewrites them; one that only analyses keeps the earlier files.
  const bool session_stepped = rec.steps_coupled > steps_at_start;
  if (session_stepped || !resuming) {
    study.series.write(out / "timeseries.csv");
    study.force_series.write(out / "tracked_grain_force.csv");
  }
  study.flux.table().write(out / "flux.csv");
  o.horns = bx::analyse_horn_grains(study.tracker, study.tracks, pile.ids, pile.xyz, so.bed, study.dune,
                                    bx::HornOptions{.grain_radius = 0.5 * p.d, .pile_radius = p.pile_radius, .drag_length = l_drag,
                                                    .lz = p.lz, .lx = p.recirculate ? p.lx : 0.0}, out);
  if (session_stepped || !resuming) bx::write_plane_force_pdfs(study.plane_fx, study.plane_fz, out);

  // Phase 4: the fixed bed (the paper: grain density increased after 2.5 t_c).
  if (p.fixed_bed > 0 && o.final_geom.found && !stopped_early)
    o.fixed = bx::run_fixed_bed(sim, bx::FixedBedOptions{.duration = p.fixed_bed, .mass_factor = p.fixed_bed_mass, .u_star = spin.u_tau,
                                                         .delta = 0.5 * p.ly, .period_x = p.recirculate ? p.lx : 0.0, .period_z = p.lz,
                                                         .label = p.preset + " fixed bed", .progress = popt},
                                o.final_geom, study.map, out);

  // The summary and the report beside the paper's values, then the plots.
  o.grains_initial = static_cast<long long>(pile.ids.size()), o.grains_final = static_cast<long long>(grains.size());
  o.stopped_early = stopped_early, o.t_final = t_final, o.t_end = p.t_end, o.pile = pile.geometry, o.planes = so.planes;
  for (std::size_t q = 0; q < so.planes.size(); ++q) o.plane_net.push_back(study.flux.total_net(q));
  o.tau_final = sim.fluid().wall_shear_stress(), o.u_tau_final = std::sqrt(std::abs(o.tau_final));
  o.u_bulk_final = sim.fluid().bulk_velocity();
  o.sec_per_sim_sec = sec_per_sim_sec, o.median_step = ex::median(step_wall), o.session_wall = ld::wall_seconds() - wall_start;
  o.dem_rebuilds = grains.rebuild_count(), o.dem_rebuild_seconds = grains.rebuild_seconds(), o.advice = advice;
  for (const auto& ph : sim.timers().phases()) o.timers.emplace_back(ph.name, ph.seconds);
  for (const auto& ph : sim.fluid().timers().phases()) o.timers.emplace_back("fluid_" + ph.name, ph.seconds);
  const auto summary = bx::write_summary_and_report(p, bx::parameters_json(p), rec, spin, o, out);
  ex::run_python_plot("lesdem-barchan", LESDEM_BARCHAN_PLOT_SCRIPT, "'" + out.string() + "' '" + LESDEM_SCRIPTS_DIR + "'", quiet);
  if (!quiet) std::cout << summary.str() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "reduced", "out/barchan", "lesdem-barchan: CFD-DEM barchan dune from a conical pile (Alvarez & Franklin 2020)",
      bx::preset_list(),
      "\nkeys for --set: lx ly lz nx ny nz expansion_ratio first_cell u_bulk u_tau_guess cw cfl max_fluid_dt\n"
      "  rolling wall_rolling friction wall_friction pour_wall_friction restitution youngs d_spread dem_dt grains pile_radius pile_x pour_packing t_pour t_hold t_spinup t_end\n"
      "  frame_dt flux_interval vtk_dt vtk_fluid_dt bed_bin threshold checkpoint_minutes max_wall_minutes\n"
      "  expected_tc fixed_bed fixed_bed_mass seed spinup_from spinup_seed t_after_seed write_seed recirculate equations forces\n"
      "  scene (paper | cfdem) min_void_fraction drag_response (parcel | held) added_mass (full | fluid)\n"
      "  drag_velocity (interpolated | cells) coulomb_limit (spring | total)\n",
      [](const ld::io::CommandLine& cl) {
        const Params p = bx::make_preset(cl);
        cl.check_all_used();
        if (p.forces == "paper+lift") return run<BarchanLift>(cl, p);
        if (p.choice.scene == "cfdem") return run<BarchanCfdem>(cl, p);
        return p.equations == "volume-averaged" ? run<BarchanAveraged>(cl, p) : run<Barchan>(cl, p);
      });
}
