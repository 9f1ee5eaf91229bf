// SPDX-License-Identifier: MIT
// lesdem-channel: single-phase LES of turbulent plane channel flow (the fluid half of the
// paper's CFD-DEM runs), compared with DNS. Presets: smoke, mkm395, paper-case1,
// paper-case2, bench64 (the OpenFOAM peer's case). Writes summary.json, CSV profiles and
// time series, VTK (.vtr, or over MPI ranks a .pvtr of per-rank pieces, + .pvd) and PNG plots (via /usr/bin/python3 + matplotlib).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/core.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/io.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/vtk.hpp"
#include "lesdem/parallel.hpp"
#include "channel_dns.hpp"
#include "example_support.hpp"
#include "mpi_main.hpp"
#include "ranks.hpp"

namespace fs = std::filesystem;
namespace ld = lesdem;
using Grid = ld::grid::ChannelGrid<ld::grid::GeometricStretching>;
using Scheme = ld::fluid::time::LowStorageRK3<ld::fluid::time::CrankNicolsonWallNormal>;

namespace {

struct Params {
  std::string preset;
  double lx = 0.3, ly = 0.05, lz = 0.16;  // m
  int nx = 64, ny = 64, nz = 64;
  double first_cell = 5.95e-5;       // m (0: use expansion_ratio)
  double expansion_ratio = 1.0;      // centre/wall cell of a half
  double u_bulk = 0.294;             // m/s (held)
  double nu = 1e-6, rho = 1000.0;
  std::string sgs = "wale";          // none | smagorinsky | wale
  double cw = 0.325, cs = 0.17;
  double cfl = 0.5, dt = 0.0;        // dt > 0: fixed time step
  double t_spinup = 1.0, t_average = 1.0;  // s
  long long max_steps = 1000000000;
  int sample_every = 5;              // steps between statistics samples
  double u_tau_guess = 0.0168;       // m/s, for the initial profile
  double amplitude = 0.15;           // initial perturbation / U_b
  long long seed = 12345;
  double checkpoint_every = 0.0;     // s of simulated time (0: only at the end)
  int vtk_snapshots = 2;             // .vtr files over the run (0: none)
};

std::vector<std::pair<std::string, std::string>> preset_list() {
  return {{"smoke", "16^3, a few steps: the ctest end-to-end run (seconds)"},
          {"mkm395", "Re_tau = 395, 2 pi d x 2 d x pi d, 96 x 96 x 96, WALE (Cw 0.5): validation vs Moser-Kim-Mansour"},
          {"mkm180", "Re_tau = 180, 2 pi d x 2 d x pi d, 48 x 64 x 48, WALE: quick validation vs MKM (minutes)"},
          {"paper-case1", "the paper's single-phase run, Re = 14,700 (U = 0.294 m/s), 150 x 150 x 160, WALE"},
          {"paper-case2", "the paper's single-phase run, Re = 18,200 (U = 0.364 m/s), 150 x 150 x 160, WALE"},
          {"bench64", "the OpenFOAM peer's case: 64^3, first cell 5.95e-5 m, U = 0.294 m/s, dt = 3.5e-3 s, WALE"}};
}

/// Moser-Kim-Mansour's box (2 pi delta x 2 delta x pi delta, delta = 25 mm of water) at Re_tau,
/// held at the DNS bulk velocity U_b+, first cell at y+ = 0.9, CFL 0.8 (dt+ ~ 0.2: the
/// near-wall v/dy limit rules), spin-up and averaging of `spinup` and `average` delta/u_tau
/// (from the vortex-pair start, transition takes ~1.5-2 delta/u_tau).
void mkm_box(Params& p, double re_tau, double u_bulk_plus, int nx, int ny, int nz, double spinup, double average) {
  const double delta = 0.025, u_tau = re_tau * p.nu / delta;
  p.lx = 2.0 * M_PI * delta;
  p.ly = 2.0 * delta;
  p.lz = M_PI * delta;
  p.nx = nx, p.ny = ny, p.nz = nz;
  p.first_cell = 0.9 * p.nu / u_tau;
  p.u_bulk = u_bulk_plus * u_tau;
  p.u_tau_guess = u_tau;
  p.cfl = 0.8;
  p.t_spinup = spinup * delta / u_tau;
  p.t_average = average * delta / u_tau;
  p.sample_every = 10;
}

Params make_preset(const ld::io::CommandLine& cl) {
  Params p;
  p.preset = cl.preset();
  if (p.preset == "smoke") {
    p.nx = p.ny = p.nz = 16;
    p.first_cell = 2.4e-4;
    p.t_spinup = 0.1;
    p.t_average = 0.1;
    p.sample_every = 1;
    p.vtk_snapshots = 1;
  } else if (p.preset == "mkm395") {
    // dx+ = 27, dz+ = 13.5. Cw = 0.5, not OpenFOAM's 0.325: this scheme is energy-conserving
    // (no numerical dissipation), so all of it is the model's; 0.325 over-predicts the wall
    // shear by ~12 % here, 0.5 by ~6 % (docs/fluid-notes.md, the Cw and grid study).
    mkm_box(p, 395.0, 17.55, 96, 96, 96, 8.0, 6.0);
    p.cw = 0.5;
    p.checkpoint_every = 2.0;
  } else if (p.preset == "mkm180") {
    mkm_box(p, 180.0, 15.68, 48, 64, 48, 7.0, 7.0);       // dx+ = 23.6, dz+ = 11.8
    p.amplitude = 0.25;
    p.checkpoint_every = 4.0;
  } else if (p.preset == "paper-case1" || p.preset == "paper-case2") {
    p.nx = 150, p.ny = 150, p.nz = 160;
    p.first_cell = 0.0;
    p.expansion_ratio = 19.0;
    p.u_bulk = p.preset == "paper-case1" ? 0.294 : 0.364;
    p.u_tau_guess = p.preset == "paper-case1" ? 0.0168 : 0.0202;
    p.t_spinup = 20.0;
    p.t_average = 20.0;
    p.sample_every = 10;
    p.checkpoint_every = 2.0;
  } else if (p.preset == "bench64") {
    p.dt = 3.5e-3;
    p.t_spinup = 20 * p.dt;    // 20 warm-up steps
    p.t_average = 200 * p.dt;  // 200 timed steps
    p.sample_every = 1000000;
    p.vtk_snapshots = 0;
  } else {
    std::string names;
    for (const auto& [n, d] : preset_list()) names += (names.empty() ? "" : ", ") + n;
    throw ld::Error("--preset", p.preset, names);
  }
  // Every key read with the range it accepts (the preset's value is checked too); the bounds
  // beyond the physical ones refuse the absurd (a 1e-300 s step, a 1e300 s average).
  constexpr double big = std::numeric_limits<double>::max();
  constexpr double t_max = 1e6;  // s: no phase of a laboratory channel lasts longer
  auto D = [&](const char* k, double& v, double lo, double hi, ld::Bounds b = {}) { v = cl.get(k, v, lo, hi, b); };
  auto I = [&](const char* k, int& v, int lo, int hi) { v = cl.get_int(k, v, lo, hi); };
  auto zero_or = [&](const char* k, double& v, double lo, double hi, const char* zero) {  // 0: a default applies
    v = cl.get(k, v);
    if (v != 0.0 && !(v >= lo && v <= hi))
      throw ld::Error(k, ld::detail::to_text(v), std::string("0 (") + zero + ") or [" + ld::detail::to_text(lo) + ", " +
                                                     ld::detail::to_text(hi) + "]");
  };
  D("lx", p.lx, 1e-4, 100.0), D("ly", p.ly, 1e-4, 100.0), D("lz", p.lz, 1e-4, 100.0);  // m
  I("nx", p.nx, 1, 4096), I("ny", p.ny, 4, 4096), I("nz", p.nz, 1, 4096);
  zero_or("first_cell", p.first_cell, 1e-9, 0.5 * p.ly, "from expansion_ratio");  // m
  D("expansion_ratio", p.expansion_ratio, 1.0, 1e3);
  D("u_bulk", p.u_bulk, 0.0, 100.0, {false, true});  // m/s
  D("nu", p.nu, 1e-8, 1.0);                          // m^2/s
  p.sgs = cl.get_string("sgs", p.sgs);
  D("cw", p.cw, 0.0, 1.0, {false, true}), D("cs", p.cs, 0.0, 1.0, {false, true});
  D("cfl", p.cfl, 1e-3, 1.0);
  zero_or("dt", p.dt, 1e-9, 1.0, "from cfl");  // s
  D("t_spinup", p.t_spinup, 0.0, t_max), D("t_average", p.t_average, 0.0, t_max, {false, true});
  p.max_steps = cl.get_int("max_steps", p.max_steps, 1LL, 1'000'000'000'000LL);
  I("sample_every", p.sample_every, 1, 1'000'000'000);
  D("u_tau_guess", p.u_tau_guess, 0.0, 10.0, {false, true});  // m/s
  D("amplitude", p.amplitude, 0.0, 10.0);
  p.seed = cl.get_int("seed", p.seed);
  zero_or("checkpoint_every", p.checkpoint_every, 1e-6, big, "only at the end");  // s
  I("vtk_snapshots", p.vtk_snapshots, 0, 100'000);
  if (p.sgs != "none" && p.sgs != "smagorinsky" && p.sgs != "wale") throw ld::Error("sgs", p.sgs, "none, smagorinsky, wale");
  return p;
}

using ld::examples::median_of;

// Comm: parallel::Serial, or parallel::Mpi when started under mpirun with more than one rank
// (an MPI build): the flow in z-slabs, one checkpoint file per rank, everything else written
// by rank 0 (every rank holds the same reductions: series, profiles, summary).
template <class Sgs, class Comm = ld::parallel::Serial>
int run(const ld::io::CommandLine& cl, const Params& p, Sgs sgs, Comm comm = {}) {
  using Flow = ld::fluid::ChannelFlow<Grid, Sgs, ld::fluid::forcing::ConstantFlowRate, Scheme, ld::fluid::poisson::DefaultFft,
                                      ld::fluid::equations::Incompressible, Comm>;
  const bool root = comm.rank() == 0;
  Grid grid(p.lx, p.ly, p.lz, p.nx, p.ny, p.nz, ld::grid::GeometricStretching{p.expansion_ratio, p.first_cell});
  Flow flow(grid, ld::fluid::FluidProperties{p.rho, p.nu}, sgs, ld::fluid::forcing::ConstantFlowRate{p.u_bulk}, {}, comm);
  if (cl.check()) {  // --check: the grid and the flow built, the turbulent start laid; nothing run or written
    flow.set_turbulent(p.u_bulk, p.u_tau_guess, p.amplitude, static_cast<std::uint64_t>(p.seed));
    return ld::examples::parameters_checked(cl);
  }
  const fs::path out = cl.out();
  std::error_code made;
  fs::create_directories(out, made);  // every rank: one may find it made by another
  if (!fs::is_directory(out)) throw ld::Error("output directory", out.string(), "a directory that can be created");
  // One checkpoint file per rank in a distributed run, restored at the same rank count.
  const fs::path ckpt_name = ld::examples::Ranks<Comm>(comm).own_file("checkpoint.bin");
  const fs::path ckpt = out / ckpt_name;
  const double t_end = p.t_spinup + p.t_average;
  // The checkpoint holds the flow (fields, forcing, statistics) and the run's own record: the
  // time series, the largest Courant number, the next snapshot time and the snapshot count. A
  // resumed run continues bit-identically, its outputs those of an uninterrupted run. Neither
  // wall-clock time nor the checkpoint schedule is in it: the final one equals, byte for byte,
  // that of an uninterrupted run however often the run checkpointed or was resumed.
  ld::io::CsvTable series({"t", "step", "dt", "cfl", "u_bulk", "tau_w", "u_tau", "f_drive", "ke"});
  double max_cfl = 0.0;
  const double vtk_dt = p.vtk_snapshots > 0 ? t_end / p.vtk_snapshots : 1e300;
  double next_ckpt = p.checkpoint_every > 0 ? p.checkpoint_every : 1e300;
  double next_vtk = p.vtk_snapshots > 0 ? vtk_dt : 1e300;
  long long snap = 0;
  ld::io::PvdCollection pvd(out / "channel.pvd");
  auto save_state = [&]() {
    ld::io::CheckpointWriter w;
    flow.save(w);
    std::vector<double> rows;
    for (const auto& r : series.data()) rows.insert(rows.end(), r.begin(), r.end());
    w.put("run/series", rows);
    w.put("run/max_courant", max_cfl);
    w.put("run/next_snapshot", next_vtk);
    w.put("run/snapshots", snap);
    w.write(ckpt);
  };
  if (!cl.resume().empty()) {
    const ld::io::CheckpointReader r(fs::path(cl.resume()) / ckpt_name);
    flow.load(r);
    if (r.contains("run/series")) {  // a flow's own checkpoint has no run record: a fresh series then
      const auto rows = r.get_vector<double>("run/series");
      const std::size_t nc = 9;
      if (rows.size() % nc != 0) throw ld::Error("checkpoint record run/series in " + r.path(), std::to_string(rows.size()) + " values", "rows of 9");
      for (std::size_t i = 0; i < rows.size(); i += nc) series.add_row(std::vector<double>(rows.begin() + i, rows.begin() + i + nc));
      max_cfl = r.get_double("run/max_courant");
      if (p.vtk_snapshots > 0) next_vtk = r.get_double("run/next_snapshot");
      snap = r.get_int64("run/snapshots");
    } else if (p.vtk_snapshots > 0) {
      next_vtk = std::max(vtk_dt, flow.time() + 1e-12);
    }
    if (p.checkpoint_every > 0) next_ckpt = flow.time() + p.checkpoint_every;
    std::error_code same_ec;
    if (fs::equivalent(cl.resume(), out, same_ec)) pvd.resume(flow.time());  // the snapshots written up to the checkpoint
  } else {
    flow.set_turbulent(p.u_bulk, p.u_tau_guess, p.amplitude, static_cast<std::uint64_t>(p.seed));
  }
  const bool quiet = cl.quiet() || !root;
  if (!quiet)
    std::cerr << "lesdem-channel " << p.preset << ": " << p.nx << " x " << p.ny << " x " << p.nz << " cells, dy1 = "
              << grid.dy(0) << " m, centre dy = " << grid.dy(p.ny / 2) << " m, SGS " << p.sgs << ", threads "
              << ld::max_threads() << ", ranks " << comm.size() << "\n";
  ld::ProgressReporter progress(std::cerr, flow.time(), t_end, p.preset,
                                ld::ProgressOptions{quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic});
  std::vector<double> step_seconds;
  auto write_vtk = [&]() {
    // over ranks: a .pvtr of every rank's planes as its own piece
    const std::string name = ld::io::write_flow_frame(out, "channel_" + std::to_string(snap++), flow);
    if (root) pvd.add(flow.time(), name);
  };
  const double wall0 = ld::wall_seconds();
  while (flow.time() < t_end * (1.0 - 1e-12) && flow.steps() < p.max_steps) {
    const double dt_stable = flow.stable_dt(1.0);
    double dt = p.dt > 0 ? p.dt : p.cfl * dt_stable;
    if (p.dt <= 0) dt = std::min(dt, t_end - flow.time());
    const double cfl_now = dt / dt_stable;  // Courant number of this step (advective or viscous limit)
    max_cfl = std::max(max_cfl, cfl_now);
    if (!std::isfinite(flow.bulk_velocity()) || cfl_now > 1.7)
      throw ld::Error("time step", std::to_string(dt) + " s (Courant " + std::to_string(cfl_now) + ")",
                      "a stable step: lower dt or cfl");
    const double w0 = ld::wall_seconds();
    flow.step(dt);
    const double ws = ld::wall_seconds() - w0;
    const bool averaging = flow.time() > p.t_spinup;
    if (averaging) step_seconds.push_back(ws);
    if (averaging && flow.steps() % p.sample_every == 0) flow.sample_statistics();
    if (flow.steps() % 10 == 0 || !averaging) {
      const double tw = flow.wall_shear_stress();
      series.add_row({flow.time(), static_cast<double>(flow.steps()), dt, cfl_now, flow.bulk_velocity(), tw,
                      std::sqrt(std::abs(tw)), flow.driving_acceleration(), flow.kinetic_energy()});
    }
    if (flow.time() >= next_vtk - 1e-12) {
      write_vtk();
      next_vtk += vtk_dt;
    }
    if (flow.time() >= next_ckpt) {  // after this step's outputs: a resume redoes none and misses none
      next_ckpt += p.checkpoint_every;
      save_state();
    }
    if (!quiet) {
      char extra[160];
      std::snprintf(extra, sizeof extra, "u_tau = %.4g m/s  dt = %.3g s (adv %.3g, visc %.3g)",
                    std::sqrt(std::abs(flow.wall_shear_stress())), dt, flow.last_advective_dt(), flow.last_viscous_dt());
      progress.update(flow.time(), flow.steps(), extra);
    }
  }
  progress.finish(flow.time(), flow.steps());
  if (flow.statistics().samples() == 0) flow.sample_statistics();
  save_state();
  // Every rank has computed the same reductions below (collective); rank 0 writes them.
  const auto prof = flow.profile();
  const double max_div = flow.max_divergence() * (p.dt > 0 ? p.dt : flow.stable_dt(p.cfl)) / flow.max_velocity();
  const double u_bulk_end = flow.bulk_velocity();
  if (!root) return 0;
  series.write(out / "timeseries.csv");

  // ---- profiles in wall units and the DNS comparison
  const double ut = prof.u_tau, nu = p.nu;
  const auto wu = ld::examples::wall_units(prof, nu);
  ld::io::CsvTable table({"y", "y_plus", "u_plus", "urms_plus", "vrms_plus", "wrms_plus", "uv_plus", "k_plus"});
  for (std::size_t j = 0; j < prof.y.size(); ++j)
    table.add_row({wu.y[j], wu.yp[j], wu.up[j], wu.urms[j], wu.vrms[j], wu.wrms[j], wu.uv[j], wu.k[j]});
  table.write(out / "profiles.csv");

  ld::io::JsonObject summary, params, dnsj, timers;
  summary.set("preset", p.preset);
  summary.set("cells", static_cast<long long>(grid.cells()));
  summary.set("steps", flow.steps());
  summary.set("simulated_time", flow.time());
  summary.set("seconds_per_step", median_of(step_seconds));
  summary.set("us_per_cell_step", 1e6 * median_of(step_seconds) / static_cast<double>(grid.cells()));
  summary.set("wall_seconds", ld::wall_seconds() - wall0);
  summary.set("threads", ld::max_threads());
  summary.set("ranks", comm.size());
  summary.set("re_tau", prof.re_tau);
  summary.set("u_tau", prof.u_tau);
  summary.set("tau_w", prof.tau_w);
  summary.set("u_bulk", u_bulk_end);
  summary.set("re_bulk", u_bulk_end * p.ly / p.nu);
  summary.set("driving_acceleration", flow.driving_acceleration());
  summary.set("statistics_samples", prof.samples);
  summary.set("max_courant", max_cfl);
  summary.set("max_divergence_dt_over_u", max_div);
  summary.set("dy1_plus", grid.dy(0) * ut / nu);
  summary.set("dy_centre_plus", grid.dy(p.ny / 2) * ut / nu);
  summary.set("dx_plus", grid.dx() * ut / nu);
  summary.set("dz_plus", grid.dz() * ut / nu);
  const auto dns = ld::examples::load_channel_dns(LESDEM_CHANNEL_DNS_DIR, prof.re_tau);
  if (!dns.yp.empty() && prof.samples > 0 && ut > 0) {
    const auto e = ld::examples::compare_with_dns(wu, prof.re_tau, dns);
    dnsj.set("dns_file", dns.file);
    dnsj.set("dns_re_tau", dns.re_tau);
    dnsj.set("u_plus_rel_l2", e.u_plus_rel_l2);
    dnsj.set("urms_peak_rel", e.urms_peak_rel);
    dnsj.set("uv_peak_rel", e.uv_peak_rel);
    dnsj.set("urms_peak_les", e.urms_peak_les);
    dnsj.set("urms_peak_dns", e.urms_peak_dns);
    dnsj.set("uv_peak_les", e.uv_peak_les);
    dnsj.set("uv_peak_dns", e.uv_peak_dns);
    summary.set("dns_compare", dnsj);
  }
  for (const auto& ph : flow.timers().phases()) timers.set(ph.name + "_s", ph.seconds);
  summary.set("phase_seconds", timers);
  params.set("lx", p.lx).set("ly", p.ly).set("lz", p.lz).set("nx", p.nx).set("ny", p.ny).set("nz", p.nz);
  params.set("first_cell", p.first_cell).set("expansion_ratio", p.expansion_ratio).set("u_bulk", p.u_bulk);
  params.set("nu", p.nu).set("sgs", p.sgs).set("cw", p.cw).set("cs", p.cs).set("cfl", p.cfl).set("dt", p.dt);
  params.set("t_spinup", p.t_spinup).set("t_average", p.t_average).set("max_steps", p.max_steps);
  params.set("sample_every", p.sample_every).set("u_tau_guess", p.u_tau_guess).set("amplitude", p.amplitude);
  params.set("seed", p.seed).set("checkpoint_every", p.checkpoint_every).set("vtk_snapshots", p.vtk_snapshots);
  params.set("time_scheme", "LowStorageRK3<CrankNicolsonWallNormal>");
  summary.set("parameters", params);
  ld::io::write_text_atomically(out / "summary.json", summary.str() + "\n");

  // ---- plots
  ld::examples::run_python_plot("lesdem-channel", LESDEM_CHANNEL_PLOT_SCRIPT,
                                 "'" + out.string() + "' '" + LESDEM_CHANNEL_DNS_DIR + "/" + dns.file + "'", cl.quiet());
  if (!cl.quiet()) std::cout << summary.str() << "\n";
  return 0;
}

}  // namespace

static int run_main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "smoke", "out/channel", "lesdem-channel: LES of turbulent plane channel flow, compared with DNS", preset_list(),
      "\nkeys for --set: lx ly lz nx ny nz first_cell expansion_ratio u_bulk nu sgs cw cs cfl dt\n"
      "  t_spinup t_average max_steps sample_every u_tau_guess amplitude seed checkpoint_every vtk_snapshots\n",
      [](const ld::io::CommandLine& cl) {
        const Params p = make_preset(cl);
        cl.check_all_used();
        auto with = [&](auto sgs) {
#if defined(LESDEM_HAS_MPI)
          const ld::parallel::Mpi world;
          if (world.size() > 1) return run(cl, p, sgs, world);
#endif
          return run(cl, p, sgs);
        };
        if (p.sgs == "none") return with(ld::fluid::sgs::None{});
        if (p.sgs == "smagorinsky") return with(ld::fluid::sgs::Smagorinsky{p.cs});
        return with(ld::fluid::sgs::Wale{p.cw});
      });
}


// An MPI build starts MPI around the run (examples/common/mpi_main.hpp).
int main(int argc, char** argv) { return lesdem::examples::mpi_main(argc, argv, run_main); }
