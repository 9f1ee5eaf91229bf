// SPDX-License-Identifier: MIT
// The part of the tutorial programs that does not depend on the policies a scene chooses:
// the pile (built and settled), the start of the flow, the run loop and the outputs
// (summary.json, history.csv, grains.csv, grains_*.vtp + grains.pvd, and for scenes with a
// fluid fluid.vtr + profile.csv). Each stepN_*.cpp names one scene type and calls run_program.
#pragma once
#include <lesdem/lesdem.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

namespace tutorial {
namespace ld = lesdem;
namespace fs = std::filesystem;
using ld::Vec3;

// The box (m): x streamwise and periodic, y up (floor and lid), z spanwise and periodic.
inline constexpr double lx = 0.03, ly = 0.012, lz = 0.015;
// Water and gravity (SI).
inline constexpr double rho_f = 1000.0, nu = 1e-6, g = 9.81;

/// The run's numbers; each can be changed with --set key=value.
struct Params {
  int grains = 400;               // grains in the pile
  double diameter = 5e-4;         // m
  double rho_p = 2500.0;          // grain density, kg/m^3 (glass)
  double rolling = 0.2;           // rolling-resistance coefficient mu_r
  double t_settle = 0.15;         // s of DEM alone: the pile collapses and settles
  double t_flow = 0.5;            // s of flow over the settled pile (scenes with a fluid)
  double bulk_velocity = 0.15;    // m/s, held by the ConstantFlowRate forcing
  double dt_dem = 5e-6;           // DEM step, s
  double dt_out = 0.05;           // s between VTK frames
  int nx = 32, ny = 16, nz = 16;  // fluid cells
};

inline Params read_params(const ld::io::CommandLine& cl) {
  Params p;
  if (cl.preset() == "smoke") {  // seconds, for the test suite
    p.grains = 60, p.t_settle = 0.04, p.t_flow = 0.01, p.dt_out = 0.005;
    p.nx = 16, p.ny = 8, p.nz = 8;
  } else if (cl.preset() != "default") {
    throw ld::Error("--preset", cl.preset(), "default or smoke");
  }
  // Each key is read with its accepted range: a bad value is an error naming the key, the
  // value and the range (exit status 2), never a silent fallback, a hang or a NaN run. The
  // bounds beyond the physical ones refuse the absurd (a 1e-300 s step, a 1e300 s run).
  p.grains = cl.get_int("grains", p.grains, 1, 100000);          // and a pile that fits: build_pile
  p.diameter = cl.get("diameter", p.diameter, 1e-5, 0.25 * ly);  // m
  p.rho_p = cl.get("rho_p", p.rho_p, 1.0, 1e5);                  // kg/m^3
  p.rolling = cl.get("rolling", p.rolling, 0.0, 10.0);
  p.t_settle = cl.get("t_settle", p.t_settle, 0.0, 1e4);         // s
  p.t_flow = cl.get("t_flow", p.t_flow, 0.0, 1e4);               // s
  p.bulk_velocity = cl.get("bulk_velocity", p.bulk_velocity, -100.0, 100.0);  // m/s (< 0: a reversed flow)
  p.dt_dem = cl.get("dt_dem", p.dt_dem, 1e-9, 1e-3);             // s
  p.dt_out = cl.get("dt_out", p.dt_out, 1e-6, 1e4);              // s
  p.nx = cl.get_int("nx", p.nx, 1, 1024), p.ny = cl.get_int("ny", p.ny, 4, 1024), p.nz = cl.get_int("nz", p.nz, 1, 1024);
  cl.check_all_used();  // a misspelt --set key is an error, not silently ignored
  return p;
}

/// The grains' system: glass beads (Hertz-Mindlin, the library's defaults: E = 5 MPa,
/// e = 0.1, mu = 0.6) on a floor under a lid, periodic in x and z. The rolling policy gets
/// its coefficient when the scene has one (rolling::None has no parameters).
template <class Grains>
Grains make_grains(const Params& p) {
  ld::dem::SystemConfig cfg;
  cfg.domain.lo = Vec3::Zero();
  cfg.domain.hi = Vec3(lx, ly, lz);
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(ly)};
  cfg.gravity = Vec3(0.0, -g, 0.0);
  typename Grains::rolling_type rolling{};
  if constexpr (requires { rolling.coefficient; }) rolling.coefficient = p.rolling;
  return Grains(typename Grains::contact_type{}, cfg, rolling);
}

