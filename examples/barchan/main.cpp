// SPDX-License-Identifier: MIT
// lesdem-barchan: the paper's CFD-DEM barchan (Alvarez & Franklin, PRE 101, 012905, 2020)
// from a conical pile poured in still water to a crescent with horns, with the
// measurements of its Section IV. Phases: (1) single-phase LES spin-up (checkpoint, reused),
// (2) pile poured in still water (coupled solver, fluid at rest), (3) turbulent field
// imposed, coupled run through lesdem::run (grains leave at the outlet, fluid periodic),
// (4) fixed bed. Presets: smoke, reduced (default), paper-case1, paper-case2, field (a
// spanwise train of reduced piles, for MPI runs). Under mpirun every phase runs over z slabs. README.md
// beside this file documents them; the measurements live in the headers beside it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "lesdem/lesdem.hpp"
#include "barchan_params.hpp"
#include "barchan_phases.hpp"
#include "bedform_output.hpp"
#include "dune_study.hpp"
#include "example_support.hpp"
#include "fixed_bed.hpp"
#include "grains_on_root.hpp"
#include "horn_grains.hpp"
#include "mpi_main.hpp"
#include "ranks.hpp"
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

// Each part takes the run's communicator last (parallel::Serial: the whole scene here).
template <class F = Fluid, class Comm = ld::parallel::Serial>
F make_fluid(const Params& p, double u_bulk, Comm comm = {}) {
  return F(make_grid(p), ld::fluid::FluidProperties{p.rho_f, p.nu}, ld::fluid::sgs::Wale{p.cw},
           ld::fluid::forcing::ConstantFlowRate{u_bulk}, {}, comm);
}

const ld::Vec3 gravity(0.0, -ld::constants::standard_gravity, 0.0);

template <class G = Grains, class Comm = ld::parallel::Serial>
G make_grains(const Params& p, Comm comm = {}) {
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
  return G(law, cfg, ld::dem::rolling::ConstantTorque{p.rolling, p.wall_rolling}, comm, p.nz);  // over ranks, the fluid's slabs
}

// The coupled scene, its fluid at rest (flow rate held at 0) for the pour.
template <class Scene, class Comm>
Scene make_scene(const Params& p, Comm comm) {
  return Scene([&] { return make_fluid<typename Scene::fluid_type>(p, 0.0, comm); }, make_grains<typename Scene::grains_type>(p, comm),
               p.choice.template coupling<typename Scene::coupling_type>(),
               ld::StepperConfig{.dem_dt = p.dem_dt, .fluid_dt = 0.0, .cfl = p.cfl, .max_fluid_dt = p.max_fluid_dt});
}

// What a run split over MPI ranks does not do yet, refused by name before anything runs.
template <class Comm>
void check_split_run(const Params& p, const ex::Ranks<Comm>& ranks) {
  if (!ranks.split()) return;
  const std::string on = " under mpirun (" + std::to_string(ranks.size()) + " ranks)";
  if (p.sleep.enabled) throw ld::Error("sleep" + on, "1", "0 (sleeping grains are not split over ranks)");
  if (!p.write_seed.empty()) throw ld::Error("write_seed" + on, p.write_seed, "empty (a flow seed is written from a one-rank run)");
}

