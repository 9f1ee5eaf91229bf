// SPDX-License-Identifier: MIT
// lesdem-bedload: the bed-load flux of the barchan scene over a flat, periodic bed of the
// paper's grains. A layer of grains is poured on the floor of a small channel in still water,
// the turbulent flow is imposed over it with the grains held (so the flow adapts to the bed),
// then the grains are released and their volumetric flux q and the bed shear stress are
// measured. q* = q / sqrt((s - 1) g d^3) against the bed's Shields number is the transport
// law of the model, compared with the empirical laws (analysis/bed_load.hpp): the rate that
// sets a barchan's celerity, isolated from the dune. Presets: smoke (seconds, the test
// suite), study (one point of the law: `--set u_bulk=...`; scripts/bedload_study sweeps).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "lesdem/lesdem.hpp"
#include "lesdem/analysis/bed_load.hpp"
#include "coupling_choices.hpp"
#include "example_support.hpp"
#include "key_ranges.hpp"
#include "phases.hpp"

namespace fs = std::filesystem;
namespace ld = lesdem;
namespace bl = lesdem::analysis::bedload;
namespace ex = lesdem::examples;

// ---- the scene: the barchan example's, the paper's (include/lesdem/presets.hpp) ------------
using Scene = ld::presets::PaperBarchan;
using Grid = Scene::fluid_type::grid_type;
using Fluid = Scene::fluid_type;
using Grains = Scene::grains_type;
// The same scene with a shear lift on every grain: `--set forces=paper+lift`.
using SceneLift = Scene::with_force<ld::coupling::force::SaffmanMeiLift>;
// The same scene with another void-fraction method: `--set void_fraction=centre|divided`
// (divided is presets::PaperBarchanCfdem's type; its other choices are runtime parameters).
using SceneCentre = Scene::with_coupling<ld::coupling::TwoWay<ld::coupling::voidfraction::Centre, ld::presets::PaperForces>>;
using SceneDivided = ld::presets::PaperBarchanCfdem;