/// The channel flow: the scene's Fluid type on a grid of nx x ny x nz cells over the box.
template <class Fluid>
Fluid make_fluid(const Params& p) {
  using Grid = typename Fluid::grid_type;
  return Fluid(Grid(lx, ly, lz, p.nx, p.ny, p.nz), ld::fluid::FluidProperties{rho_f, nu}, {},
               {.bulk_velocity = p.bulk_velocity});
}

/// Builds the pile: grains stacked on a loose cubic lattice (gaps of 2% of a diameter,
/// centres jittered by up to 5%) inside a 30-degree cone on the floor at x = lx/4, lowest
/// layers first. Released at rest, the stack collapses and settles into a heap. Throws
/// lesdem::Error when the cone for p.grains would be wider than the box's span lz (it would
/// overlap its own periodic image).
template <class Grains>
void build_pile(Grains& grains, const Params& p) {
  const double d = p.diameter, s = 1.02 * d, r = 0.5 * d, slope = std::tan(30.0 * std::numbers::pi / 180.0);
  const double max_height = 0.5 * lz * slope;  // the cone's base radius height / slope at most lz / 2
  std::vector<Vec3> sites;
  for (double height = 2 * d; sites.size() < static_cast<std::size_t>(p.grains); height += d) {
    if (height > max_height)
      throw ld::Error("grains", std::to_string(p.grains),
                      "[1, " + std::to_string(sites.size()) + "] for diameter = " + ld::detail::to_text(d) +
                          " m (a larger pile is wider than the box's span lz)");
    sites.clear();
    const int n = static_cast<int>(height / slope / s) + 1;
    for (int j = 0; r + j * s < height; ++j)
      for (int i = -n; i <= n; ++i)
        for (int k = -n; k <= n; ++k)
          if (std::hypot(i * s, k * s) <= (height - j * s) / slope) sites.emplace_back(i * s, r + j * s + 0.01 * d, k * s);
  }
  std::stable_sort(sites.begin(), sites.end(), [](const Vec3& a, const Vec3& b) { return a.y() < b.y(); });
  ld::dem::insertion::Random jitter(2020);
  for (int n = 0; n < p.grains; ++n) {
    const Vec3 x = sites[n] + Vec3(0.25 * lx + jitter.uniform(-0.05, 0.05) * d, 0.0, 0.5 * lz + jitter.uniform(-0.05, 0.05) * d);
    grains.add_grain(x, r, p.rho_p);
  }
}

/// Scene-wide numbers the history and the summary report.
struct Measures {
  double kinetic_energy = 0, centroid_x = 0, top = 0;
  int moved = 0;  // grains more than one diameter from where the pile settled
};
template <class Grains>
Measures measure(const Grains& grains, const std::vector<Vec3>& settled, double d) {
  Measures m;
  const auto& q = grains.particles();
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Vec3 x = q.template get<ld::dem::field::Position>(i);
    m.centroid_x += x.x() / static_cast<double>(grains.size());
    m.top = std::max(m.top, x.y() + q.template get<ld::dem::field::Radius>(i));
    const auto id = static_cast<std::size_t>(q.template get<ld::dem::field::GlobalId>(i));
    if (id < settled.size()) {
      Vec3 dx = x - settled[id];
      dx.x() -= lx * std::round(dx.x() / lx);  // periodic: the shortest image
      dx.z() -= lz * std::round(dx.z() / lz);
      m.moved += dx.norm() > d;
    }
  }
  m.kinetic_energy = grains.kinetic_energy();
  return m;
}