// ---- the driver: the phases in order ----------------------------------------------------------
// Over MPI ranks (Comm parallel::Mpi) every rank runs the phases; rank 0 measures and writes
// from the grains gathered onto it each interval (examples/common/ranks.hpp), each rank
// writes its own spin-up and state files ("spinup.rank<r>of<N>.bin").
template <class Scene, class Comm = ld::parallel::Serial>
int run(const ld::io::CommandLine& cl, const Params& p, Comm comm = {}) {
  const ex::Ranks<Comm> ranks(comm);
  check_split_run(p, ranks);
  if (cl.check()) {  // --check: every part built (so every constructor checks its values), the pile filled, nothing run
    Scene sim = make_scene<Scene>(p, comm);
    make_fluid<typename Scene::fluid_type>(p, p.u_bulk, comm);
    bx::fill_pile(sim.grains(), p, true);
    return ranks.root() ? ex::parameters_checked(cl) : 0;
  }
  const double wall_start = ld::wall_seconds();
  const fs::path out = cl.out();
  std::error_code made;
  fs::create_directories(out, made);  // every rank: one may find it made by another
  if (!fs::is_directory(out)) throw ld::Error("--out", out.string(), "a directory that can be created (" + made.message() + ")");
  const bool quiet = cl.quiet() || !ranks.root(), resuming = !cl.resume().empty();
  const fs::path resume_dir = resuming ? fs::path(cl.resume()) : fs::path(), state_file = out / ranks.own_file("state.bin"),
                 pile_file = out / "pile.bin";
  const ld::ProgressOptions popt = ranks.progress({cl.quiet() ? ld::ProgressMode::quiet : ld::ProgressMode::automatic});
  const double l_drag = p.rho_p / p.rho_f * p.d;
  if (!quiet)
    std::cerr << "lesdem-barchan " << p.preset << ": " << p.nx << " x " << p.ny << " x " << p.nz << " cells, " << p.grains * p.piles
              << " grains, R = " << p.pile_radius * 1e3 << " mm, threads " << ld::max_threads() << ", ranks " << ranks.size() << "\n";
  auto make_spun_fluid = [&] { return make_fluid<typename Scene::fluid_type>(p, p.u_bulk, comm); };

  // Phase 1: the single-phase spin-up (a resumed run has imposed its own already).
  ex::SpinupResult spin;
  spin.file = p.spinup_from.empty() ? (resuming ? resume_dir : out) / ranks.own_file("spinup.bin") : ranks.own_file(p.spinup_from);
  if (!resuming) {
    ex::SpinupOptions so = bx::spinup_options(p, spin.file, popt);
    if (ranks.split()) so.agree = [&](bool yes) { return ranks.any(yes); };
    spin = ex::spin_up(make_spun_fluid, so, std::cerr, quiet);
  }
  if (!resuming && !p.write_seed.empty()) ex::write_seed_of(spin.file, p.write_seed, make_spun_fluid, std::cerr, quiet);

  // The coupled scene; a resumed run restores it and the run's record from its state.bin.
  Scene sim = make_scene<Scene>(p, comm);
  auto& grains = sim.grains();
  ex::GrainsOnRoot all(grains);  // every grain, for the root's measurements
  bx::RunRecord rec;
  std::optional<ld::io::CheckpointReader> state;
  if (resuming) {
    state.emplace(resume_dir / ranks.own_file("state.bin"));
    bx::check_resumable(*state, p);
    grains.set_sleeping(p.sleep);  // before the load, which restores who sleeps (a run may change it on resume)
    sim.load(*state);
    rec.load(*state);
    spin.wall = rec.spinup_wall, spin.u_tau = rec.spinup_u_tau, spin.time = rec.spinup_time;
    bx::copy_run_files(resume_dir, out, spin.file, out / ranks.own_file("spinup.bin"), ranks.root());
  } else {
    bx::fill_pile(grains, p, quiet);
  }
  const ld::SceneAdvice advice = ld::advise(sim, p.u_tau_guess);  // the paper: s = 2.5, Ga = 43, Im = 74, theta = 0.04 / 0.06
  ld::describe(sim, ranks.log(std::cerr, quiet));               // every rank: the grain count is a sum over them
  if (!quiet) std::cerr << "  " << advice.str() << "  L_drag = " << l_drag * 1e3 << " mm\n";

  if (!resuming) {  // Phase 2: the pour in still water; phase 3 starts with the spin-up field imposed on it
    bx::pour_and_impose(sim, all, p, rec, pile_file, spin.file, gravity, popt);
    rec.spinup_wall = spin.wall, rec.spinup_u_tau = spin.u_tau, rec.spinup_time = spin.time;
    grains.set_sleeping(p.sleep);  // the coupled phase only: the pour is the paper's, every grain simulated
  }
  if (ranks.split()) comm.barrier();  // the root's pile.bin is written before it is read

  // The measurements (the root's): the settled pile (also on resume), then the study of the coupled run.
  const bx::StudyOptions so = bx::study_options(p);
  ld::analysis::BedHeightMap pile_map(so.bed);
  std::optional<bx::InitialPile> pile;
  std::optional<bx::DuneStudy> study;
  all.refresh();
  const auto next_id = static_cast<std::size_t>(grains.particles().next_global_id());  // the same on every rank
  if (ranks.root()) {
    pile.emplace(bx::read_initial_pile(pile_file, pile_map, ld::analysis::DuneOptions{.threshold = p.threshold}, p.pile_radius, out));
    study.emplace(so, pile->ids, std::max<std::size_t>(next_id, pile->ids.size()) + 1);
    if (state) study->load(*state);
    else study->tracked_id = bx::upstream_surface_grain(*pile, pile_map, p.d, p.pile_radius);
    study->forces.snapshot(all.particles());
  }

  // Phase 3: the coupled run. lesdem::run steps the scene; its observers measure and write.
  bx::VtkFrames vtk_out(out, resuming ? sim.time() - rec.t0 : -1.0);  // the root writes the grains' frames and the lists
  std::vector<double> step_wall;
  double tc_est = study ? study->tc_estimate(p.expected_tc) : p.expected_tc, wall_mark = ld::wall_seconds();
  const double session_wall0 = ld::wall_seconds();
  const long long steps_at_start = rec.steps_coupled;
  auto t_rel = [&](const Scene& s) { return s.time() - rec.t0; };
  double session_end = -1.0;  // wall clock at the end of the coupled run
  double asleep_sum = 0.0;    // the asleep fraction summed over this session's intervals
  long long asleep_samples = 0;
  auto coupled_wall = [&] { return rec.wall_coupled + ((session_end > 0 ? session_end : ld::wall_seconds()) - session_wall0); };
  auto intervals = [&](Scene& s) {  // every coupling interval: forces, tracked grain, flux planes
    step_wall.push_back(ld::wall_seconds() - wall_mark);
    ++rec.steps_coupled;
    all.refresh();  // every rank: the root gathers
    if (study) study->interval(all.particles(), t_rel(s), s.last_dt());
    if (p.sleep.enabled) asleep_sum += static_cast<double>(grains.sleeping_count()) / static_cast<double>(std::max<std::size_t>(1, grains.size())), ++asleep_samples;
  };
  auto frames = ld::every(p.frame_dt, [&](Scene& s) {  // bed map, dune, tracks, time series
    const double u_b = s.fluid().bulk_velocity(), u_tau = std::sqrt(std::abs(s.fluid().wall_shear_stress()));  // every rank: sums over them
    if (!study) return;
    study->frame(all, t_rel(s));
    study->series.add_row({t_rel(s), t_rel(s) / tc_est, static_cast<double>(all.size()), s.last_dt(), static_cast<double>(s.substeps()),
                           u_b, u_tau, ld::wall_seconds() - wall_start});
    tc_est = study->tc_estimate(p.expected_tc);
  }, rec.next_frame);
  auto vtk = ld::every(p.vtk_dt, [&](Scene& s) { if (study) vtk_out.grains_and_bed(all, *study, t_rel(s), rec.vtk_count); }, rec.next_vtk);
  auto vtk_fluid = ld::every(p.vtk_fluid_dt, [&](Scene& s) { vtk_out.flow(s, t_rel(s), rec.vtk_fluid_count); }, rec.next_vtk_fluid);  // every rank
  ld::ProgressReporter progress(std::cerr, t_rel(sim), p.t_end, p.preset + " coupled", popt);
  auto sleep_note = [&] {  // who sleeps, and what the last check saw (for choosing thresholds)
    const auto& c = grains.sleep_check_stats();
    return "  asleep " + std::to_string(c.asleep) + " (awake: slow " + std::to_string(c.slow) + " steady " + std::to_string(c.steady) +
           " quiet " + std::to_string(c.quiet) + " ready " + std::to_string(c.ready) + " blocked " + std::to_string(c.blocked) + ")";
  };
  auto progress_line = [&](Scene& s) {
    if (quiet) return;
    const double steps_s = (rec.steps_coupled - steps_at_start) / std::max(1e-9, ld::wall_seconds() - session_wall0);
    std::string cg;
    if constexpr (Scene::fluid_type::volume_averaged) cg = "  cg " + std::to_string(s.fluid().pressure_iterations());
    progress.update(t_rel(s), s.steps(), "t/t_c = " + bx::detail::num(t_rel(s) / tc_est, "%.3f") + "  " + bx::detail::num(steps_s) + " steps/s  grains " +
                                             std::to_string(all.size()) + "  rebuilds " + std::to_string(grains.rebuild_count()) +
                                             (p.sleep.enabled ? sleep_note() : std::string()) + cg);
  };
  auto save_state = [&] {  // the whole scene, the measurements and the run's record
    rec.next_frame = frames.next, rec.next_vtk = vtk.next, rec.next_vtk_fluid = vtk_fluid.next;
    bx::save_run_state(state_file, p, sim, all, study ? &*study : nullptr, rec, coupled_wall());
  };
  auto agree = [&](bool yes) { return ranks.any(yes); };  // a wall-clock decision, every rank's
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
      intervals, frames, vtk, vtk_fluid, progress_line, ex::every_wall_minutes(p.checkpoint_minutes, save_state, agree), watchdog,
      ex::wall_time_limit(p.max_wall_minutes, wall_start, agree),
      [&](Scene&) { wall_mark = ld::wall_seconds(); });
  const bool stopped_early = !result.completed;
  if (!quiet) progress.finish(t_rel(sim), sim.steps());
  session_end = ld::wall_seconds();
  all.refresh();
  save_state();
  rec.wall_coupled = coupled_wall();
  if (!ranks.split()) ld::io::save_checkpoint(out / "fluid.bin", sim.fluid());  // the final flow alone, for comparisons (one rank)
  const double t_final = t_rel(sim);
  const double sec_per_sim_sec = t_final > 0 ? rec.wall_coupled / t_final : 0.0;  // over all sessions

  // The dune's analysis (the root): final bed, the frames while it is a dune, horn grains, PDFs.
  const bool session_stepped = rec.steps_coupled > steps_at_start;
  bx::Outcome o;
  if (study) o = bx::analyse_dune_run(*study, all, *pile, so, p, session_stepped || !resuming, quiet, out);

  // Phase 4: the fixed bed (the paper: grain density increased after 2.5 t_c), over the dune
  // the root found (every rank steps it).
  std::vector<double> geom{o.final_geom.found ? 1.0 : 0.0, o.final_geom.x_crest, o.final_geom.length, o.final_geom.centroid.z};
  if (!ranks.root()) std::fill(geom.begin(), geom.end(), 0.0);
  comm.sum_in_place(geom);  // the root's values on every rank
  ld::analysis::DuneGeometry fixed_over = o.final_geom;
  fixed_over.x_crest = geom[1], fixed_over.length = geom[2], fixed_over.centroid.z = geom[3];
  if (p.fixed_bed > 0 && geom[0] > 0 && !stopped_early)
    o.fixed = bx::run_fixed_bed(sim, bx::FixedBedOptions{.duration = p.fixed_bed, .mass_factor = p.fixed_bed_mass, .u_star = spin.u_tau,
                                                         .delta = 0.5 * p.ly, .period_x = p.recirculate ? p.lx : 0.0, .period_z = p.lz,
                                                         .label = p.preset + " fixed bed", .progress = popt},
                                fixed_over, study ? study->map : pile_map, out);

  // The summary and the report beside the paper's values, then the plots.
  o.stopped_early = stopped_early, o.t_final = t_final, o.t_end = p.t_end;
  o.advice = advice;
  o.ranks = ranks.size();
  bx::record_costs(o, sim, sec_per_sim_sec, ex::median(step_wall), ld::wall_seconds() - wall_start);  // every rank: sums over them
  o.asleep_fraction = asleep_samples > 0 ? asleep_sum / static_cast<double>(asleep_samples) : 0.0;
  if (!ranks.root()) return 0;
  const auto summary = bx::write_summary_and_report(p, bx::parameters_json(p), rec, spin, o, out);
  ex::run_python_plot("lesdem-barchan", LESDEM_BARCHAN_PLOT_SCRIPT, "'" + out.string() + "' '" + LESDEM_SCRIPTS_DIR + "'", quiet);
  if (!quiet) std::cout << summary.str() << "\n";
  return 0;
}

}  // namespace