namespace {

struct Params {
  std::string preset;
  // channel, m: a minimal channel (L_x+ ~ 340, L_z+ ~ 170 at u* = 0.017 m/s) over the bed
  double lx = 0.02, ly = 0.026, lz = 0.01;
  int nx = 16, ny = 48, nz = 16;
  double first_cell = 5e-5;
  double u_bulk = 0.27, u_tau_guess = 0.017;  // m/s
  double nu = 1e-6, rho_f = 1000.0;
  double cw = 0.325, cfl = 0.5, max_fluid_dt = 2e-3;
  // grains: the barchan example's (the paper's Table I plus its rolling resistance)
  double d = 0.5e-3, rho_p = 2500.0, youngs = 5e6, poisson = 0.45, restitution = 0.1, friction = 0.6;
  double rolling = 0.05;
  double dem_dt = 5e-6;
  double bed_depth = 2e-3;      // m, settled bed (at solid fraction 0.6)
  double pour_packing = 0.3;    // solid fraction of the random fill before settling
  // phases, s
  double t_pour = 0.2, t_hold = 3.0, t_run = 4.0, t_skip = 1.0;  // t_skip: transient after release, not averaged
  double frame_dt = 0.01;
  long long seed = 2020;
  std::string forces = "paper";  // or "paper+lift"
  ld::examples::CouplingChoices choice;  // scene, void fraction, drag response, added mass, Coulomb limit
};

std::vector<std::pair<std::string, std::string>> preset_list() {
  return {{"smoke", "8 x 16 x 8 cells, ~500 grains, hundredths of a second per phase: the ctest end-to-end run"},
          {"study", "0.02 x 0.026 x 0.01 m channel, 16 x 48 x 16 cells, 2 mm bed (~3,700 grains), 3 s hold, 4 s run, the last 3 averaged (default)"}};
}

Params make_preset(const ld::io::CommandLine& cl) {
  Params p;
  p.preset = cl.preset();
  if (p.preset == "smoke") {
    p.lx = 0.008, p.ly = 0.012, p.lz = 0.005, p.nx = 8, p.ny = 16, p.nz = 8, p.first_cell = 2e-4;
    p.bed_depth = 1.5e-3;
    p.t_pour = 0.02, p.t_hold = 0.01, p.t_run = 0.03, p.t_skip = 0.01, p.frame_dt = 0.005;
  } else if (p.preset != "study") {
    throw ld::Error("--preset", p.preset, "smoke, study");
  }
  p.choice = ld::examples::CouplingChoices::read(cl, true);
  if (p.choice.scene == "cfdem") p.rolling = 0.0;  // LIGGGHTS' default, and the paper's input: none
  namespace kr = ex::key_range;  // every key read with the range it accepts
  auto D = [&](const char* k, double& v, const ex::KeyRange& r) { ex::read_key(cl, k, v, r); };
  auto I = [&](const char* k, int& v) { ex::read_key(cl, k, v, 1, 4096); };
  D("lx", p.lx, kr::length), D("ly", p.ly, kr::length), D("lz", p.lz, kr::length), I("nx", p.nx), I("ny", p.ny), I("nz", p.nz);
  D("first_cell", p.first_cell, kr::positive), D("u_bulk", p.u_bulk, kr::bulk_velocity), D("u_tau_guess", p.u_tau_guess, kr::friction_velocity);
  D("cw", p.cw, kr::non_negative), D("cfl", p.cfl, kr::cfl), D("max_fluid_dt", p.max_fluid_dt, kr::fluid_step);
  D("rolling", p.rolling, kr::coefficient), D("friction", p.friction, kr::coefficient), D("restitution", p.restitution, kr::positive);
  D("youngs", p.youngs, kr::youngs_modulus), D("dem_dt", p.dem_dt, kr::dem_step), D("bed_depth", p.bed_depth, kr::positive);
  D("pour_packing", p.pour_packing, kr::fill_packing), D("t_pour", p.t_pour, kr::duration), D("t_hold", p.t_hold, kr::duration);
  D("t_run", p.t_run, kr::positive_duration), D("t_skip", p.t_skip, kr::non_negative), D("frame_dt", p.frame_dt, kr::output_interval);
  p.seed = cl.get_int("seed", p.seed);
  p.forces = cl.get_string("forces", p.forces);
  if (p.forces != "paper" && p.forces != "paper+lift") throw ld::Error("--set forces", p.forces, "paper, paper+lift");
  if (p.forces == "paper+lift" && p.choice.void_fraction != "kernel")
    throw ld::Error("--set void_fraction", p.choice.void_fraction, "kernel (with forces=paper+lift)");
  ld::require_in_range("bed_depth", p.bed_depth, 2.0 * p.d, 0.4 * p.ly);
  if (!(p.t_skip < p.t_run))  // the transient skipped must leave some of the run to average
    throw ld::Error("t_skip, t_run", ld::detail::to_text(p.t_skip) + ", " + ld::detail::to_text(p.t_run), "t_skip < t_run");
  return p;
}

const ld::Vec3 gravity(0.0, -ld::constants::standard_gravity, 0.0);

Grains make_grains(const Params& p) {
  ld::dem::SystemConfig cfg;
  cfg.domain.lo = ld::Vec3::Zero();
  cfg.domain.hi = ld::Vec3(p.lx, p.ly, p.lz);
  cfg.domain.periodic = {true, false, true};  // a flat bed without ends, periodic like the fluid
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(p.ly)};
  cfg.gravity = gravity;  // buoyancy comes from PressureGradient
  ld::dem::contact::HertzMindlin law;
  law.youngs_modulus = p.youngs, law.poisson_ratio = p.poisson, law.restitution = p.restitution, law.friction = p.friction;
  law.coulomb_limit = p.choice.limit();
  return Grains(law, cfg, ld::dem::rolling::ConstantTorque{p.rolling, -1.0});
}

// The run's phases end at their time; nothing stops them early.
const auto no_stop = [](auto&, const std::string&) {};
// The DEM's neighbour-list builds so far, for the progress line.
std::string rebuilds(const Grains& g) { return "  rebuilds " + std::to_string(g.rebuild_count()); }