/// Grains as a VTK point cloud (open the .pvd in ParaView, Point Gaussian with "radius").
template <class Grains>
void write_grains_vtk(const fs::path& file, const Grains& grains) {
  const auto& q = grains.particles();
  ld::io::write_vtp(file, q.template column<ld::dem::field::Position>(),
                    {ld::io::VtkArray("radius", q.template column<ld::dem::field::Radius>()),
                     ld::io::VtkArray("velocity", q.template column<ld::dem::field::Velocity>(), 3),
                     ld::io::VtkArray("global_id", q.template column<ld::dem::field::GlobalId>())});
}

/// The fluid at cell centres as a VTK rectilinear grid (velocity, pressure, eddy viscosity),
/// and the plane-averaged streamwise velocity profile u(y) as CSV. Index conventions:
/// fluid/field.hpp.
template <class Fluid>
void write_fluid(const fs::path& dir, const Fluid& f) {
  const auto& gr = f.grid();
  const int nx = gr.nx(), ny = gr.ny(), nz = gr.nz();
  ld::io::CsvTable profile({"y", "u_mean"});
  for (int j = 0; j < ny; ++j) {
    double s = 0;
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) s += f.u()(i, j, k);
    profile.add_row({gr.yc(j), s / (nx * nz)});
  }
  ld::io::write_flow_vtr(dir / "fluid.vtr", f);
  profile.write(dir / "profile.csv");
}

/// Pour and settle the pile (DEM alone), then, when the scene has a fluid, run the flow
/// over it through lesdem::run; write every output into `out`.
template <class Scene>
void run(Scene& sim, const Params& p, const fs::path& out, bool quiet) {
  fs::create_directories(out);
  auto& grains = sim.grains();
  build_pile(grains, p);
  if (!quiet) ld::describe(sim, std::cout);
  const double wall0 = ld::wall_seconds();

  std::vector<Vec3> settled;  // by global id, filled once the pile has settled
  ld::io::CsvTable history({"t", "kinetic_energy", "centroid_x", "top", "moved"});
  ld::io::PvdCollection pvd(out / "grains.pvd");
  int frame = 0;
  auto record = [&](double t) {
    const Measures m = measure(grains, settled, p.diameter);
    history.add_row({t, m.kinetic_energy, m.centroid_x, m.top, static_cast<double>(m.moved)});
  };
  auto snapshot = [&](double t) {
    const std::string name = "grains_" + std::to_string(frame++) + ".vtp";
    write_grains_vtk(out / name, grains);
    pvd.add(t, name);
    pvd.write();
  };

  // 1. Settle the pile: DEM steps only (for a pure-DEM scene, sim.step() is exactly this).
  const long long every = std::max(1LL, std::llround(p.dt_out / p.dt_dem));
  while (grains.time() < p.t_settle) {
    if constexpr (Scene::has_fluid) grains.step(p.dt_dem);
    else sim.step();
    if (grains.steps() % every == 0) record(grains.time()), snapshot(grains.time());
  }
  const double ke_settled = grains.kinetic_energy();
  settled.resize(grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i)
    settled[static_cast<std::size_t>(grains.particles().template get<ld::dem::field::GlobalId>(i))] =
        grains.particles().template get<ld::dem::field::Position>(i);
  const Measures at_rest = measure(grains, settled, p.diameter);

  // 2. The flow over the pile: lesdem::run steps the scene; observers record and write.
  ld::io::JsonObject summary;
  if constexpr (Scene::has_fluid) {
    auto& fluid = sim.fluid();
    if constexpr (Scene::fluid_type::has_nu_t) {
      // A turbulent start for an LES: Dean's correlation gives the friction velocity.
      const double re_tau = 0.09 * std::pow(p.bulk_velocity * ly / nu, 0.88);
      fluid.set_turbulent(p.bulk_velocity, re_tau * nu / (0.5 * ly));
    } else {
      fluid.set_laminar(p.bulk_velocity);
    }
    const double t0 = sim.time();
    const auto result = ld::run(
        sim, t0 + p.t_flow, [](auto&, const std::string&) {},
        [&](auto& s) { record(grains.time()), (void)s; },
        ld::every(p.dt_out, [&](auto& s) { snapshot(grains.time()), (void)s; }, t0 + p.dt_out));
    write_fluid(out, fluid);
    summary.set("flow_steps", result.steps).set("dem_substeps_per_fluid_step", sim.substeps())
        .set("fluid_dt_s", sim.last_dt()).set("bulk_velocity_m_s", fluid.bulk_velocity())
        .set("wall_shear_stress_m2_s2", fluid.wall_shear_stress())
        .set("max_fluid_velocity_m_s", fluid.max_velocity()).set("max_divergence", fluid.max_divergence());
  }
  record(grains.time());
  snapshot(grains.time());
  const Measures end = measure(grains, settled, p.diameter);

  ld::io::CsvTable final_grains({"x", "y", "z", "radius", "vx", "vy", "vz", "global_id"});
  const auto& q = grains.particles();
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const Vec3 x = q.template get<ld::dem::field::Position>(i), v = q.template get<ld::dem::field::Velocity>(i);
    final_grains.add_row({x.x(), x.y(), x.z(), q.template get<ld::dem::field::Radius>(i), v.x(), v.y(), v.z(),
                          static_cast<double>(q.template get<ld::dem::field::GlobalId>(i))});
  }
  final_grains.write(out / "grains.csv");
  history.write(out / "history.csv");
  summary.set("scene", ld::type_name<Scene>()).set("grains", grains.size())
      .set("dem_steps", static_cast<long long>(grains.steps())).set("simulated_dem_time_s", grains.time())
      .set("settled_kinetic_energy_J", ke_settled).set("pile_top_settled_m", at_rest.top)
      .set("pile_top_end_m", end.top).set("centroid_shift_m", end.centroid_x - at_rest.centroid_x)
      .set("grains_moved_one_diameter", end.moved).set("vtk_frames", frame)
      .set("wall_seconds", ld::wall_seconds() - wall0);
  ld::io::write_text_atomically(out / "summary.json", summary.str() + "\n");
  if (!quiet)
    std::cout << "pile top " << 1e3 * end.top << " mm, centroid moved " << 1e3 * (end.centroid_x - at_rest.centroid_x)
              << " mm, " << end.moved << " grains moved more than one diameter; outputs in " << out << "\n";
}