static int run_main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "reduced", "out/barchan", "lesdem-barchan: CFD-DEM barchan dune from a conical pile (Alvarez & Franklin 2020)",
      bx::preset_list(),
      "\nkeys for --set: lx ly lz nx ny nz expansion_ratio first_cell u_bulk u_tau_guess cw cfl max_fluid_dt\n"
      "  rolling wall_rolling friction wall_friction pour_wall_friction restitution youngs d_spread dem_dt grains piles pile_radius pile_x pour_packing t_pour t_hold t_spinup t_end\n"
      "  frame_dt flux_interval vtk_dt vtk_fluid_dt bed_bin threshold checkpoint_minutes max_wall_minutes\n"
      "  expected_tc fixed_bed fixed_bed_mass seed spinup_from spinup_seed t_after_seed write_seed recirculate equations forces\n"
      "  scene (paper | cfdem) min_void_fraction drag_response (parcel | held) added_mass (full | fluid)\n"
      "  drag_velocity (interpolated | cells) coulomb_limit (spring | total)\n"
      "  sleep (0 | 1) sleep_speed wake_speed sleep_force_change quiet_time sleep_check\n",
      [](const ld::io::CommandLine& cl) {
        const Params p = bx::make_preset(cl);
        cl.check_all_used();
#if defined(LESDEM_HAS_MPI)
        const ld::parallel::Mpi world;
        if (world.size() > 1) {  // the paper's scene, or CFDEM's choices, over z slabs
          if (p.forces != "paper" || p.equations != "incompressible")
            throw ld::Error("forces / equations under mpirun (" + std::to_string(world.size()) + " ranks)", p.forces + " / " + p.equations,
                            "paper / incompressible (the other scenes run on one rank)");
          if (p.choice.scene == "cfdem") return run<BarchanCfdem::with_comm<ld::parallel::Mpi>>(cl, p, world);
          return run<Barchan::with_comm<ld::parallel::Mpi>>(cl, p, world);
        }
#endif
        if (p.forces == "paper+lift") return run<BarchanLift>(cl, p);
        if (p.choice.scene == "cfdem") return run<BarchanCfdem>(cl, p);
        return p.equations == "volume-averaged" ? run<BarchanAveraged>(cl, p) : run<Barchan>(cl, p);
      });
}

// An MPI build starts MPI around the run (examples/common/mpi_main.hpp).
int main(int argc, char** argv) { return lesdem::examples::mpi_main(argc, argv, run_main); }
