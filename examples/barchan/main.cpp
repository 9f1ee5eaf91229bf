// SPDX-License-Identifier: MIT
// lesdem-barchan: the paper's CFD-DEM barchan (Alvarez & Franklin, PRE 101, 012905, 2020)
// from a conical pile poured in still water to a crescent with horns, with the
// measurements of its Section IV. Phases: (1) single-phase LES spin-up (checkpoint, reused),
// (2) pile poured in still water (coupled solver, fluid at rest), (3) turbulent field
// imposed, coupled run (grains leave at the outlet, fluid periodic). Presets: smoke,
// reduced (default), paper-case1, paper-case2. README.md beside this file documents them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/lesdem.hpp"
#include "barchan_pile.hpp"
#include "example_support.hpp"

namespace fs = std::filesystem;
namespace ld = lesdem;

// ---- the scene: the paper's choices, one alias block --------------------------------------
using Grid = ld::grid::ChannelGrid<ld::grid::GeometricStretching>;
using Fluid = ld::fluid::ChannelFlow<Grid, ld::fluid::sgs::Wale, ld::fluid::forcing::ConstantFlowRate>;
using Grains = ld::dem::System<ld::dem::contact::HertzMindlin, ld::dem::rolling::ConstantTorque>;
using Coupling = ld::coupling::TwoWay<ld::coupling::voidfraction::Kernel,
    ld::coupling::Forces<ld::coupling::force::Drag<ld::coupling::drag::Gidaspow>, ld::coupling::force::PressureGradient,
                         ld::coupling::force::ViscousStress, ld::coupling::force::AddedMass>>;
using Barchan = ld::CoupledStepper<Fluid, Grains, Coupling>;
// The same scene with the volume-averaged fluid equations (CFDEM's set; the paper writes the
// single-phase ones): `--set equations=volume-averaged`. The spin-up stays single-phase.
using BarchanAveraged = Barchan::with_equations<ld::fluid::equations::VolumeAveraged>;
// The same scene with a shear lift on every grain (absent in the paper's force set):
// `--set forces=paper+lift`, single-phase equations only.
using BarchanLift = Barchan::with_force<ld::coupling::force::SaffmanMeiLift>;

namespace {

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
  double d_spread = 0.0;  // diameters uniform in d (1 -+ d_spread); the experiments' beads: 0.4-0.6 mm = 0.2
  double dem_dt = 5e-6;
  // pile
  long long grains = 40000;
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
  double full_spinup = 0, full_pour = 0, full_tc = 0;  // the preset's own values (for the extrapolation)
};

std::vector<std::pair<std::string, std::string>> preset_list() {
  return {{"smoke", "tiny channel, ~300 grains, a few hundredths of a second per phase: the ctest end-to-end run"},
          {"reduced", "same grains, fluid and Shields number (case 1), R = 12.5 mm pile of 5,000 grains, "
                      "0.14 x 0.025 x 0.06 m channel, 56 x 48 x 48 wall-resolved cells (default)"},
          {"paper-case1", "the paper's case 1: Re = 14,700, 0.3 x 0.05 x 0.16 m, 150 x 150 x 160, 40,000 grains, R = 25 mm"},
          {"paper-case2", "the paper's case 2: Re = 18,200, same domain and grains"}};
}

Params make_preset(const ld::io::CommandLine& cl) {
  Params p;
  p.preset = cl.preset();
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
  } else if (p.preset == "reduced") {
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
    p.frame_dt = 0.05, p.flux_interval = 0.13;
    p.vtk_dt = 0.5, p.vtk_fluid_dt = 2.5;
    p.expected_tc = 1.5;
    p.checkpoint_minutes = 5.0;
    p.fixed_bed = 0.3;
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
    throw ld::Error("--preset", p.preset, names);
  }
  p.full_spinup = p.t_spinup, p.full_pour = p.t_pour, p.full_tc = p.expected_tc;
  auto D = [&](const char* k, double& v) { v = cl.get(k, v); };
  auto I = [&](const char* k, int& v) { v = static_cast<int>(cl.get_int(k, v)); };
  D("lx", p.lx), D("ly", p.ly), D("lz", p.lz), I("nx", p.nx), I("ny", p.ny), I("nz", p.nz);
  D("expansion_ratio", p.expansion_ratio), D("first_cell", p.first_cell), D("u_bulk", p.u_bulk);
  D("u_tau_guess", p.u_tau_guess), D("cw", p.cw), D("cfl", p.cfl), D("max_fluid_dt", p.max_fluid_dt);
  D("rolling", p.rolling), D("friction", p.friction), D("wall_friction", p.wall_friction), D("wall_rolling", p.wall_rolling);
  D("pour_wall_friction", p.pour_wall_friction);
  D("restitution", p.restitution), D("youngs", p.youngs);
  D("d_spread", p.d_spread), D("dem_dt", p.dem_dt), D("pile_radius", p.pile_radius), D("pile_x", p.pile_x), D("pour_packing", p.pour_packing);
  D("t_pour", p.t_pour), D("t_hold", p.t_hold), D("t_spinup", p.t_spinup), D("t_end", p.t_end), D("frame_dt", p.frame_dt);
  D("flux_interval", p.flux_interval), D("vtk_dt", p.vtk_dt), D("vtk_fluid_dt", p.vtk_fluid_dt), D("bed_bin", p.bed_bin);
  D("threshold", p.threshold), D("checkpoint_minutes", p.checkpoint_minutes), D("max_wall_minutes", p.max_wall_minutes);
  D("expected_tc", p.expected_tc), D("fixed_bed", p.fixed_bed), D("fixed_bed_mass", p.fixed_bed_mass);
  p.grains = cl.get_int("grains", p.grains);
  p.seed = cl.get_int("seed", p.seed);
  p.recirculate = cl.get_int("recirculate", p.recirculate ? 1 : 0) != 0;
  p.spinup_from = cl.get_string("spinup_from", p.spinup_from);
  p.equations = cl.get_string("equations", p.equations);
  if (p.equations != "incompressible" && p.equations != "volume-averaged")
    throw ld::Error("--set equations", p.equations, "incompressible, volume-averaged");
  p.forces = cl.get_string("forces", p.forces);
  if (p.forces != "paper" && p.forces != "paper+lift") throw ld::Error("--set forces", p.forces, "paper, paper+lift");
  if (p.forces == "paper+lift" && p.equations != "incompressible")
    throw ld::Error("--set forces", p.forces, "paper with equations=volume-averaged (the lift is built for the single-phase scene)");
  ld::require_positive("lx", p.lx), ld::require_positive("ly", p.ly), ld::require_positive("lz", p.lz);
  ld::require_at_least("grains", p.grains, 1);
  ld::require_positive("pile_radius", p.pile_radius);
  ld::require_in_range("pile_x", p.pile_x, p.pile_radius, p.lx - p.pile_radius);
  if (2 * p.pile_radius >= p.lz) throw ld::Error("pile_radius", ld::detail::to_text(p.pile_radius), "< lz / 2");
  ld::require_in_range("pour_packing", p.pour_packing, 0.05, 0.5);
  ld::require_in_range("d_spread", p.d_spread, 0.0, 0.5, {true, false});
  ld::require_non_negative("t_spinup", p.t_spinup), ld::require_non_negative("t_pour", p.t_pour);
  ld::require_non_negative("t_hold", p.t_hold);
  if (std::isnan(p.pour_wall_friction)) throw ld::Error("pour_wall_friction", "nan", "< 0 (= wall_friction) or >= 0");
  ld::require_positive("t_end", p.t_end), ld::require_positive("frame_dt", p.frame_dt);
  ld::require_positive("vtk_dt", p.vtk_dt), ld::require_positive("vtk_fluid_dt", p.vtk_fluid_dt);
  ld::require_positive("bed_bin", p.bed_bin), ld::require_positive("threshold", p.threshold);
  ld::require_non_negative("checkpoint_minutes", p.checkpoint_minutes);
  ld::require_non_negative("max_wall_minutes", p.max_wall_minutes);
  ld::require_positive("expected_tc", p.expected_tc);
  ld::require_non_negative("fixed_bed", p.fixed_bed);
  ld::require_at_least("fixed_bed_mass", p.fixed_bed_mass, 1.0);
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string fmt(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

Grid make_grid(const Params& p) {
  return Grid(p.lx, p.ly, p.lz, p.nx, p.ny, p.nz, ld::grid::GeometricStretching{p.expansion_ratio, p.first_cell});
}

const ld::Vec3 gravity(0.0, -ld::constants::standard_gravity, 0.0);

// The positions of a frozen bed when it was frozen (by id: storage order changes at
// re-sorts) and the largest displacement since, per component, minimum image in z (and in x
// for recirculating grains): what the fixed-bed mode and the hold report.
struct FrozenBedCheck {
  std::map<std::uint64_t, ld::Vec3> x_start;
  explicit FrozenBedCheck(const Grains& grains) {
    const auto& pa = grains.particles();
    for (std::size_t i = 0; i < pa.size(); ++i) x_start[pa.get<ld::dem::field::GlobalId>(i)] = pa.get<ld::dem::field::Position>(i);
  }
  double max_displacement(const Grains& grains, const Params& p) const {
    const auto& pa = grains.particles();
    double d = 0.0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const auto it = x_start.find(pa.get<ld::dem::field::GlobalId>(i));
      if (it == x_start.end()) continue;
      ld::Vec3 dxv = pa.get<ld::dem::field::Position>(i) - it->second;
      dxv.z() -= p.lz * std::round(dxv.z() / p.lz);
      if (p.recirculate) dxv.x() -= p.lx * std::round(dxv.x() / p.lx);
      d = std::max(d, dxv.cwiseAbs().maxCoeff());
    }
    return d;
  }
};