/// main() of every step: parse the command line, build the scene with `make`, run it.
/// Returns 0, or 2 with the message of a lesdem::Error (bad input).
template <class Make>
int run_program(int argc, char** argv, const std::string& step, const std::string& what, Make make) {
  try {
    ld::io::CommandLine cl(argc, argv, "default", "out/tutorial/" + step);
    if (cl.help()) {
      std::cout << cl.help_text(what, {{"default", "400 grains, 0.5 s of flow (about a minute)"},
                                       {"smoke", "60 grains, 0.01 s of flow (seconds; run by the tests)"}});
      return 0;
    }
    if (cl.threads() > 0) ld::set_threads(cl.threads());
    const Params p = read_params(cl);
    auto sim = make(p);  // built in place: a scene is not movable
    if (cl.check()) {    // --check: the scene built and the pile laid; nothing run or written
      build_pile(sim.grains(), p);
      std::cout << "parameters valid; keys:";  // every --set key read (tests/common/sweep_keys.sh)
      for (const auto& k : cl.keys_read()) std::cout << " " << k;
      std::cout << "\n";
      return 0;
    }
    run(sim, p, cl.out(), cl.quiet());
#ifdef LESDEM_TUTORIAL_PLOT_SCRIPT
    const std::string cmd = "/usr/bin/python3 '" LESDEM_TUTORIAL_PLOT_SCRIPT "' '" + cl.out() + "'" +
                            (cl.quiet() ? " >/dev/null 2>&1" : "");
    if (std::system(cmd.c_str()) != 0 && !cl.quiet()) std::cerr << "plots skipped (no matplotlib?): " << cmd << "\n";
#endif
    return 0;
  } catch (const ld::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}

}  // namespace tutorial