struct Frame {
  double q = 0, h_bed = 0, tau_bed = 0, moving = 0;
};

// The measurements of one frame. The bed's total shear stress follows from the x-momentum of
// the fluid above the bed surface h: the driving pressure gradient G over (L_y - h) minus what
// the lid takes, tau(h) = G (L_y - h) - tau_lid (instantaneous here; only its time mean is a
// stress). The surface is where the solid fraction falls to half the bed's bulk value.
template <class Sim>
Frame measure(const Sim& sim, const Params& p, double phi_bulk) {
  const auto& pa = sim.grains().particles();
  const std::size_t n = pa.size();
  const double area = p.lx * p.lz;
  const std::span<const double> x(pa.template data<ld::dem::field::Position>(), 3 * n),
      v(pa.template data<ld::dem::field::Velocity>(), 3 * n), r(pa.template data<ld::dem::field::Radius>(), n);
  Frame f;
  f.q = ld::analysis::volume_flux(v, r, area, 0);
  const ld::analysis::SolidFractionProfile prof(x, r, area, p.d / 20.0, static_cast<std::size_t>(std::ceil(p.ly / (p.d / 20.0))));
  f.h_bed = prof.surface(phi_bulk);
  f.tau_bed = sim.fluid().driving_acceleration() * (p.ly - f.h_bed) - sim.fluid().wall_shear_stress(ld::fluid::ChannelWall::top);
  const double v_moving = 0.1 * std::sqrt((p.rho_p / p.rho_f - 1.0) * ld::constants::standard_gravity * p.d);
  for (std::size_t i = 0; i < n; ++i) f.moving += v[3 * i] > v_moving ? 1.0 : 0.0;
  return f;
}