Grains make_grains(const Params& p) {
  ld::dem::SystemConfig cfg;
  cfg.domain.lo = ld::Vec3::Zero();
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
  return Grains(law, cfg, ld::dem::rolling::ConstantTorque{p.rolling, p.wall_rolling});
}

template <class F = Fluid>
F make_fluid(const Params& p, double u_bulk) {
  return F(make_grid(p), ld::fluid::FluidProperties{p.rho_f, p.nu}, ld::fluid::sgs::Wale{p.cw},
               ld::fluid::forcing::ConstantFlowRate{u_bulk});
}

ld::analysis::BedGrid bed_grid(const Params& p) {
  ld::analysis::BedGrid g;
  g.nx = static_cast<std::size_t>(std::lround(p.lx / p.bed_bin));
  g.nz = static_cast<std::size_t>(std::lround(p.lz / p.bed_bin));
  g.dx = p.lx / static_cast<double>(g.nx);
  g.dz = p.lz / static_cast<double>(g.nz);
  g.periodic_z = true;
  return g;
}

ld::ProgressOptions progress_options(const ld::io::CommandLine& cl) {
  return ld::ProgressOptions{cl.quiet() ? ld::ProgressMode::quiet : ld::ProgressMode::automatic};
}

// ---- phase 1: single-phase spin-up ----------------------------------------------------------
struct SpinupResult {
  fs::path file;
  double wall = 0, time = 0, u_tau = 0;
  long long steps = 0;
  bool reused = false;
};

// The wall seconds a spin-up checkpoint has cost so far, kept beside it (the fluid's checkpoint
// holds only the fluid): a spin-up continued from its periodic checkpoint in a later session
// reports the cost of all its sessions, not only the last one's.
fs::path spinup_wall_file(const fs::path& f) { return fs::path(f.string() + ".wall"); }
double read_spinup_wall(const fs::path& f) {
  std::ifstream in(spinup_wall_file(f));
  double w = 0.0;
  return in >> w && std::isfinite(w) && w >= 0 ? w : 0.0;
}
template <class Flow>
void save_spinup(Flow& flow, const fs::path& f, double wall) {
  flow.save_checkpoint(f);
  std::ostringstream os;
  os.precision(17);
  os << wall << "\n";
  ld::io::write_text_atomically(spinup_wall_file(f), os.str());
}

SpinupResult spinup(const ld::io::CommandLine& cl, const Params& p, const fs::path& out) {
  SpinupResult r;
  r.file = p.spinup_from.empty() ? out / "spinup.bin" : fs::path(p.spinup_from);
  double w0 = ld::wall_seconds();
  Fluid flow = make_fluid(p, p.u_bulk);
  if (fs::exists(r.file)) {
    try {
      flow.load_checkpoint(r.file);
      w0 -= read_spinup_wall(r.file);  // continuing: the earlier sessions' cost counts
      if (flow.time() + 1e-12 >= p.t_spinup) {
        r.reused = true;
        r.time = flow.time();
        r.u_tau = std::sqrt(std::abs(flow.wall_shear_stress()));
        if (!cl.quiet()) std::cerr << "lesdem-barchan: reusing the spin-up field " << r.file << " (t = " << r.time << " s)\n";
        return r;
      }
    } catch (const ld::Error& e) {
      if (!p.spinup_from.empty()) throw;
      if (!cl.quiet()) std::cerr << "lesdem-barchan: spin-up file not reusable (" << e.what() << "), recomputing\n";
      flow = make_fluid(p, p.u_bulk);
    }
  } else if (!p.spinup_from.empty()) {
    throw ld::Error("spinup_from", p.spinup_from, "an existing spin-up checkpoint");
  }
  if (flow.time() == 0.0) flow.set_turbulent(p.u_bulk, p.u_tau_guess, 0.15, static_cast<std::uint64_t>(p.seed));
  ld::ProgressReporter progress(std::cerr, flow.time(), std::max(p.t_spinup, flow.time() + 1e-9), p.preset + " spin-up",
                                progress_options(cl));
  double next_ckpt = ld::wall_seconds() + 60.0 * (p.checkpoint_minutes > 0 ? p.checkpoint_minutes : 1e9);
  while (flow.time() < p.t_spinup - 1e-12) {
    const double dt = std::min({p.cfl * flow.stable_dt(1.0), p.max_fluid_dt, p.t_spinup - flow.time() + 1e-15});
    flow.step(dt);
    if (!std::isfinite(flow.bulk_velocity())) throw ld::Error("spin-up bulk velocity", "not finite", "a stable run: lower cfl");
    if (ld::wall_seconds() > next_ckpt) {
      save_spinup(flow, r.file, ld::wall_seconds() - w0);
      next_ckpt += 60.0 * p.checkpoint_minutes;
    }
    progress.update(flow.time(), flow.steps(), "u_tau = " + fmt(std::sqrt(std::abs(flow.wall_shear_stress()))) + " m/s");
  }
  progress.finish(flow.time(), flow.steps());
  save_spinup(flow, r.file, ld::wall_seconds() - w0);
  r.wall = ld::wall_seconds() - w0;
  r.time = flow.time();
  r.steps = flow.steps();
  r.u_tau = std::sqrt(std::abs(flow.wall_shear_stress()));
  return r;
}

// ---- outputs --------------------------------------------------------------------------------
template <class G>
void write_grains_vtp(const fs::path& path, const G& g, const std::vector<double>& fp) {
  const auto& pa = g.particles();
  const std::size_t n = pa.size();
  std::vector<double> x(3 * n), v(3 * n), r(n), f(3 * n, 0.0);
  std::vector<std::uint64_t> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    id[i] = pa.template get<ld::dem::field::GlobalId>(i);
    for (int c = 0; c < 3; ++c) {
      x[3 * i + c] = pa.template get<ld::dem::field::Position>(i)[c];
      v[3 * i + c] = pa.template get<ld::dem::field::Velocity>(i)[c];
      if (3 * id[i] + 2 < fp.size()) f[3 * i + c] = fp[3 * id[i] + c];
    }
    r[i] = pa.template get<ld::dem::field::Radius>(i);
  }
  ld::io::write_vtp(path, x,
                    {ld::io::VtkArray("radius", std::span<const double>(r)), ld::io::VtkArray("velocity", std::span<const double>(v), 3),
                     ld::io::VtkArray("resultant_force", std::span<const double>(f), 3),
                     ld::io::VtkArray("id", std::span<const std::uint64_t>(id))});
}

template <class Flow>
void write_fluid_vtr(const fs::path& path, const Flow& flow, const std::vector<double>* eps) {
  const std::size_t cells = static_cast<std::size_t>(flow.grid().nx()) * flow.grid().ny() * flow.grid().nz();
  const bool have_eps = eps && eps->size() == cells;
  const std::vector<double> ones(have_eps ? 0 : cells, 1.0);  // single-phase fields carry eps = 1
  ld::io::write_flow_vtr(path, flow, {ld::io::VtkArray("eps", std::span<const double>(have_eps ? *eps : ones))});
}

template <class G>
void build_bed(ld::analysis::BedHeightMap& map, const G& g) {
  const auto& pa = g.particles();
  map.build(std::span<const double>(pa.template data<ld::dem::field::Position>(), 3 * pa.size()),
            std::span<const double>(pa.template data<ld::dem::field::Radius>(), pa.size()));
}

// ---- the coupled run and its measurements -----------------------------------------------------
struct RunState {
  double t0 = 0;           // fluid time at the start of the coupled phase
  double next_frame = 0, next_vtk = 0, next_vtk_fluid = 0;  // relative times
  int vtk_count = 0, vtk_fluid_count = 0, bed_count = 0;
  double wall_coupled = 0;  // wall seconds spent in the coupled phase (all sessions)
  double sim_coupled = 0;
  long long steps_coupled = 0;
  std::uint64_t tracked_id = 0;
};

