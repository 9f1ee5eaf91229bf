// SPDX-License-Identifier: MIT
// The barchan example's parameters: every --set key with its preset values (smoke, reduced,
// paper-case1, paper-case2), their checks, the parameters block of summary.json, and the
// check that a run resumes with the scene it ran with.
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/command_line.hpp"
#include "lesdem/io/json.hpp"
#include "coupling_choices.hpp"
#include "key_ranges.hpp"

#ifndef LESDEM_FLOW_SEED_DIR
#define LESDEM_FLOW_SEED_DIR "data/flow_seeds"
#endif

namespace lesdem::examples::barchan {

// ---- the presets ------------------------------------------------------------------------------
struct Params {
  std::string preset;
  // channel, m
  double lx = 0.3, ly = 0.05, lz = 0.16;
  int nx = 150, ny = 150, nz = 160;
  double expansion_ratio = 19.0, first_cell = 0.0;
  double u_bulk = 0.364, u_tau_guess = 0.0202;  // m/s
  double nu = 1e-6, rho_f = 1000.0;
  double cw = 0.325, cfl = 0.5, max_fluid_dt = 2e-3;
  // grains (Table I)
  double d = 0.5e-3, rho_p = 2500.0, youngs = 5e6, poisson = 0.45, restitution = 0.1, friction = 0.6;
  double rolling = 0.05;  // mu_r of rolling::ConstantTorque (0 = none)
  double wall_friction = -1.0;  // grain-floor/lid/inlet Coulomb mu; < 0 = friction (the paper: one mu)
  double pour_wall_friction = -1.0;  // the same during the pour only; < 0 = wall_friction
  double wall_rolling = -1.0;   // grain-floor/lid/inlet mu_r; < 0 = rolling
  std::string equations = "incompressible";  // or "volume-averaged" (eps in the fluid equations)
  std::string forces = "paper";  // or "paper+lift" (Saffman-Mei lift added)
  // scene (paper | cfdem), min_void_fraction, drag_response, added_mass, coulomb_limit. The
  // rolling resistance stays with scene=cfdem: without it the pile pours into a flat mound.
  lesdem::examples::CouplingChoices choice;
  // Sleeping grains in the coupled phase (dem/sleeping.hpp; off: every grain every step).
  lesdem::dem::Sleeping sleep{};
  double d_spread = 0.0;  // diameters uniform in d (1 -+ d_spread); the experiments' beads: 0.4-0.6 mm = 0.2
  double dem_dt = 5e-6;
  // pile (piles > 1: a spanwise train of them, each `grains` grains centred in its own
  // lz / piles strip: the field preset)
  long long grains = 40000;
  int piles = 1;
  double pile_radius = 0.025, pile_x = 0.05;  // m, centre from the inlet
  double pour_packing = 0.33;                 // solid fraction of the random fill before settling
  // The paper: grains leave at the outlet, none enter. recirculate = 1 makes the grains
  // periodic in x like the fluid (those leaving re-enter at the inlet): an isolated dune in
  // its own downstream flux, the dune of an infinite train spaced lx apart.
  bool recirculate = false;
  double t_pour = 0.3;                        // s in still water
  // The single-phase field is imposed on a pile it does not know (the LES carries no void
  // fraction), so at t = 0 it blows through the pile and shoves its base. t_hold > 0 holds
  // the grains in place (as the fixed-bed mode does) for that long first, while the two-way
  // drag stops the through-flow, then releases them; t = 0 is the release. 0 = the paper's.
  double t_hold = 0.0;
  // phases, s
  double t_spinup = 2.0, t_end = 24.0;
  double frame_dt = 0.05;      // analysis frames (bed map, dune, tracks)
  double flux_interval = 0.13;  // the paper's counting interval
  double vtk_dt = 1.0, vtk_fluid_dt = 4.0;
  double bed_bin = 1e-3;        // bed map bin, m
  double threshold = 0.75e-3;   // dune footprint threshold, m (1.5 d)
  double checkpoint_minutes = 30.0;
  double max_wall_minutes = 0.0;  // stop cleanly (checkpoint) after this wall time; 0 = none
  double expected_tc = 8.0;       // s, for the progress line and the extrapolation until measured
  double fixed_bed = 0.0;         // s of fixed-bed fluid statistics after the run (0 = skip)
  double fixed_bed_mass = 1e5;    // factor on the grains' mass (and inertia) that freezes the bed
  long long seed = 2020;
  std::string spinup_from;        // reuse this spin-up checkpoint
  // A developed field of the preset's grid (io/flow_seed.hpp) to spin up from instead of
  // from rest, then t_after_seed s of flow; "none" = from rest. The reduced preset ships one.
  std::string spinup_seed;
  double t_after_seed = 0.5;
  std::string write_seed;         // write the spun-up field as a seed here (regenerates data/flow_seeds)
  double full_spinup = 0, full_pour = 0, full_tc = 0;  // the preset's own values (for the extrapolation)
};

std::vector<std::pair<std::string, std::string>> preset_list() {
  return {{"smoke", "tiny channel, ~300 grains, a few hundredths of a second per phase: the ctest end-to-end run"},
          {"reduced", "same grains, fluid and Shields number (case 1), R = 12.5 mm pile of 5,000 grains, "
                      "0.14 x 0.025 x 0.06 m channel, 56 x 48 x 48 wall-resolved cells (default)"},
          {"paper-case1", "the paper's case 1: Re = 14,700, 0.3 x 0.05 x 0.16 m, 150 x 150 x 160, 40,000 grains, R = 25 mm"},
          {"paper-case2", "the paper's case 2: Re = 18,200, same domain and grains"},
          {"field", "a dune field for MPI runs: the reduced channel widened spanwise to 20 of its widths (1.2 m, 960 planes, "
                    "2.6 M cells) with one reduced pile in each, 100,000 grains (`--set piles=N`: N of them)"}};
}

Params make_preset(const lesdem::io::CommandLine& cl) {
  Params p;
  p.preset = cl.preset();
  // Read first: the field preset's width follows it.
  p.piles = static_cast<int>(cl.get_int("piles", p.preset == "field" ? 20LL : 1LL, 1LL, 4096LL));
  if (p.preset == "smoke") {
    p.lx = 0.04, p.ly = 0.016, p.lz = 0.03;
    p.nx = 10, p.ny = 16, p.nz = 12;
    p.expansion_ratio = 4.0;
    p.u_bulk = 0.3, p.u_tau_guess = 0.02;
    p.grains = 300, p.pile_radius = 0.005, p.pile_x = 0.012;
    p.t_spinup = 0.03, p.t_pour = 0.03, p.t_end = 0.04;
    p.frame_dt = 0.01, p.flux_interval = 0.01;
    p.vtk_dt = 0.02, p.vtk_fluid_dt = 0.04;
    p.bed_bin = 0.5e-3;
    p.expected_tc = 0.5;
    p.checkpoint_minutes = 0.0;
    p.fixed_bed = 0.01;
  } else if (p.preset == "reduced" || p.preset == "field") {
    // Case 1's u* (Shields 0.04) in a channel half as high: Re_tau = u* delta / nu = 210,
    // bulk velocity from the log law (U+ ~ 16.2); first cell at y+ ~ 1. An R = 12.5 mm pile
    // (N = 40,000 (12.5/25)^3): R = 10 mm dunes dissolve before their shape settles.
    p.lx = 0.14, p.ly = 0.025, p.lz = 0.06;
    p.nx = 56, p.ny = 48, p.nz = 48;
    p.expansion_ratio = 0.0, p.first_cell = 5.0e-5;
    p.u_bulk = 0.272, p.u_tau_guess = 0.0168;
    p.grains = 5000, p.pile_radius = 0.0125, p.pile_x = 0.03;
    // The single-phase flow transitions at t ~ 2.9-3.4 s from the perturbed log law (u* 0.013
    // -> 0.017 m/s): a 3 s spin-up imposed a transitional field at theta ~ 0.028. 7 s ends
    // after the overshoot, u* ~ 0.0172 m/s (theta 0.040); ~28 wall s per simulated s.
    p.t_spinup = 7.0, p.t_pour = 0.25, p.t_end = 3.5;
    // The developed field of this grid (written by `--set write_seed=...` after a 7 s
    // spin-up from rest; command in data/flow_seeds/README.md): 0.5 s of flow after it
    // instead of 7 s from rest.
    p.spinup_seed = std::string(LESDEM_FLOW_SEED_DIR) + "/reduced.seed";
    p.frame_dt = 0.05, p.flux_interval = 0.13;
    p.vtk_dt = 0.5, p.vtk_fluid_dt = 2.5;
    p.expected_tc = 1.5;
    p.checkpoint_minutes = 5.0;
    p.fixed_bed = 0.3;
    if (p.preset == "field") {
      // The weak-scaling case of the MPI runs: the reduced channel repeated spanwise, one pile
      // per 0.06 m strip; the reduced seed repeated as many times starts its flow (its copies
      // drift apart in the 0.5 s after it and over the different piles).
      p.lz *= p.piles, p.nz *= p.piles;
      p.fixed_bed = 0.0;
    }
  } else if (p.preset == "paper-case1" || p.preset == "paper-case2") {
    const bool c1 = p.preset == "paper-case1";
    p.u_bulk = c1 ? 0.294 : 0.364;
    p.u_tau_guess = c1 ? 0.0168 : 0.0202;
    p.t_spinup = 10.0, p.t_pour = 0.4;
    p.expected_tc = c1 ? 8.0 : 8.0;  // the paper gives ~8 s (case 1: 0.13 s = 0.016 t_c)
    p.t_end = 3.0 * p.expected_tc;
    p.fixed_bed = 4.0;
  } else {
    std::string names;
    for (const auto& [n, dsc] : preset_list()) names += (names.empty() ? "" : ", ") + n;
    throw lesdem::Error("--preset", p.preset, names);
  }
  p.full_spinup = p.t_spinup, p.full_pour = p.t_pour, p.full_tc = p.expected_tc;
  // Every key read with the range it accepts (examples/common/key_ranges.hpp; the preset's
  // value is checked too).
  namespace kr = lesdem::examples::key_range;
  auto D = [&](const char* k, double& v, const lesdem::examples::KeyRange& r) { lesdem::examples::read_key(cl, k, v, r); };
  auto I = [&](const char* k, int& v) { lesdem::examples::read_key(cl, k, v, 1, 4096); };
  auto U = [&](const char* k, double& v) { lesdem::examples::read_unset_or(cl, k, v, kr::coefficient.hi); };
  D("lx", p.lx, kr::length), D("ly", p.ly, kr::length), D("lz", p.lz, kr::length), I("nx", p.nx), I("ny", p.ny), I("nz", p.nz);
  D("expansion_ratio", p.expansion_ratio, kr::non_negative), D("first_cell", p.first_cell, kr::non_negative);
  D("u_bulk", p.u_bulk, kr::bulk_velocity), D("u_tau_guess", p.u_tau_guess, kr::friction_velocity);
  D("cw", p.cw, kr::non_negative), D("cfl", p.cfl, kr::cfl), D("max_fluid_dt", p.max_fluid_dt, kr::fluid_step);
  D("rolling", p.rolling, kr::coefficient), D("friction", p.friction, kr::coefficient);
  U("wall_friction", p.wall_friction), U("wall_rolling", p.wall_rolling), U("pour_wall_friction", p.pour_wall_friction);
  D("restitution", p.restitution, kr::positive), D("youngs", p.youngs, kr::youngs_modulus);
  D("d_spread", p.d_spread, {0.0, 0.5, {true, false}}), D("dem_dt", p.dem_dt, kr::dem_step);
  D("pile_radius", p.pile_radius, kr::length), D("pile_x", p.pile_x, kr::positive), D("pour_packing", p.pour_packing, kr::fill_packing);
  D("t_pour", p.t_pour, kr::duration), D("t_hold", p.t_hold, kr::duration), D("t_spinup", p.t_spinup, kr::duration);
  D("t_end", p.t_end, kr::positive_duration), D("t_after_seed", p.t_after_seed, kr::positive_duration);
  D("frame_dt", p.frame_dt, kr::output_interval), D("flux_interval", p.flux_interval, kr::output_interval);
  D("vtk_dt", p.vtk_dt, kr::output_interval), D("vtk_fluid_dt", p.vtk_fluid_dt, kr::output_interval);
  D("bed_bin", p.bed_bin, {1e-5, 1.0}), D("threshold", p.threshold, {0.0, 1.0, {false, true}});
  D("checkpoint_minutes", p.checkpoint_minutes, kr::non_negative), D("max_wall_minutes", p.max_wall_minutes, kr::non_negative);
  D("expected_tc", p.expected_tc, kr::positive), D("fixed_bed", p.fixed_bed, kr::duration);
  D("fixed_bed_mass", p.fixed_bed_mass, {1.0, 1e12});
  p.grains = cl.get_int("grains", p.grains, 1LL, 10'000'000LL);
  p.seed = cl.get_int("seed", p.seed);
  p.recirculate = cl.get_int("recirculate", p.recirculate ? 1 : 0, 0, 1) != 0;
  p.spinup_from = cl.get_string("spinup_from", p.spinup_from);
  p.spinup_seed = cl.get_string("spinup_seed", p.spinup_seed);
  if (p.spinup_seed == "none") p.spinup_seed.clear();
  p.write_seed = cl.get_string("write_seed", p.write_seed);
  p.equations = cl.get_string("equations", p.equations);
  if (p.equations != "incompressible" && p.equations != "volume-averaged")
    throw lesdem::Error("--set equations", p.equations, "incompressible, volume-averaged");
  p.forces = cl.get_string("forces", p.forces);
  if (p.forces != "paper" && p.forces != "paper+lift") throw lesdem::Error("--set forces", p.forces, "paper, paper+lift");
  p.choice = lesdem::examples::CouplingChoices::read(cl, false);
  p.sleep.enabled = cl.get_int("sleep", p.sleep.enabled ? 1 : 0, 0, 1) != 0;
  D("sleep_speed", p.sleep.sleep_speed, {1e-9, 1.0}), D("wake_speed", p.sleep.wake_speed, {1e-9, 1.0});
  D("sleep_force_change", p.sleep.force_change, {1e-6, 1e3}), D("quiet_time", p.sleep.quiet_time, {1e-5, 1e3});
  p.sleep.check_interval = cl.get_int("sleep_check", p.sleep.check_interval, 1LL, 100'000LL);
  p.sleep = p.sleep.validated();
  if (p.choice.scene == "cfdem" && (p.forces != "paper" || p.equations != "incompressible"))
    throw lesdem::Error("--set scene", p.choice.scene, "paper (cfdem takes forces=paper, equations=incompressible)");
  if (p.forces == "paper+lift" && p.equations != "incompressible")
    throw lesdem::Error("--set forces", p.forces, "paper with equations=volume-averaged (the lift is built for the single-phase scene)");
  // The pile inside the channel (its radius checked before its place).
  if (2 * p.pile_radius >= p.lx) throw lesdem::Error("pile_radius", lesdem::detail::to_text(p.pile_radius), "< lx / 2");
  if (2 * p.pile_radius * p.piles >= p.lz)
    throw lesdem::Error("pile_radius", lesdem::detail::to_text(p.pile_radius), "< lz / (2 piles) (" + lesdem::detail::to_text(p.lz / (2.0 * p.piles)) + " m)");
  lesdem::require_in_range("pile_x", p.pile_x, p.pile_radius, p.lx - p.pile_radius);
  return p;
}

// A run resumes with the scene it ran with: the preset, the grains' x boundary, the fluid
// equations and the forces (the scene's type is checked again when it loads).
void check_resumable(const lesdem::io::CheckpointReader& rd, const Params& p) {
  rd.expect_string("barchan/preset", p.preset);
  auto same = [&](const char* key, const std::string& now, const std::string& then) {
    if (now != then) throw lesdem::Error(key, now, "the value of the run being resumed (" + then + ", " + rd.path() + ")");
  };
  same("recirculate", p.recirculate ? "1" : "0", rd.get_int64("barchan/recirculate") != 0 ? "1" : "0");
  same("--set equations", p.equations, rd.get_string("barchan/equations"));
  same("--set forces", p.forces, rd.get_string("barchan/forces"));
  // Runs written before the choices existed ran the paper scene's defaults.
  same("coupling choices", p.choice.describe(),
       rd.contains("barchan/coupling") ? rd.get_string("barchan/coupling") : lesdem::examples::CouplingChoices{}.describe());
}

// The parameters block of summary.json.
lesdem::io::JsonObject parameters_json(const Params& p) {
  lesdem::io::JsonObject j;
  j.set("lx", p.lx).set("ly", p.ly).set("lz", p.lz).set("nx", p.nx).set("ny", p.ny).set("nz", p.nz);
  j.set("expansion_ratio", p.expansion_ratio).set("first_cell", p.first_cell).set("u_bulk", p.u_bulk);
  j.set("d", p.d).set("rho_p", p.rho_p).set("youngs", p.youngs).set("poisson", p.poisson);
  j.set("restitution", p.restitution).set("friction", p.friction).set("wall_friction", p.wall_friction);
  j.set("pour_wall_friction", p.pour_wall_friction).set("rolling", p.rolling).set("wall_rolling", p.wall_rolling).set("dem_dt", p.dem_dt);
  j.set("grains", p.grains).set("piles", p.piles).set("pile_radius", p.pile_radius).set("pile_x", p.pile_x).set("t_pour", p.t_pour);
  j.set("t_spinup", p.t_spinup).set("spinup_seed", p.spinup_seed).set("t_after_seed", p.t_after_seed).set("frame_dt", p.frame_dt).set("flux_interval", p.flux_interval);
  j.set("recirculate", p.recirculate).set("d_spread", p.d_spread);
  j.set("bed_bin", p.bed_bin).set("threshold", p.threshold).set("cfl", p.cfl).set("seed", p.seed);
  j.set("sleep", p.sleep.enabled).set("sleep_speed", p.sleep.sleep_speed).set("wake_speed", p.sleep.wake_speed);
  j.set("sleep_force_change", p.sleep.force_change).set("quiet_time", p.sleep.quiet_time).set("sleep_check", p.sleep.check_interval);
  return j;
}

}  // namespace lesdem::examples::barchan