template <class Sim>
int run(const ld::io::CommandLine& cl, const Params& p) {
  const double wall0 = ld::wall_seconds();
  const fs::path out = cl.out();
  const bool quiet = cl.quiet();
  const ld::ProgressOptions popt{quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic};
  const double s = p.rho_p / p.rho_f, g0 = ld::constants::standard_gravity;
  const double galileo = std::sqrt((s - 1.0) * g0 * p.d * p.d * p.d) / p.nu;

  Grid grid(p.lx, p.ly, p.lz, p.nx, p.ny, p.nz, ld::grid::GeometricStretching{0.0, p.first_cell});
  Sim sim([&] { return Fluid(grid, ld::fluid::FluidProperties{p.rho_f, p.nu}, ld::fluid::sgs::Wale{p.cw},
                             ld::fluid::forcing::ConstantFlowRate{0.0}); },
            make_grains(p), p.choice.template coupling<typename Sim::coupling_type>(),
            ld::StepperConfig{.dem_dt = p.dem_dt, .fluid_dt = 0.0, .cfl = p.cfl, .max_fluid_dt = p.max_fluid_dt});
  Grains& grains = sim.grains();

  // 1. The bed: a random fill of the layer, settled in still water.
  const double vp = std::numbers::pi * p.d * p.d * p.d / 6.0;
  const double n_bed = 0.6 * p.lx * p.lz * p.bed_depth / vp;
  if (n_bed > 1e7) throw ld::Error("bed_depth", ld::detail::to_text(p.bed_depth), "a bed of at most 1e7 grains in lx x lz");
  const auto n_grains = static_cast<std::size_t>(std::lround(n_bed));
  const double h_fill = std::min(p.bed_depth * 0.6 / p.pour_packing, 0.8 * p.ly);
  const auto spheres = ld::dem::insertion::random_fill(
      ld::dem::insertion::Box{ld::Vec3::Zero(), ld::Vec3(p.lx, h_fill, p.lz)}, n_grains,
      ld::dem::insertion::Diameters{p.d, p.d}, static_cast<std::uint64_t>(p.seed), {}, 5000000);
  if (spheres.size() < n_grains)
    throw ld::Error("pour_packing", ld::detail::to_text(p.pour_packing), "a fill the random insertion reaches (lower it)");
  for (const auto& sp : spheres) grains.add_grain(sp.centre, sp.radius, p.rho_p);
  if (cl.check()) return ex::parameters_checked(cl);  // --check: the scene built and filled, nothing run or written
  fs::create_directories(out);
  ex::run_phase(sim, p.t_pour, p.preset + " pour", popt, [&](Sim&) { return "max speed " + std::to_string(grains.max_speed()) + " m/s" + rebuilds(grains); });
  const auto& pa = grains.particles();
  const std::size_t n = pa.size();
  const ld::analysis::SolidFractionProfile settled(std::span<const double>(pa.data<ld::dem::field::Position>(), 3 * n),
                                                   std::span<const double>(pa.data<ld::dem::field::Radius>(), n), p.lx * p.lz,
                                                   p.d / 20.0, static_cast<std::size_t>(std::ceil(p.ly / (p.d / 20.0))));
  const double phi_bulk = settled.mean(p.d, std::max(1.5 * p.d, 0.5 * p.bed_depth));
  const double h0 = settled.surface(phi_bulk);

  // 2. The flow imposed over the held bed, at the target bulk velocity.
  sim.fluid().set_turbulent(p.u_bulk, p.u_tau_guess, 0.15, static_cast<std::uint64_t>(p.seed));
  sim.fluid().set_target_bulk_velocity(p.u_bulk);
  ex::hold_grains(sim, p.t_hold, 1e5, gravity, p.preset + " hold", popt, [&](Sim& sm) {
    return "bed held, u_b " + std::to_string(sm.fluid().bulk_velocity()) + ", max |u| " + std::to_string(sm.fluid().max_velocity()) +
           ", max grain speed " + std::to_string(grains.max_speed()) + rebuilds(grains);
  });

  // 3. Released: the flux and the bed stress, one frame every frame_dt.
  const double t0 = sim.fluid().time(), w_run = ld::wall_seconds();
  // The largest share of the grains' volume the eps clamp removed in a frame (0: never clamped).
  double clamped = 0.0;
  const double grain_volume = static_cast<double>(n) * std::numbers::pi * p.d * p.d * p.d / 6.0;
  ld::io::CsvTable series({"t", "q", "q_star", "h_bed", "tau_bed", "theta_bed", "moving_fraction", "u_bulk", "lid_tau"});
  std::vector<double> qs, taus, movs;
  ld::ProgressReporter pr(std::cerr, 0.0, p.t_run, p.preset + " run", popt);
  ld::run(sim, t0 + p.t_run, no_stop, ld::every(p.frame_dt, [&](Sim& sm) {  // one frame every frame_dt
    const double t = sm.time() - t0;
    const Frame f = measure(sm, p, phi_bulk);
    if (!std::isfinite(f.q)) throw ld::Error("bed-load flux", "not finite", "a stable run (lower cfl or dem_dt)");
    series.add_row({t, f.q, bl::einstein_number(f.q, s, g0, p.d), f.h_bed, f.tau_bed, bl::shields_number(f.tau_bed, s, g0, p.d),
                    f.moving / static_cast<double>(n), sm.fluid().bulk_velocity(), sm.fluid().wall_shear_stress(ld::fluid::ChannelWall::top)});
    if (t >= p.t_skip) qs.push_back(f.q), taus.push_back(f.tau_bed), movs.push_back(f.moving / static_cast<double>(n));
    clamped = std::max(clamped, sm.coupling().void_fraction().clamped_volume / grain_volume);
    pr.update(t, sm.steps(), "q* " + std::to_string(bl::einstein_number(f.q, s, g0, p.d)) + rebuilds(grains));
  }, t0));
  pr.finish(sim.fluid().time() - t0, sim.steps());
  const double run_wall = ld::wall_seconds() - w_run;
  series.write(out / "bedload_timeseries.csv");

  namespace st = ld::analysis;
  const double q = st::mean_std(qs).mean, tau = st::mean_std(taus).mean;
  const double theta = bl::shields_number(tau, s, g0, p.d), qstar = bl::einstein_number(q, s, g0, p.d);
  const double theta_c = bl::threshold_soulsby(galileo);
  ld::io::JsonObject j;
  j.set("preset", p.preset.c_str()).set("forces", p.forces.c_str()).set("grains", n).set("u_bulk", p.u_bulk).set("galileo", galileo);
  j.set("scene", p.choice.scene.c_str()).set("void_fraction", p.choice.void_fraction.c_str());
  j.set("min_void_fraction", p.choice.min_void_fraction).set("drag_response", p.choice.drag_response.c_str());
  j.set("drag_velocity", p.choice.drag_velocity.c_str()).set("added_mass", p.choice.added_mass.c_str()).set("coulomb_limit", p.choice.coulomb_limit.c_str());
  j.set("rolling", p.rolling).set("cfl", p.cfl).set("max_fluid_dt", p.max_fluid_dt).set("clamped_solid_fraction_max", clamped);
  j.set("phi_bulk", phi_bulk).set("h_bed_initial", h0).set("grid", (std::to_string(p.nx) + "x" + std::to_string(p.ny) + "x" + std::to_string(p.nz)).c_str());
  j.set("tau_bed", tau).set("u_star_bed", std::sqrt(std::max(0.0, tau))).set("theta_bed", theta);
  j.set("theta_bed_stderr", bl::shields_number(st::block_standard_error(taus), s, g0, p.d));
  j.set("q", q).set("q_star", qstar).set("q_star_stderr", bl::einstein_number(st::block_standard_error(qs), s, g0, p.d));
  j.set("moving_fraction", st::mean_std(movs).mean);
  j.set("theta_c_soulsby", theta_c).set("q_star_mpm", bl::meyer_peter_mueller(theta)).set("q_star_wong_parker", bl::wong_parker(theta));
  j.set("q_star_cheng", bl::cheng(theta)).set("q_star_wong_parker_soulsby_threshold", bl::wong_parker(theta, theta_c));
  j.set("averaged_seconds", p.t_run - p.t_skip).set("frames_averaged", qs.size());
  j.set("seconds_per_simulated_second", run_wall / p.t_run).set("wall_seconds", ld::wall_seconds() - wall0);
  j.set("threads", ld::max_threads()).set("dem_rebuilds", grains.rebuild_count()).set("dem_rebuild_seconds", grains.rebuild_seconds());
  ex::write_summary(out, j);
  ex::run_python_plot("lesdem-bedload", LESDEM_BEDLOAD_PLOT_SCRIPT, "'" + out.string() + "' '" + LESDEM_SCRIPTS_DIR + "'", quiet);
  if (!quiet)
    std::cerr << "lesdem-bedload: theta_bed = " << theta << ", q* = " << qstar << " (Wong-Parker " << bl::wong_parker(theta)
              << ", Cheng " << bl::cheng(theta) << "), " << run_wall / p.t_run << " wall s per simulated s; " << out / "summary.json" << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "study", "out/bedload", "lesdem-bedload: bed-load flux over a flat periodic bed against the Shields number",
      preset_list(),
      "  --set keys: u_bulk, lx, ly, lz, nx, ny, nz, first_cell, u_tau_guess, cw, cfl, max_fluid_dt, rolling, friction,\n"
      "    restitution, youngs, dem_dt, bed_depth, pour_packing, t_pour, t_hold, t_run, t_skip, frame_dt, seed,\n"
      "    forces (paper | paper+lift), scene (paper | cfdem), void_fraction (kernel | centre | divided),\n"
      "    min_void_fraction, drag_response (parcel | held), drag_velocity (interpolated | cells), added_mass (full | fluid),\n"
      "    coulomb_limit (spring | total)\n",
      [](const ld::io::CommandLine& cl) {
        const Params p = make_preset(cl);
        cl.check_all_used();
        if (p.forces == "paper+lift") return run<SceneLift>(cl, p);
        if (p.choice.void_fraction == "centre") return run<SceneCentre>(cl, p);
        if (p.choice.void_fraction == "divided") return run<SceneDivided>(cl, p);
        return run<Scene>(cl, p);
      });
}