template <class Scene>
int run(const ld::io::CommandLine& cl, const Params& p) {
  const double wall_start = ld::wall_seconds();
  const fs::path out = cl.out();
  fs::create_directories(out);
  const bool quiet = cl.quiet();
  const double l_drag = p.rho_p / p.rho_f * p.d;
  const bool resuming = !cl.resume().empty();
  const fs::path resume_dir = resuming ? fs::path(cl.resume()) : fs::path();

  // Advisor: the dimensionless groups (paper: s = 2.5, Ga = 43, Im = 74, theta = 0.04 / 0.06).
  ld::SceneDescription sd;
  sd.grain_diameter = p.d, sd.grain_density = p.rho_p, sd.fluid_density = p.rho_f, sd.viscosity = p.nu;
  sd.friction_velocity = p.u_tau_guess, sd.dem_dt = p.dem_dt;
  sd.has_lift = Scene::coupling_type::forces_type::template has<ld::coupling::force::SaffmanMeiLift>;
  {
    const Grid g = make_grid(p);
    sd.min_cell_size = g.dy(0), sd.max_cell_size = std::max({g.dx(), g.dz(), g.dy(p.ny / 2)});
  }
  const ld::SceneAdvice adv = ld::advise(sd);
  if (!quiet) {
    std::cerr << "lesdem-barchan " << p.preset << ": " << p.nx << " x " << p.ny << " x " << p.nz << " cells, " << p.grains
              << " grains, R = " << p.pile_radius * 1e3 << " mm, threads " << ld::max_threads() << "\n  s = " << adv.density_ratio
              << ", Ga = " << fmt(adv.galileo) << ", Im = " << fmt(adv.impact_number) << ", theta = " << fmt(adv.shields)
              << ", L_drag = " << l_drag * 1e3 << " mm\n";
    for (const auto& w : adv.warnings)  // the description cannot say which forces the type holds
      if (w.find("AddedMass") == std::string::npos) std::cerr << "  advisor: " << w << "\n";
  }

  // Phase 1.
  SpinupResult spin;
  if (!resuming) spin = spinup(cl, p, out);
  else spin.file = p.spinup_from.empty() ? resume_dir / "spinup.bin" : fs::path(p.spinup_from);  // the run's, or the one it reused

  // The coupled scene. The fluid starts at rest (flow rate held at 0) for the pour.
  typename Scene::coupling_type coupling{};
  Scene sim([&] { return make_fluid<typename Scene::fluid_type>(p, 0.0); }, make_grains(p), coupling,
              ld::StepperConfig{.dem_dt = p.dem_dt, .fluid_dt = 0.0, .cfl = p.cfl, .max_fluid_dt = p.max_fluid_dt});
  Grains& grains = sim.grains();
  RunState st;
  const fs::path pile_file = out / "pile.bin", state_file = out / "state.bin", fluid_file = out / "fluid.bin";

  ld::analysis::BedHeightMap map(bed_grid(p));
  ld::analysis::DuneOptions dopt;
  dopt.threshold = p.threshold;
  // Stability measured to the bed map's resolution: a band of 10 % plus one bin, on trailing
  // means over 5 frames (a horn of a few bins flickers by one bin from frame to frame), held
  // for at least half a t_c.
  ld::analysis::DuneTrackerOptions topt;
  topt.stable_margin = p.bed_bin;
  topt.stable_window = 5;
  topt.stable_min_tc = 0.5;  // a shape held for less than half its t_c is not called stable
  topt.stable_requires_horns = true;  // a hornless sheet is not a stable barchan
  topt.stable_volume = true;          // nor a dune that keeps L and W while it loses its mass
  ld::analysis::DuneTracker tracker(topt);
  std::vector<double> planes;
  for (double f : {-0.5, 0.0, 0.5, 1.0}) planes.push_back(p.pile_x + f * p.pile_radius);
  ld::analysis::PlaneFluxCounter flux(planes, p.flux_interval, 0.0);
  if (p.recirculate) flux.set_period(p.lx);
  else flux.set_outlet(p.lx);
  std::vector<std::uint64_t> initial_ids;
  std::vector<double> initial_xyz;  // by initial index
  double pour_wall = 0.0, hold_wall = 0.0, hold_disp = NAN;
  ld::analysis::DuneGeometry pile_geom;
  std::vector<double> pile_profile_r, pile_profile_h;

  if (!resuming) {
    // Phase 2: pour into a cone in still water and let it settle (with the pour's own floor
    // friction when one is set: the pile's shape, then the flow's floor).
    const double w0 = ld::wall_seconds();
    const auto flow_law = grains.law();
    if (p.pour_wall_friction >= 0) {
      auto pour_law = flow_law;
      pour_law.wall_friction = p.pour_wall_friction;
      grains.set_law(pour_law);
    }
    const double vp = M_PI * p.d * p.d * p.d / 6.0;
    const double h_fill = 3.0 * static_cast<double>(p.grains) * vp / (p.pour_packing * M_PI * p.pile_radius * p.pile_radius);
    ld::examples::barchan::Cone cone{ld::Vec3(p.pile_x, 0.0, 0.5 * p.lz), p.pile_radius, std::min(h_fill, 0.9 * p.ly)};
    const ld::dem::insertion::Diameters diameters{p.d * (1.0 - p.d_spread), p.d * (1.0 + p.d_spread)};
    auto spheres = ld::dem::insertion::random_fill(cone, static_cast<std::size_t>(p.grains), diameters,
                                                   static_cast<std::uint64_t>(p.seed), {}, 200000);
    if (spheres.size() < static_cast<std::size_t>(p.grains)) {  // the rest rains from a column above the cone
      ld::dem::insertion::Cylinder col{ld::Vec3(p.pile_x, 0.0, 0.5 * p.lz), 0.6 * p.pile_radius, cone.height, 0.95 * p.ly};
      auto more = ld::dem::insertion::random_fill(col, static_cast<std::size_t>(p.grains) - spheres.size(),
                                                  diameters, static_cast<std::uint64_t>(p.seed + 1),
                                                  spheres, 200000);
      spheres.insert(spheres.end(), more.begin(), more.end());
    }
    for (const auto& s : spheres) grains.add_grain(s.centre, s.radius, p.rho_p);
    if (!quiet)
      std::cerr << "lesdem-barchan: pouring " << grains.size() << " grains (cone fill " << fmt(cone.height * 1e3) << " mm high) in still water\n";
    ld::ProgressReporter progress(std::cerr, 0.0, p.t_pour, p.preset + " pour", progress_options(cl));
    while (grains.time() < p.t_pour - 1e-12) {
      sim.step();
      progress.update(grains.time(), sim.steps(), "max speed " + fmt(grains.max_speed()) + " m/s");
    }
    progress.finish(grains.time(), sim.steps(), "max speed " + fmt(grains.max_speed()) + " m/s");
    pour_wall = ld::wall_seconds() - w0;
    ld::io::CheckpointWriter w;
    ld::examples::barchan::save_grains(w, "pile", grains);
    w.write(pile_file);
    // Phase 3 starts: the spin-up field replaces the still water.
    grains.set_law(flow_law);
    sim.fluid().load_checkpoint(spin.file);
    if (p.t_hold > 0) {
      // The pile held in place while the imposed field adjusts to it, then released at rest.
      const double w1 = ld::wall_seconds(), th0 = sim.fluid().time();
      const FrozenBedCheck frozen(grains);
      ld::examples::scale_grain_inertia(grains, p.fixed_bed_mass);
      grains.set_gravity(ld::Vec3::Zero());
      ld::ProgressReporter hprog(std::cerr, 0.0, p.t_hold, p.preset + " hold", progress_options(cl));
      while (sim.fluid().time() - th0 < p.t_hold - 1e-12) {
        sim.step();
        hprog.update(sim.fluid().time() - th0, sim.steps(), "pile held");
      }
      hprog.finish(sim.fluid().time() - th0, sim.steps(), "pile held");
      hold_disp = frozen.max_displacement(grains, p);
      ld::examples::scale_grain_inertia(grains, 1.0 / p.fixed_bed_mass);
      grains.set_gravity(gravity);
      hold_wall = ld::wall_seconds() - w1;
    }
    st.t0 = sim.fluid().time();
  } else {
    // --resume DIR: the fluid, the grains and every analysis state from DIR's last checkpoint.
    ld::io::CheckpointReader rd(resume_dir / "state.bin");
    rd.expect_string("barchan/preset", p.preset);
    // The grains' x boundary is part of the scene: a run resumes with the one it ran with.
    const bool was_recirculating = rd.contains("barchan/recirculate") && rd.get_int64("barchan/recirculate") != 0;
    if (was_recirculating != p.recirculate)
      throw ld::Error("recirculate", p.recirculate ? "1" : "0",
                      std::string("the value of the run being resumed (") + (was_recirculating ? "1" : "0") + ", " +
                          (resume_dir / "state.bin").string() + ")");
    // So are the fluid equations (runs written before they were recorded are single-phase).
    const std::string ran_with = rd.contains("barchan/equations") ? rd.get_string("barchan/equations") : "incompressible";
    if (ran_with != p.equations)
      throw ld::Error("--set equations", p.equations,
                      "the equations of the run being resumed (" + ran_with + ", " + (resume_dir / "state.bin").string() + ")");
    const std::string forces_ran = rd.contains("barchan/forces") ? rd.get_string("barchan/forces") : "paper";
    if (forces_ran != p.forces)
      throw ld::Error("--set forces", p.forces,
                      "the forces of the run being resumed (" + forces_ran + ", " + (resume_dir / "state.bin").string() + ")");
    // The DEM's and the coupler's whole state (histories, list order, re-sort schedule, the
    // previous field of Du/Dt): the resumed run continues bit-identically.
    grains.load(rd, "dem.");
    sim.coupling().load(rd);
    sim.fluid().load_checkpoint(resume_dir / "fluid.bin");
    tracker.load(rd, "tracker");
    flux.load(rd, "flux");
    st.t0 = rd.get_double("run/t0");
    st.next_frame = rd.get_double("run/next_frame");
    st.next_vtk = rd.get_double("run/next_vtk");
    st.next_vtk_fluid = rd.get_double("run/next_vtk_fluid");
    st.vtk_count = static_cast<int>(rd.get_int64("run/vtk_count"));
    st.vtk_fluid_count = static_cast<int>(rd.get_int64("run/vtk_fluid_count"));
    st.bed_count = static_cast<int>(rd.get_int64("run/bed_count"));
    st.wall_coupled = rd.get_double("run/wall_coupled");
    st.sim_coupled = rd.get_double("run/sim_coupled");
    st.steps_coupled = rd.get_int64("run/steps_coupled");
    st.tracked_id = rd.get_uint64("run/tracked_id");
    pour_wall = rd.get_double("run/pour_wall");
    hold_wall = rd.contains("run/hold_wall") ? rd.get_double("run/hold_wall") : 0.0;
    hold_disp = rd.contains("run/hold_disp") ? rd.get_double("run/hold_disp") : NAN;
    spin.wall = rd.get_double("run/spinup_wall");
    spin.u_tau = rd.get_double("run/spinup_u_tau");
    spin.time = rd.contains("run/spinup_time") ? rd.get_double("run/spinup_time") : 0.0;
    if (resume_dir != out) {
      if (!fs::exists(resume_dir / "pile.bin"))
        throw ld::Error("--resume " + resume_dir.string(), "no pile.bin", "the directory of a coupled lesdem-barchan run");
      // the spin-up field travels with the run when there is one (a run that reused another's
      // via spinup_from has none of its own)
      if (fs::exists(spin.file)) fs::copy_file(spin.file, out / "spinup.bin", fs::copy_options::overwrite_existing);
      fs::copy_file(resume_dir / "pile.bin", pile_file, fs::copy_options::overwrite_existing);
    }
  }

  // The initial pile (from pile.bin, also on resume): ids, positions, shape.
  {
    ld::io::CheckpointReader rd(pile_file);
    initial_ids = rd.get_vector<std::uint64_t>("pile/id");
    initial_xyz = rd.get_vector<double>("pile/position");
    const auto rad = rd.get_vector<double>("pile/radius");
    map.build(initial_xyz, rad);
    pile_geom = ld::analysis::measure_dune(map, dopt);
    ld::analysis::write_vti(out / "bed_pile.vti", map);
    // Radial profile of the pile about its centroid (mean of h over rings of width 1 mm).
    const auto& bg = map.grid();
    const double dr = 1e-3;
    const std::size_t nr = static_cast<std::size_t>(std::ceil(1.6 * p.pile_radius / dr));
    std::vector<double> sum(nr, 0.0), cnt(nr, 0.0);
    for (std::size_t k = 0; k < bg.nz; ++k)
      for (std::size_t i = 0; i < bg.nx; ++i) {
        const double rr = std::hypot(bg.x(i) - pile_geom.centroid.x, bg.z(k) - pile_geom.centroid.z);
        const auto b = static_cast<std::size_t>(rr / dr);
        if (b < nr) sum[b] += map.heights()[bg.index(i, k)], cnt[b] += 1;
      }
    ld::io::CsvTable prof({"r", "r_over_R", "h_mean", "cone_h"});
    double h_max = 0;
    for (double h : map.heights()) h_max = std::max(h_max, h);
    for (std::size_t b = 0; b < nr; ++b) {
      const double rr = (b + 0.5) * dr;
      pile_profile_r.push_back(rr), pile_profile_h.push_back(cnt[b] > 0 ? sum[b] / cnt[b] : 0.0);
      prof.add_row({rr, rr / p.pile_radius, pile_profile_h.back(), std::max(0.0, h_max * (1.0 - rr / p.pile_radius))});
    }
    prof.write(out / "pile_profile.csv");
  }
  ld::analysis::GrainTracks tracks(initial_ids);
  if (resuming) {
    ld::io::CheckpointReader rd(resume_dir / "state.bin");
    tracks.load(rd, "tracks");
  }
  // Tracked grain (force time series): the initial grain on the pile surface nearest the
  // upstream periphery on the symmetry line (starts upstream, is entrained toward the crest).
  if (!resuming) {
    double best = 1e300;
    for (std::size_t i = 0; i < initial_ids.size(); ++i) {
      const double x = initial_xyz[3 * i], y = initial_xyz[3 * i + 1], z = initial_xyz[3 * i + 2];
      const double h = map.height_at(x, z);
      if (y + 0.5 * p.d < h - 0.6 * p.d) continue;  // buried
      const double score = std::abs(x - (pile_geom.centroid.x - 0.6 * p.pile_radius)) + std::abs(z - pile_geom.centroid.z);
      if (score < best) best = score, st.tracked_id = initial_ids[i];
    }
  }

  // Per-grain resultant force F_p = m dv/dt over the last coupling interval (by global id).
  const std::size_t id_space = grains.particles().next_global_id() + 1;
  std::vector<double> vprev(3 * std::max<std::size_t>(id_space, initial_ids.size() + 1), 0.0), fp(vprev.size(), 0.0);
  auto snapshot_velocities = [&]() {
    const auto& pa = grains.particles();
    for (std::size_t i = 0; i < pa.size(); ++i) {
      const auto id = pa.get<ld::dem::field::GlobalId>(i);
      if (3 * id + 2 >= vprev.size()) continue;
      for (int c = 0; c < 3; ++c) vprev[3 * id + c] = pa.get<ld::dem::field::Velocity>(i)[c];
    }
  };
  snapshot_velocities();

  ld::io::PvdCollection pvd_grains(out / "grains.pvd"), pvd_bed(out / "bed.pvd"), pvd_fluid(out / "fluid.pvd");
  if (resuming) {
    const double trel = sim.time() - st.t0;
    pvd_grains.resume(trel), pvd_bed.resume(trel), pvd_fluid.resume(trel);
  }
  ld::io::CsvTable force_series({"t", "Fpx", "Fpy", "Fpz", "x", "y", "z"});
  std::vector<std::vector<double>> plane_fx(planes.size()), plane_fz(planes.size());
  ld::io::CsvTable series({"t", "t_over_tc_est", "grains", "dt", "substeps", "u_bulk", "u_tau", "wall_s"});
  std::vector<double> step_wall;

  // t_c for the progress line, from the frames so far (updated once per frame, not per step).
  auto estimate_tc = [&] {
    const double tc = tracker.timescales().t_c;
    return std::isfinite(tc) && tc > 0 ? tc : p.expected_tc;
  };
  double tc_est = estimate_tc();
  const double t_end = p.t_end;
  ld::ProgressReporter progress(std::cerr, sim.time() - st.t0, t_end, p.preset + " coupled", progress_options(cl));
  const double session_wall0 = ld::wall_seconds();
  double next_ckpt = session_wall0 + 60.0 * (p.checkpoint_minutes > 0 ? p.checkpoint_minutes : 1e12);
  bool stopped_early = false;
  double session_end = -1.0;  // wall clock at the end of the coupled loop
  auto coupled_wall_total = [&]() { return st.wall_coupled + ((session_end > 0 ? session_end : ld::wall_seconds()) - session_wall0); };
  auto save_state = [&]() {
    sim.fluid().save_checkpoint(fluid_file);
    ld::io::CheckpointWriter w;
    w.put("barchan/preset", p.preset);
    w.put("barchan/recirculate", static_cast<std::int64_t>(p.recirculate ? 1 : 0));
    w.put("barchan/equations", p.equations);
    w.put("barchan/forces", p.forces);
    ld::examples::barchan::save_grains(w, "grains", grains);  // public state, for scripts
    grains.save(w, "dem.");                                   // everything, for --resume
    sim.coupling().save(w);
    tracker.save(w, "tracker");
    flux.save(w, "flux");
    tracks.save(w, "tracks");
    w.put("run/t0", st.t0);
    w.put("run/next_frame", st.next_frame);
    w.put("run/next_vtk", st.next_vtk);
    w.put("run/next_vtk_fluid", st.next_vtk_fluid);
    w.put("run/vtk_count", static_cast<std::int64_t>(st.vtk_count));
    w.put("run/vtk_fluid_count", static_cast<std::int64_t>(st.vtk_fluid_count));
    w.put("run/bed_count", static_cast<std::int64_t>(st.bed_count));
    w.put("run/wall_coupled", coupled_wall_total());
    w.put("run/sim_coupled", sim.time() - st.t0);
    w.put("run/steps_coupled", static_cast<std::int64_t>(st.steps_coupled));
    w.put("run/tracked_id", st.tracked_id);
    w.put("run/pour_wall", pour_wall);
    w.put("run/hold_wall", hold_wall);
    w.put("run/hold_disp", hold_disp);
    w.put("run/spinup_wall", spin.wall);
    w.put("run/spinup_u_tau", spin.u_tau);
    w.put("run/spinup_time", spin.time);
    w.write(state_file);
  };
  sim.timers().reset();
  const long long steps_at_session_start = st.steps_coupled;
  std::vector<double> bed_times;
  while (sim.time() - st.t0 < t_end - 1e-12) {
    const double ws = ld::wall_seconds();
    sim.step();
    step_wall.push_back(ld::wall_seconds() - ws);
    ++st.steps_coupled;
    const double t = sim.time() - st.t0;
    const double dt = sim.last_dt();
    const auto& pa = grains.particles();
    const std::size_t n = pa.size();
    // resultant forces, flux, tracked grain
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = pa.get<ld::dem::field::GlobalId>(i);
      if (3 * id + 2 >= vprev.size()) continue;
      const double m = pa.get<ld::dem::field::Mass>(i);
      for (int c = 0; c < 3; ++c) {
        const double v = pa.get<ld::dem::field::Velocity>(i)[c];
        fp[3 * id + c] = m * (v - vprev[3 * id + c]) / dt;
        vprev[3 * id + c] = v;
      }
      if (id == st.tracked_id) {
        const auto x = pa.get<ld::dem::field::Position>(i);
        force_series.add_row({t, fp[3 * id], fp[3 * id + 1], fp[3 * id + 2], x[0], x[1], x[2]});
      }
    }
    const auto& events = flux.update(t, std::span<const std::uint64_t>(pa.data<ld::dem::field::GlobalId>(), n),
                                     std::span<const double>(pa.data<ld::dem::field::Position>(), 3 * n),
                                     std::span<const double>(pa.data<ld::dem::field::Mass>(), n));
    for (const auto& e : events)
      if (e.index >= 0 && e.direction > 0) {
        const auto id = pa.get<ld::dem::field::GlobalId>(static_cast<std::size_t>(e.index));
        if (3 * id + 2 < fp.size()) plane_fx[e.plane].push_back(fp[3 * id]), plane_fz[e.plane].push_back(fp[3 * id + 2]);
      }
    if (t + 1e-12 >= st.next_frame) {
      build_bed(map, grains);
      const auto geom = ld::analysis::measure_dune(map, dopt);
      tracker.add(t, geom);
      tracks.record(t, std::span<const std::uint64_t>(pa.data<ld::dem::field::GlobalId>(), n),
                    std::span<const double>(pa.data<ld::dem::field::Position>(), 3 * n));
      series.add_row({t, t / tc_est, static_cast<double>(n), dt, static_cast<double>(sim.substeps()), sim.fluid().bulk_velocity(),
                      std::sqrt(std::abs(sim.fluid().wall_shear_stress())), ld::wall_seconds() - wall_start});
      st.next_frame += p.frame_dt;
      tc_est = estimate_tc();
    }
    if (t + 1e-12 >= st.next_vtk) {
      const std::string gname = "grains_" + std::to_string(st.vtk_count) + ".vtp";
      const std::string bname = "bed_" + std::to_string(st.vtk_count) + ".vti";
      write_grains_vtp(out / gname, grains, fp);
      build_bed(map, grains);
      ld::analysis::write_vti(out / bname, map);
      pvd_grains.add(t, gname), pvd_grains.write();
      pvd_bed.add(t, bname), pvd_bed.write();
      ++st.vtk_count;
      st.next_vtk += p.vtk_dt;
    }
    if (t + 1e-12 >= st.next_vtk_fluid) {
      const std::string fname = "fluid_" + std::to_string(st.vtk_fluid_count++) + ".vtr";
      write_fluid_vtr(out / fname, sim.fluid(), &sim.coupling().void_fraction().eps);
      pvd_fluid.add(t, fname), pvd_fluid.write();
      st.next_vtk_fluid += p.vtk_fluid_dt;
    }
    const double steps_s = (st.steps_coupled - steps_at_session_start) / std::max(1e-9, ld::wall_seconds() - session_wall0);
    std::string cg;
    if constexpr (Scene::fluid_type::volume_averaged) cg = "  cg " + std::to_string(sim.fluid().pressure_iterations());
    progress.update(t, sim.steps(),
                    "t/t_c = " + fmt(t / tc_est, "%.3f") + "  " + fmt(steps_s, "%.3g") + " steps/s  grains " + std::to_string(n) + cg);
    if (ld::wall_seconds() > next_ckpt) {
      save_state();
      next_ckpt += 60.0 * p.checkpoint_minutes;
    }
    if (p.max_wall_minutes > 0 && ld::wall_seconds() - wall_start > 60.0 * p.max_wall_minutes) {
      stopped_early = true;
      break;
    }
  }
  progress.finish(sim.time() - st.t0, sim.steps());
  session_end = ld::wall_seconds();
  save_state();
  st.wall_coupled = coupled_wall_total();
  const double t_final = sim.time() - st.t0;
  // Cost of the coupled phase over all its sessions (a --resume adds to both).
  const double sec_per_sim_sec = t_final > 0 ? st.wall_coupled / t_final : 0.0;

  // ---- analysis ------------------------------------------------------------------------------
  build_bed(map, grains);
  const auto final_geom = ld::analysis::measure_dune(map, dopt);
  ld::analysis::write_vti(out / "bed_final.vti", map);
  // A dune that loses more than half its initial volume (it dissolves into streaks and leaves
  // at the outlet) is not a dune any more: the shape analysis uses the frames before that.
  double t_dissolved = std::numeric_limits<double>::quiet_NaN();
  {
    const auto& smp = tracker.samples();
    const double v0 = smp.empty() ? 0.0 : smp.front().volume;
    for (const auto& sm : smp)
      if (!sm.found || sm.volume < 0.5 * v0) {
        t_dissolved = sm.t;
        break;
      }
    if (std::isfinite(t_dissolved)) {
      tracker.truncate_after(t_dissolved - 1e-9);
      if (!quiet) std::cerr << "lesdem-barchan: the dune kept less than half its volume from t = " << t_dissolved
                            << " s on; the shape analysis uses the frames before\n";
    }
  }
  const auto ts = tracker.timescales();
  const double tc = std::isfinite(ts.t_c) && ts.t_c > 0 ? ts.t_c : std::numeric_limits<double>::quiet_NaN();
  {
    auto tab = tracker.table();
    tab.write(out / "dune.csv");
    ld::io::CsvTable norm({"t", "t_over_tc", "L_over_Ldrag", "W_over_Ldrag", "Lh_over_Ldrag", "xc", "zc", "horns"});
    for (const auto& s : tracker.samples())
      norm.add_row({s.t, std::isfinite(tc) ? s.t / tc : std::numeric_limits<double>::quiet_NaN(), s.length / l_drag,
                    s.width / l_drag, s.horn_length / l_drag, s.xc, s.zc, s.horns ? 1.0 : 0.0});
    norm.write(out / "dune_normalised.csv");
  }
  // Per-session series (the tracked grain's force, the plane-crossing force PDFs, the step
  // series) are not in the checkpoint: a --resume that steps rewrites them with its own
  // session's data; one that only analyses (the run already at t_end) keeps the earlier files.
  const bool session_stepped = st.steps_coupled > steps_at_session_start;
  if (session_stepped || !resuming) {
    series.write(out / "timeseries.csv");
    force_series.write(out / "tracked_grain_force.csv");
  }
  flux.table().write(out / "flux.csv");

  // Grains that end in the horns: those in a horn at the horn-measurement frame, the last
  // frame with horns detected while the dune exists (the final frame if it never had horns).
  // Their initial positions in polar coordinates about the centroid of that frame, and their
  // paths and travel distances up to it. The bed and dune of that frame are rebuilt from the
  // grain tracks (every initial grain is tracked at every frame).
  std::vector<double> horn_r, horn_phi, dz_path, dx_path, dz_net, dx_net, ratio;
  std::vector<std::uint64_t> horn_ids;
  double t_horn_frame = std::numeric_limits<double>::quiet_NaN();
  ld::analysis::DuneGeometry horn_geom;
  {
    const auto& smp = tracker.samples();
    for (const auto& sm : smp)
      if (sm.horns) t_horn_frame = sm.t;
    if (!std::isfinite(t_horn_frame) && !smp.empty()) t_horn_frame = smp.back().t;
    std::vector<double> xyz, rad;
    std::vector<std::size_t> track_at;  // per initial grain: index into its track at t_horn_frame (npos: gone)
    const auto& trs = tracks.tracks();
    track_at.assign(trs.size(), static_cast<std::size_t>(-1));
    for (std::size_t q = 0; q < trs.size(); ++q) {
      const auto& tr = trs[q];
      for (std::size_t m = 0; m < tr.t.size(); ++m)
        if (std::abs(tr.t[m] - t_horn_frame) < 1e-9) {
          track_at[q] = m;
          xyz.insert(xyz.end(), {tr.x[m], tr.y[m], tr.z[m]});
          rad.push_back(0.5 * p.d);
          break;
        }
    }
    ld::analysis::BedHeightMap hmap(bed_grid(p));
    if (!rad.empty()) {
      hmap.build(xyz, rad);
      horn_geom = ld::analysis::measure_dune(hmap, dopt);
      ld::analysis::write_vti(out / "bed_horn_frame.vti", hmap);
    }
    std::map<std::uint64_t, std::size_t> init_index;
    for (std::size_t i = 0; i < initial_ids.size(); ++i) init_index[initial_ids[i]] = i;
    for (std::size_t q = 0; q < trs.size() && horn_geom.found; ++q) {
      if (track_at[q] == static_cast<std::size_t>(-1)) continue;
      const auto& tr = trs[q];
      const std::size_t m = track_at[q];
      if (horn_geom.horn_side(tr.x[m], tr.z[m]) == 0) continue;
      const auto it = init_index.find(tr.id);
      if (it == init_index.end()) continue;
      const double x1 = initial_xyz[3 * it->second], z1 = initial_xyz[3 * it->second + 2];
      const auto pol = ld::analysis::polar_about(x1, z1, horn_geom.centroid.x, horn_geom.centroid.z, p.pile_radius);
      horn_ids.push_back(tr.id);
      horn_r.push_back(pol.radius);
      horn_phi.push_back(pol.phi_deg);
      const auto td = ld::analysis::travel_distances(std::span<const double>(tr.x.data(), m + 1),
                                                     std::span<const double>(tr.z.data(), m + 1), p.lz,
                                                     p.recirculate ? p.lx : 0.0);
      dz_path.push_back(td.path_dz / l_drag), dx_path.push_back(td.path_dx / l_drag);
      dz_net.push_back(td.net_dz / l_drag), dx_net.push_back(td.net_dx / l_drag);
      if (td.path_dx > 0) ratio.push_back(td.path_dz / td.path_dx);
    }
  }
  ld::io::CsvTable horn_tab({"id", "r_over_R", "phi_deg", "dz_path_over_Ldrag", "dx_path_over_Ldrag", "dz_net_over_Ldrag",
                             "dx_net_over_Ldrag"});
  for (std::size_t q = 0; q < horn_ids.size(); ++q)
    horn_tab.add_row({static_cast<double>(horn_ids[q]), horn_r[q], horn_phi[q], dz_path[q], dx_path[q], dz_net[q], dx_net[q]});
  horn_tab.write(out / "horn_grains.csv");
  double mode_dz = NAN, mode_dx = NAN, mode_ratio = NAN, frac_upstream_periphery = NAN;
  auto kde_table = [&](const std::vector<double>& s, double lo, double hi, const fs::path& file, double lower, double& mode) {
    ld::io::CsvTable tb({"x", "pdf"});
    if (s.size() >= 3) {
      const auto at = ld::analysis::linspace(lo, hi, 200);
      ld::analysis::KdeOptions ko;
      ko.lower_bound = lower;
      const auto f = ld::analysis::gaussian_kde(s, at, ko);
      for (std::size_t q = 0; q < at.size(); ++q) tb.add_row({at[q], f[q]});
      mode = ld::analysis::mode_of(at, f);
    }
    tb.write(file);
  };
  double dummy = 0;
  kde_table(horn_r, 0.0, 3.0, out / "horn_radius_pdf.csv", 0.0, dummy);
  kde_table(dz_path, 0.0, 60.0, out / "horn_dz_pdf.csv", 0.0, mode_dz);
  kde_table(dx_path, 0.0, 120.0, out / "horn_dx_pdf.csv", 0.0, mode_dx);
  kde_table(ratio, 0.0, 3.0, out / "horn_ratio_pdf.csv", 0.0, mode_ratio);
  {
    const auto hg = ld::analysis::histogram(horn_phi, 0.0, 360.0, 24);
    ld::io::CsvTable tb({"phi_deg", "frequency", "count"});
    for (std::size_t b = 0; b < hg.centres.size(); ++b) tb.add_row({hg.centres[b], hg.frequency[b], hg.counts[b]});
    tb.write(out / "horn_angle_hist.csv");
    if (!horn_phi.empty()) {
      std::size_t c = 0;
      for (std::size_t q = 0; q < horn_phi.size(); ++q) c += horn_r[q] > 1.0 && horn_phi[q] < 180.0;
      frac_upstream_periphery = static_cast<double>(c) / static_cast<double>(horn_phi.size());
    }
  }
  {
    ld::io::CsvTable tb({"id", "t", "x", "y", "z"});
    const std::size_t shown = std::min<std::size_t>(horn_ids.size(), 40);
    for (std::size_t q = 0; q < shown; ++q) {
      const auto& tr = tracks.track(horn_ids[q * horn_ids.size() / shown]);
      for (std::size_t s = 0; s < tr.t.size() && tr.t[s] <= t_horn_frame + 1e-9; ++s)
        tb.add_row({static_cast<double>(tr.id), tr.t[s], tr.x[s], tr.y[s], tr.z[s]});
    }
    tb.write(out / "horn_trajectories.csv");
  }
  // Force PDFs per plane (grains crossing downstream).
  if (session_stepped || !resuming) {
    std::vector<std::string> cols{"F"};
    for (std::size_t q = 0; q < planes.size(); ++q) cols.push_back("x" + std::to_string(q));
    double fmax = 1e-12;
    for (std::size_t q = 0; q < planes.size(); ++q)
      for (double v : plane_fx[q]) fmax = std::max(fmax, std::abs(v));
    for (std::size_t q = 0; q < planes.size(); ++q)
      for (double v : plane_fz[q]) fmax = std::max(fmax, std::abs(v));
    const auto at = ld::analysis::linspace(-fmax, fmax, 201);
    ld::io::CsvTable tx(cols), tz(cols);
    std::vector<std::vector<double>> px(planes.size()), pz(planes.size());
    for (std::size_t q = 0; q < planes.size(); ++q) {
      px[q] = plane_fx[q].size() >= 3 ? ld::analysis::gaussian_kde(plane_fx[q], at) : std::vector<double>(at.size(), 0.0);
      pz[q] = plane_fz[q].size() >= 3 ? ld::analysis::gaussian_kde(plane_fz[q], at) : std::vector<double>(at.size(), 0.0);
    }
    for (std::size_t a = 0; a < at.size(); ++a) {
      std::vector<double> rx{at[a]}, rz{at[a]};
      for (std::size_t q = 0; q < planes.size(); ++q) rx.push_back(px[q][a]), rz.push_back(pz[q][a]);
      tx.add_row(rx), tz.add_row(rz);
    }
    tx.write(out / "force_pdf_x.csv");
    tz.write(out / "force_pdf_z.csv");
  }

  // ---- phase 4: fixed bed (the paper: grain density increased after 2.5 t_c) ---------------------
  // Every grain's mass and inertia are multiplied by fixed_bed_mass and gravity is switched
  // off (the weight would crush the contacts); the fluid keeps feeling the bed through the
  // two-way drag, which does not depend on the grain mass. Reynolds stresses are averaged
  // over every fluid step in the dune's symmetry plane z = zc at stations x = x_crest + f L.
  const std::vector<double> stations{-1.5, -1.2, -0.9, -0.6, -0.3, 0.0};
  double fixed_wall = 0.0, uv_max = NAN, uv_max_at = NAN, fixed_disp = NAN;
  long long fixed_samples = 0;
  const double u_star_ref = spin.u_tau;
  if (p.fixed_bed > 0 && final_geom.found && !stopped_early) {
    const double w0 = ld::wall_seconds();
    const FrozenBedCheck frozen(grains);
    ld::examples::scale_grain_inertia(grains, p.fixed_bed_mass);
    grains.set_gravity(ld::Vec3::Zero());
    const auto& fg = sim.fluid().grid();
    const int ny = fg.ny(), nxg = fg.nx(), nzg = fg.nz();
    const int kc = std::clamp(static_cast<int>(std::floor(final_geom.centroid.z / fg.dz())), 0, nzg - 1);
    std::vector<int> ist;
    for (double f : stations) {
      const double xs = final_geom.x_crest + f * final_geom.length;
      ist.push_back(((static_cast<int>(std::floor(xs / fg.dx())) % nxg) + nxg) % nxg);
    }
    std::vector<double> su(ist.size() * ny, 0.0), sv(su.size(), 0.0), suu(su.size(), 0.0), svv(su.size(), 0.0), suv(su.size(), 0.0);
    const double t_fix0 = sim.time();
    ld::ProgressReporter fprog(std::cerr, 0.0, p.fixed_bed, p.preset + " fixed bed", progress_options(cl));
    while (sim.time() - t_fix0 < p.fixed_bed - 1e-12) {
      sim.step();
      const auto& fl = sim.fluid();
      for (std::size_t q = 0; q < ist.size(); ++q)
        for (int j = 0; j < ny; ++j) {
          const int i = ist[q];
          const double u = 0.5 * (fl.u()(i, j, kc) + fl.u()(i + 1, j, kc)), v = 0.5 * (fl.v()(i, j, kc) + fl.v()(i, j + 1, kc));
          const std::size_t c = q * ny + j;
          su[c] += u, sv[c] += v, suu[c] += u * u, svv[c] += v * v, suv[c] += u * v;
        }
      ++fixed_samples;
      fprog.update(sim.time() - t_fix0, sim.steps());
    }
    fprog.finish(sim.time() - t_fix0, sim.steps());
    fixed_disp = frozen.max_displacement(grains, p);
    ld::io::CsvTable prof({"station", "x_over_L", "y", "y_d_over_delta", "u_mean_over_ustar", "uu_plus", "vv_plus", "minus_uv_plus"});
    const double n = static_cast<double>(std::max<long long>(fixed_samples, 1)), us2 = u_star_ref * u_star_ref, delta = 0.5 * p.ly;
    uv_max = -1e300;
    for (std::size_t q = 0; q < ist.size(); ++q) {
      const double xs = (ist[q] + 0.5) * fg.dx();
      const double h = map.height_at(xs, final_geom.centroid.z);
      for (int j = 0; j < ny; ++j) {
        const std::size_t c = q * ny + j;
        const double mu = su[c] / n, mv = sv[c] / n;
        const double uu = suu[c] / n - mu * mu, vv = svv[c] / n - mv * mv, uv = suv[c] / n - mu * mv;
        const double y = fg.yc(j);
        if (y < h || y > delta) continue;  // inside the bed, or the upper half
        prof.add_row({static_cast<double>(q), stations[q], y, (y - h) / delta, mu / u_star_ref, uu / us2, vv / us2, -uv / us2});
        if (-uv / us2 > uv_max) uv_max = -uv / us2, uv_max_at = stations[q];
      }
    }
    prof.write(out / "fixed_bed_profiles.csv");
    fixed_wall = ld::wall_seconds() - w0;
  }

  // ---- summary --------------------------------------------------------------------------------
  const bool paper = p.preset.rfind("paper", 0) == 0;
  // Extrapolation to the preset's whole run: spin-up and pour at their measured cost per
  // simulated second over the preset's durations, the coupled phase to 3 t_c (measured t_c
  // once a completed run's shape has been stable past 2.5 t_c, the paper's ~8 s otherwise).
  const bool tc_trusted = ts.stable && std::isfinite(tc) && !stopped_early && t_final >= 2.5 * tc;
  const double tc_for_extrapolation = tc_trusted ? tc : p.full_tc;
  const double spin_rate = spin.time > 0 && !spin.reused ? spin.wall / spin.time : 0.0;
  const double pour_rate = p.t_pour > 0 ? pour_wall / p.t_pour : 0.0;
  const double extrapolated_h =
      (spin_rate * p.full_spinup + pour_rate * p.full_pour + sec_per_sim_sec * 3.0 * tc_for_extrapolation) / 3600.0;
  ld::io::JsonObject summary, timers, params, paperj;
  summary.set("preset", p.preset).set("equations", p.equations).set("forces", p.forces);
  summary.set("grains_initial", static_cast<long long>(initial_ids.size()));
  summary.set("grains_final", static_cast<long long>(grains.size()));
  summary.set("t_c", tc);
  summary.set("celerity", ts.celerity);
  summary.set("L_eq_over_Ldrag", ts.length_eq / l_drag);
  summary.set("W_eq_over_Ldrag", ts.width_eq / l_drag);
  summary.set("Lh_eq_over_Ldrag", ts.horn_length_eq / l_drag);
  summary.set("horns_detected", horn_geom.horns_detected || final_geom.horns_detected);  // at the horn-measurement frame
  summary.set("horns_at_end", final_geom.horns_detected);
  // Whole run over all its sessions: spin-up (0 when reused) + pour + coupled + fixed bed.
  const double run_wall = spin.wall + pour_wall + st.wall_coupled + fixed_wall;
  summary.set("wall_seconds", run_wall);
  summary.set("session_wall_seconds", ld::wall_seconds() - wall_start);
  summary.set("seconds_per_simulated_second", sec_per_sim_sec);
  if (paper) {
    summary.set("extrapolated_wall_hours", extrapolated_h);
    summary.set("extrapolation_t_c", tc_for_extrapolation);
    summary.set("spinup_seconds_per_simulated_second", spin_rate);
    summary.set("pour_seconds_per_simulated_second", pour_rate);
  }
  summary.set("completed", !stopped_early);
  summary.set("simulated_time", t_final);
  summary.set("t_end", t_end);
  summary.set("t_over_tc_final", std::isfinite(tc) ? t_final / tc : std::numeric_limits<double>::quiet_NaN());
  summary.set("t_horns_over_tc", ts.t_horns / tc);
  summary.set("t_stable_over_tc", ts.t_stable / tc);
  summary.set("shape_stable", ts.stable);
  summary.set("celerity_stderr", ts.celerity_fit.slope_stderr);
  summary.set("L_final_over_Ldrag", final_geom.length / l_drag);
  summary.set("W_final_over_Ldrag", final_geom.width / l_drag);
  summary.set("Lh_final_over_Ldrag", final_geom.horn_length / l_drag);
  summary.set("fixed_bed_seconds", p.fixed_bed);
  summary.set("fixed_bed_samples", fixed_samples);
  summary.set("fixed_bed_max_grain_displacement_m", fixed_disp);
  summary.set("fixed_bed_max_minus_uv_plus", uv_max);
  summary.set("fixed_bed_max_minus_uv_at_x_over_L", uv_max_at);
  summary.set("fixed_bed_wall_seconds", fixed_wall);
  summary.set("pile_height_mm", pile_geom.h_crest * 1e3);
  summary.set("pile_L_mm", pile_geom.length * 1e3);
  summary.set("pile_W_mm", pile_geom.width * 1e3);
  summary.set("pile_radius_target_mm", p.pile_radius * 1e3);
  summary.set("horn_grains", static_cast<long long>(horn_ids.size()));
  summary.set("horn_frame_time", t_horn_frame);
  summary.set("horn_frame_horns_detected", horn_geom.horns_detected);
  summary.set("dune_dissolved_at", t_dissolved);
  summary.set("horns_ever_detected", std::isfinite(ts.t_horns));
  summary.set("horn_grains_upstream_periphery_fraction", frac_upstream_periphery);
  summary.set("mode_dz_path_over_Ldrag", mode_dz);
  summary.set("mode_dx_path_over_Ldrag", mode_dx);
  summary.set("mode_dz_over_dx", mode_ratio);
  summary.set("grains_crossing_planes", std::vector<double>{flux.total_net(0), flux.total_net(1), flux.total_net(2), flux.total_net(3)});
  summary.set("flux_planes_x", planes);
  summary.set("u_tau_spinup", spin.u_tau);
  summary.set("u_tau_final", std::sqrt(std::abs(sim.fluid().wall_shear_stress())));
  summary.set("shields_measured", std::abs(sim.fluid().wall_shear_stress()) / ((p.rho_p / p.rho_f - 1) * 9.81 * p.d));
  summary.set("re_bulk", sim.fluid().bulk_velocity() * p.ly / p.nu);
  summary.set("spinup_wall_seconds", spin.wall);
  summary.set("spinup_reused", spin.reused);
  summary.set("pour_wall_seconds", pour_wall);
  summary.set("t_hold", p.t_hold);
  summary.set("hold_wall_seconds", hold_wall);
  summary.set("hold_max_grain_displacement_m", hold_disp);
  summary.set("coupled_wall_seconds", st.wall_coupled);
  summary.set("coupled_steps", st.steps_coupled);
  summary.set("median_step_seconds", median(step_wall));
  summary.set("threads", ld::max_threads());
  summary.set("shields_advisor", adv.shields);
  summary.set("galileo", adv.galileo);
  summary.set("impact_number", adv.impact_number);
  for (const auto& ph : sim.timers().phases()) timers.set(ph.name + "_s", ph.seconds);
  for (const auto& ph : sim.fluid().timers().phases()) timers.set("fluid_" + ph.name + "_s", ph.seconds);
  summary.set("phase_seconds_this_session", timers);
  params.set("lx", p.lx).set("ly", p.ly).set("lz", p.lz).set("nx", p.nx).set("ny", p.ny).set("nz", p.nz);
  params.set("expansion_ratio", p.expansion_ratio).set("first_cell", p.first_cell).set("u_bulk", p.u_bulk);
  params.set("d", p.d).set("rho_p", p.rho_p).set("youngs", p.youngs).set("poisson", p.poisson);
  params.set("restitution", p.restitution).set("friction", p.friction).set("wall_friction", p.wall_friction).set("pour_wall_friction", p.pour_wall_friction).set("rolling", p.rolling).set("wall_rolling", p.wall_rolling).set("dem_dt", p.dem_dt);
  params.set("grains", p.grains).set("pile_radius", p.pile_radius).set("pile_x", p.pile_x).set("t_pour", p.t_pour);
  params.set("t_spinup", p.t_spinup).set("frame_dt", p.frame_dt).set("flux_interval", p.flux_interval);
  params.set("recirculate", p.recirculate).set("d_spread", p.d_spread);
  params.set("bed_bin", p.bed_bin).set("threshold", p.threshold).set("cfl", p.cfl).set("seed", p.seed);
  summary.set("parameters", params);
  ld::examples::write_summary(out, summary);

  // ---- report.md beside the paper's values ------------------------------------------------------
  {
    std::ostringstream r;
    auto num = [](double v, const char* f = "%.3g") { return std::isfinite(v) ? fmt(v, f) : std::string("n/a"); };
    r << "# lesdem-barchan report: preset `" << p.preset << "`\n\n";
    r << "Run " << (stopped_early ? "**stopped early** (max_wall_minutes) at " : "completed at ") << num(t_final) << " s of coupled time";
    if (std::isfinite(tc)) r << " = " << num(t_final / tc) << " t_c";
    r << "; " << initial_ids.size() << " grains poured, " << grains.size() << " in the channel at the end"
      << (p.recirculate ? " (recirculating: grains leaving at the outlet re-enter at the inlet; the paper: none enter). "
                        : ". ")
      << "Wall time " << num(run_wall) << " s over all sessions (spin-up " << num(spin.wall) << " s, pour " << num(pour_wall)
      << " s, coupled " << num(st.wall_coupled) << " s, fixed bed " << num(fixed_wall) << " s) on " << ld::max_threads()
      << " thread(s).\n\n";
    r << "| quantity | this run | paper (Alvarez & Franklin 2020) |\n|---|---|---|\n";
    r << "| Shields number theta (spin-up / final) | " << num(spin.u_tau * spin.u_tau / (1.5 * 9.81 * p.d)) << " / "
      << num(std::abs(sim.fluid().wall_shear_stress()) / (1.5 * 9.81 * p.d)) << " | 0.04 (case 1), 0.06 (case 2) |\n";
    r << "| initial pile: height, L, W (mm) | " << num(pile_geom.h_crest * 1e3) << ", " << num(pile_geom.length * 1e3) << ", "
      << num(pile_geom.width * 1e3) << " | conical, R = 25 mm (L = W = 50 mm) |\n";
    r << "| celerity C (mm/s) | " << num(ts.celerity * 1e3) << " | (Fig. 4; t_c ~ 8 s in case 1) |\n";
    r << "| t_c = L_eq / C (s) | " << num(tc) << " | ~8 s (case 1: 0.13 s = 0.016 t_c) |\n";
    r << "| L_eq / L_drag | " << num(ts.length_eq / l_drag) << " | Fig. 4(a) (graph only) |\n";
    r << "| W_eq / L_drag | " << num(ts.width_eq / l_drag) << " | Fig. 4(b) (graph only) |\n";
    r << "| L_h,eq / L_drag | " << num(ts.horn_length_eq / l_drag) << " | Fig. 5 (graph only) |\n";
    r << "| horns detected (horn-measurement frame t = " << num(t_horn_frame) << " s / at the end) | "
      << (horn_geom.horns_detected ? "yes" : "no") << " / " << (final_geom.horns_detected ? "yes" : "no") << " | yes / yes |\n";
    r << "| dune keeps > 50 % of its volume until (s) | " << (std::isfinite(t_dissolved) ? num(t_dissolved) : std::string("the end"))
      << " | the end (\"loses a little mass\") |\n";
    r << "| horns appear, t / t_c | " << num(ts.t_horns / tc) << " | ~0.5 (experiments) |\n";
    r << "| shape stops changing, t / t_c | " << num(ts.t_stable / tc) << (ts.stable ? "" : " (not yet stable)") << " | 2.5 |\n";
    r << "| horn grains from r/R > 1, 0-180 deg | " << num(100 * frac_upstream_periphery) << " % of " << horn_ids.size()
      << " | most (15-70 and 120-170 deg) |\n";
    r << "| mode of Delta_z / L_drag (path) | " << num(mode_dz) << " | 11-13 |\n";
    r << "| mode of Delta_z / Delta_x | " << num(mode_ratio) << " | ~0.5 |\n";
    r << "| grains crossing planes x = ";
    for (double x : planes) r << num(x * 1e3) << " ";
    r << "mm (net) | ";
    for (std::size_t q = 0; q < planes.size(); ++q) r << num(flux.total_net(q)) << " ";
    r << "| Fig. 13 (flux rises toward the crest) |\n";
    if (fixed_samples > 0)
      r << "| fixed-bed max of -u'v' / u*^2 over the stoss stations (x/L where) | " << num(uv_max) << " (x/L = " << num(uv_max_at)
        << ", " << fixed_samples << " fields, " << num(p.fixed_bed) << " s) | ~1.1 at -1.2 < x/L < -0.6 (10,000 fields) |\n";
    else
      r << "| fixed-bed -u'v' max / u*^2 | not run | ~1.1 at -1.2 < x/L < -0.6 |\n";
    r << "| cost: wall s per simulated s (coupled) | " << num(sec_per_sim_sec) << " | |\n";
    if (paper)
      r << "| extrapolated wall hours (spin-up " << num(p.full_spinup) << " s + pour " << num(p.full_pour) << " s + 3 t_c, t_c = "
        << num(tc_for_extrapolation) << " s) | " << num(extrapolated_h) << " | |\n";
    r << "\nPhase wall times (this session): ";
    for (const auto& ph : sim.timers().phases()) r << ph.name << " " << num(ph.seconds) << " s; ";
    r << "spin-up " << num(spin.wall) << " s" << (spin.reused ? " (reused)" : "") << "; pour " << num(pour_wall) << " s.\n";
    r << "\nFigures: see the PNG files beside this report (top views, L/W/L_h vs t/t_c, trajectories, PDFs, flux, forces).\n";
    ld::io::write_text_atomically(out / "report.md", r.str());
  }

  // ---- plots -------------------------------------------------------------------------------------
  ld::examples::run_python_plot("lesdem-barchan", LESDEM_BARCHAN_PLOT_SCRIPT,
                                 "'" + out.string() + "' '" + LESDEM_SCRIPTS_DIR + "'", quiet);
  if (!quiet) std::cout << summary.str() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "reduced", "out/barchan", "lesdem-barchan: CFD-DEM barchan dune from a conical pile (Alvarez & Franklin 2020)",
      preset_list(),
      "\nkeys for --set: lx ly lz nx ny nz expansion_ratio first_cell u_bulk u_tau_guess cw cfl max_fluid_dt\n"
      "  rolling wall_rolling friction wall_friction pour_wall_friction restitution youngs d_spread dem_dt grains pile_radius pile_x pour_packing t_pour t_hold t_spinup t_end\n"
      "  frame_dt flux_interval vtk_dt vtk_fluid_dt bed_bin threshold checkpoint_minutes max_wall_minutes\n"
      "  expected_tc fixed_bed fixed_bed_mass seed spinup_from recirculate equations forces\n",
      [](const ld::io::CommandLine& cl) {
        const Params p = make_preset(cl);
        cl.check_all_used();
        if (p.forces == "paper+lift") return run<BarchanLift>(cl, p);
        return p.equations == "volume-averaged" ? run<BarchanAveraged>(cl, p) : run<Barchan>(cl, p);
      });
}
