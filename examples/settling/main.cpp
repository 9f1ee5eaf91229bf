// SPDX-License-Identifier: MIT
// lesdem-settling: grains settling through water, against closed-form references.
//   single     one 0.5 mm glass bead in still water: v(t) vs the closure's terminal velocity
//   suspension hindered settling of a periodic suspension vs Richardson-Zaki (gravity along
//              the periodic x axis, zero net fluid flux held by the flow-rate forcing)
//   bed        a fixed packed bed under a pressure drop vs Ergun (--set equations=volume-averaged:
//              with the volume-averaged fluid equations, whose balance Ergun is)
//   smoke      a few steps of each, for the test suite
// Built only from lesdem's public types; the drag closure is a type, chosen here at run time
// by --set closure=... among the shipped ones to compare them.
#include <lesdem/lesdem.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "example_support.hpp"
#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/drag/di_felice.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/drag/schiller_naumann.hpp"
#include "lesdem/coupling/drag/terminal_velocity.hpp"
#include "lesdem/coupling/drag/wen_yu.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

namespace ld = lesdem;
namespace cp = lesdem::coupling;
namespace fs = std::filesystem;

using Grid = ld::grid::ChannelGrid<ld::grid::UniformStretching>;
using Grains = ld::dem::System<ld::dem::contact::HertzMindlin>;

constexpr int max_grains = 20000;  // suspension: the most grains the rejection fill places

struct Params {
  double d = 5e-4, rho_p = 2500.0, rho_f = 1000.0, nu = 1e-6, g = 9.81;
  double t_end = 0.3, dt_fluid = 1e-3, dt_dem = 5e-6;
  double solid_fraction = 0.1;  // suspension
  double bed_velocity = 1e-3;   // bed: bulk (interstitial) velocity, m/s
  int grains = 0;               // suspension: 0 = from the solid fraction
  std::string closure = "schiller-naumann";
  std::string equations = "incompressible";  // bed: or "volume-averaged" (Ergun's own balance)
  bool quiet = false;
  bool check = false;  // --check: each case builds its scene and returns before the first step
};

static Grains make_grains(const ld::Vec3& hi, ld::Vec3 gravity, bool floor) {
  ld::dem::SystemConfig cfg;
  cfg.domain.hi = hi;
  cfg.domain.periodic = {true, false, true};
  cfg.gravity = gravity;
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(hi.y())};
  if (!floor) cfg.walls.clear();
  return Grains(ld::dem::contact::HertzMindlin{}, cfg);
}

// Random non-overlapping positions in a box (rejection; fine for the few thousand here).
static std::vector<ld::Vec3> random_fill(const ld::Vec3& lo, const ld::Vec3& hi, int n, double d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ld::Vec3> x;
  const ld::Vec3 len = hi - lo;
  for (long attempt = 0; static_cast<int>(x.size()) < n && attempt < 2000L * n; ++attempt) {
    const ld::Vec3 p = lo + ld::Vec3(u(rng) * len.x(), u(rng) * len.y(), u(rng) * len.z());
    bool ok = true;
    for (const auto& q : x) {
      ld::Vec3 r = p - q;
      r.x() -= len.x() * std::round(r.x() / len.x());  // periodic x and z
      r.z() -= len.z() * std::round(r.z() / len.z());
      if (r.squaredNorm() < 1.05 * d * d) { ok = false; break; }
    }
    if (ok) x.push_back(p);
  }
  if (static_cast<int>(x.size()) < n)
    throw ld::Error("suspension grains", std::to_string(n), "few enough to place without overlap (lower solid_fraction)");
  return x;
}

template <class Closure>
static ld::io::JsonObject run_single(const Params& P, const fs::path& out) {
  using Fluid = ld::fluid::ChannelFlow<Grid, ld::fluid::sgs::None, ld::fluid::forcing::ConstantPressureGradient>;
  using F = cp::Forces<cp::force::Drag<Closure>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::OneWay<cp::voidfraction::Kernel, F>>;
  const double lx = 0.02, ly = 0.08, lz = 0.02;
  Scene sim([&] { return Fluid(Grid(lx, ly, lz, 8, 32, 8), {P.rho_f, P.nu}); },
            make_grains(ld::Vec3(lx, ly, lz), ld::Vec3(0, -P.g, 0), false), {},
            ld::StepperConfig{.dem_dt = P.dt_dem, .fluid_dt = P.dt_fluid});
  sim.grains().add_grain(ld::Vec3(0.5 * lx, 0.9 * ly, 0.5 * lz), 0.5 * P.d, P.rho_p);
  const double ref = cp::drag::terminal_velocity(Closure{}, P.d, P.rho_p, P.rho_f, P.nu, P.g);
  if (P.check) return {};
  ld::io::CsvTable series({"t", "v"});
  ld::ProgressReporter progress(std::cerr, 0.0, P.t_end, "single",
                                {.mode = P.quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic});
  while (sim.time() < P.t_end - 1e-12) {
    sim.step();
    series.add_row({sim.time(), -sim.grains().particles().template get<ld::dem::field::Velocity>(0)[1]});
    progress.update(sim.time(), sim.steps());
  }
  progress.finish(sim.time(), sim.steps());
  series.write(out / "velocity.csv");
  const double v = series.data().back()[1];
  ld::io::JsonObject j;
  j.set("terminal_velocity", v).set("terminal_velocity_reference", ref)
      .set("terminal_velocity_rel_error", std::abs(v - ref) / ref).set("steps", sim.steps());
  return j;
}

template <class Closure>
static ld::io::JsonObject run_suspension(const Params& P, const fs::path& out) {
  using Fluid = ld::fluid::ChannelFlow<Grid, ld::fluid::sgs::None, ld::fluid::forcing::ConstantFlowRate>;
  using F = cp::Forces<cp::force::Drag<Closure>, cp::force::PressureGradient>;
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double lx = 0.008, ly = 0.008, lz = 0.008, vp = M_PI * P.d * P.d * P.d / 6;
  // Grains kept 1 mm from the walls: the measured region is a suspension, the walls only close the box.
  const double margin = 1e-3;
  // grains = N overrides the solid fraction, up to the count of the largest solid fraction
  // accepted (0.4) and at most max_grains (the rejection fill is quadratic in the count).
  const double per_fraction = lx * (ly - 2 * margin) * lz / vp;  // grains per unit solid fraction
  const int n_max = static_cast<int>(std::min(0.4 * per_fraction, static_cast<double>(max_grains)));
  if (P.grains > n_max)
    throw ld::Error("grains", std::to_string(P.grains),
                    "[0, " + std::to_string(n_max) + "] (0: from solid_fraction; at most a solid fraction of 0.4 and " +
                        std::to_string(max_grains) + " grains)");
  const double n_fraction = P.solid_fraction * per_fraction;
  if (P.grains == 0 && !(n_fraction >= 1 && n_fraction <= n_max))
    throw ld::Error("solid_fraction", ld::detail::to_text(P.solid_fraction),
                    "between one grain and " + std::to_string(n_max) + " grains of diameter " + ld::detail::to_text(P.d) +
                        " m in the box (or set grains)");
  const int n = P.grains > 0 ? P.grains : static_cast<int>(n_fraction);
  Scene sim([&] { return Fluid(Grid(lx, ly, lz, 8, 8, 8), {P.rho_f, P.nu}, {}, {.bulk_velocity = 0.0}); },
            make_grains(ld::Vec3(lx, ly, lz), ld::Vec3(-P.g, 0, 0), true), {},
            ld::StepperConfig{.dem_dt = P.dt_dem, .fluid_dt = P.dt_fluid});
  for (const auto& x : random_fill(ld::Vec3(0, margin, 0), ld::Vec3(lx, ly - margin, lz), n, P.d, 42))
    sim.grains().add_grain(x, 0.5 * P.d, P.rho_p);
  if (P.check) return {};
  ld::io::CsvTable series({"t", "mean_velocity"});
  ld::ProgressReporter progress(std::cerr, 0.0, P.t_end, "suspension",
                                {.mode = P.quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic});
  const double phi = n * vp / (lx * (ly - 2 * margin) * lz), eps = 1 - phi;
  // Settling velocity in the frame of zero net volume flux through the suspension (the frame
  // of Richardson-Zaki): v_s = eps (v_p - u_f), with u_f averaged over the suspended region
  // (the no-slip walls of the closed box carry the return flow in the grain-free margins).
  auto mean_vx = [&] {
    double s = 0;
    for (std::size_t i = 0; i < sim.grains().size(); ++i) s += sim.grains().particles().template get<ld::dem::field::Velocity>(i)[0];
    const auto& g = sim.fluid().grid();
    double uf = 0, vol = 0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        if (g.yc(j) > margin && g.yc(j) < ly - margin)
          for (int i = 0; i < g.nx(); ++i) uf += sim.fluid().u()(i, j, k) * g.dy(j), vol += g.dy(j);
    return -eps * (s / static_cast<double>(sim.grains().size()) - uf / vol);
  };
  double avg = 0;
  int samples = 0;
  while (sim.time() < P.t_end - 1e-12) {
    sim.step();
    const double v = mean_vx();
    series.add_row({sim.time(), v});
    if (sim.time() > 0.5 * P.t_end) avg += v, ++samples;
    progress.update(sim.time(), sim.steps());
  }
  progress.finish(sim.time(), sim.steps());
  series.write(out / "velocity.csv");
  const double ut = cp::drag::terminal_velocity(cp::drag::SchillerNaumann{}, P.d, P.rho_p, P.rho_f, P.nu, P.g);
  const double re = ut * P.d / P.nu, r75 = std::pow(re, 0.75);
  const double rz_n = (4.7 + 0.41 * r75) / (1 + 0.175 * r75);  // Rowe (1987)
  const double ref = ut * std::pow(eps, rz_n);
  const double v = samples ? avg / samples : mean_vx();
  ld::io::JsonObject j;
  j.set("grains", n).set("solid_fraction", phi).set("settling_velocity", v)
      .set("richardson_zaki_velocity", ref).set("richardson_zaki_exponent", rz_n)
      .set("settling_velocity_rel_error", std::abs(v - ref) / ref).set("single_grain_terminal_velocity", ut)
      .set("steps", sim.steps());
  return j;
}

template <class Closure, class Equations>
static ld::io::JsonObject run_bed_with(const Params& P, const fs::path& out) {
  using Fluid = ld::fluid::ChannelFlow<Grid, ld::fluid::sgs::None, ld::fluid::forcing::ConstantFlowRate,
                                       ld::fluid::time::LowStorageRK3<ld::fluid::time::ExplicitDiffusion>,
                                       ld::fluid::poisson::DefaultFft, Equations>;
  using F = cp::Forces<cp::force::Drag<Closure>>;
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double a = 0.55e-3;  // simple cubic lattice spacing: solid fraction pi/6 (d/a)^3
  const int nl = 8;
  const double lx = nl * a, ly = nl * a, lz = nl * a;
  if (!(P.d < a))
    throw ld::Error("diameter", ld::detail::to_text(P.d), "< " + ld::detail::to_text(a) + " m for the bed (its lattice spacing)");
  // Grains made immovable (density 1e12, no gravity): a fixed bed.
  Scene sim([&] { return Fluid(Grid(lx, ly, lz, 8, 16, 8), {P.rho_f, P.nu}, {}, {.bulk_velocity = P.bed_velocity}); },
            make_grains(ld::Vec3(lx, ly, lz), ld::Vec3::Zero(), false), {},
            ld::StepperConfig{.dem_dt = P.dt_fluid, .fluid_dt = P.dt_fluid});
  for (int i = 0; i < nl; ++i)
    for (int j = 0; j < nl; ++j)
      for (int k = 0; k < nl; ++k) sim.grains().add_grain(ld::Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), 0.5 * P.d, 1e12);
  sim.fluid().set_laminar(P.bed_velocity);
  if (P.check) return {};
  ld::io::CsvTable series({"t", "pressure_gradient"});
  ld::ProgressReporter progress(std::cerr, 0.0, P.t_end, "bed",
                                {.mode = P.quiet ? ld::ProgressMode::quiet : ld::ProgressMode::automatic});
  while (sim.time() < P.t_end - 1e-12) {
    sim.step();
    series.add_row({sim.time(), P.rho_f * sim.fluid().driving_acceleration()});
    progress.update(sim.time(), sim.steps());
  }
  progress.finish(sim.time(), sim.steps());
  series.write(out / "pressure_gradient.csv");
  const double phi = M_PI / 6 * std::pow(P.d / a, 3), eps = 1 - phi, mu = P.rho_f * P.nu, u = P.bed_velocity;
  // Ergun with the superficial velocity eps u; the single-phase equations balance beta u
  // instead of beta u / eps, i.e. eps times Ergun; the volume-averaged ones give Ergun itself.
  const double us = eps * u;
  const double ergun = 150 * mu * phi * phi * us / (eps * eps * eps * P.d * P.d) + 1.75 * P.rho_f * phi * us * us / (eps * eps * eps * P.d);
  const double model = Equations::volume_averaged ? ergun : (150 * phi * phi * mu / (eps * P.d * P.d) + 1.75 * phi * P.rho_f * u / P.d) * u;
  const double dpdx = series.data().back()[1];
  ld::io::JsonObject j;
  j.set("solid_fraction", phi).set("pressure_gradient", dpdx).set("ergun_superficial", ergun)
      .set("model_expectation", model).set("rel_error_vs_model", std::abs(dpdx - model) / model)
      .set("rel_error_vs_ergun", std::abs(dpdx - ergun) / ergun).set("steps", sim.steps())
      .set("equations", Equations::volume_averaged ? "volume-averaged" : "incompressible");
  return j;
}
template <class Closure>
static ld::io::JsonObject run_bed(const Params& P, const fs::path& out) {
  if (P.equations == "volume-averaged") return run_bed_with<Closure, ld::fluid::equations::VolumeAveraged>(P, out);
  return run_bed_with<Closure, ld::fluid::equations::Incompressible>(P, out);
}

template <template <class> class Run>
static ld::io::JsonObject dispatch(const Params& P, const fs::path& out) {
  if (P.closure == "schiller-naumann") return Run<cp::drag::SchillerNaumann>{}(P, out);
  if (P.closure == "gidaspow") return Run<cp::drag::Gidaspow>{}(P, out);
  if (P.closure == "difelice") return Run<cp::drag::DiFelice>{}(P, out);
  if (P.closure == "wenyu") return Run<cp::drag::WenYu>{}(P, out);
  throw ld::Error("closure", P.closure, "schiller-naumann, gidaspow, difelice, wenyu");
}
template <class C> struct Single { auto operator()(const Params& p, const fs::path& o) { return run_single<C>(p, o); } };
template <class C> struct Suspension { auto operator()(const Params& p, const fs::path& o) { return run_suspension<C>(p, o); } };
template <class C> struct Bed { auto operator()(const Params& p, const fs::path& o) { return run_bed<C>(p, o); } };

int main(int argc, char** argv) {
  return ld::examples::example_main(
      argc, argv, "single", "out/settling", "lesdem-settling: grains settling in water against closed-form references",
      {{"single", "one 0.5 mm glass bead in still water vs the closure's terminal velocity"},
       {"suspension", "hindered settling of a periodic suspension vs Richardson-Zaki"},
       {"bed", "fixed packed bed under a pressure drop vs Ergun"},
       {"smoke", "a few steps of each (test suite)"}},
      "", [](const ld::io::CommandLine& cl) {
        Params P;
        P.quiet = cl.quiet();
        const std::string preset = cl.preset();
        std::vector<std::string> runs;
        if (preset == "single") runs = {"single"}, P.closure = "schiller-naumann";
        else if (preset == "suspension") runs = {"suspension"}, P.closure = "difelice", P.t_end = 0.15, P.dt_fluid = 5e-4;
        else if (preset == "bed") runs = {"bed"}, P.closure = "gidaspow", P.t_end = 0.05, P.dt_fluid = 2e-4;
        else if (preset == "smoke") runs = {"single", "suspension", "bed"}, P.t_end = 0.004, P.dt_fluid = 1e-3, P.grains = 50;
        else throw ld::Error("--preset", preset, "single, suspension, bed, smoke");
        // Every key read with the range it accepts; the bounds beyond the physical ones refuse
        // the absurd (a 1e-300 s step, a 1e300 s run).
        P.closure = cl.get_string("closure", P.closure);
        if (P.closure != "schiller-naumann" && P.closure != "gidaspow" && P.closure != "difelice" && P.closure != "wenyu")
          throw ld::Error("closure", P.closure, "schiller-naumann, gidaspow, difelice, wenyu");
        P.t_end = cl.get("t_end", P.t_end, 1e-6, 1e4);             // s
        P.dt_fluid = cl.get("dt_fluid", P.dt_fluid, 1e-7, 0.1);    // s
        P.dt_dem = cl.get("dt_dem", P.dt_dem, 1e-9, 1e-3);         // s
        if (P.dt_dem > P.dt_fluid)  // the DEM sub-cycles the fluid step
          throw ld::Error("dt_dem", ld::detail::to_text(P.dt_dem), "<= dt_fluid = " + ld::detail::to_text(P.dt_fluid));
        P.solid_fraction = cl.get("solid_fraction", P.solid_fraction, 1e-4, 0.4);
        P.d = cl.get("diameter", P.d, 1e-5, 2e-3);  // m: 10 um to a quarter of the 8 mm boxes
        P.grains = cl.get_int("grains", P.grains, 0, 1000000);  // 0: from solid_fraction (suspension)
        P.equations = cl.get_string("equations", P.equations);
        if (P.equations != "incompressible" && P.equations != "volume-averaged")
          throw ld::Error("--set equations", P.equations, "incompressible, volume-averaged");
        cl.check_all_used();
        if (cl.check()) {  // --check: each case of the preset built (its grains placed), nothing run or written
          P.check = true;
          for (const auto& r : runs)
            (void)(r == "single" ? dispatch<Single>(P, {}) : r == "suspension" ? dispatch<Suspension>(P, {}) : dispatch<Bed>(P, {}));
          return ld::examples::parameters_checked(cl);
        }
        const fs::path out = cl.out();
        fs::create_directories(out);
        const double t0 = ld::wall_seconds();
        ld::io::JsonObject summary;
        summary.set("preset", preset).set("closure", P.closure).set("threads", ld::max_threads());
        for (const auto& r : runs) {
          const fs::path dir = runs.size() > 1 ? out / r : out;
          fs::create_directories(dir);
          ld::io::JsonObject j = r == "single" ? dispatch<Single>(P, dir) : r == "suspension" ? dispatch<Suspension>(P, dir) : dispatch<Bed>(P, dir);
          if (runs.size() > 1) summary.set(r, j);
          else summary = j.set("preset", preset).set("closure", P.closure).set("threads", ld::max_threads());
          const std::string csv = r == "bed" ? "pressure_gradient.csv" : "velocity.csv";
          const std::string col = r == "bed" ? "pressure_gradient" : r == "single" ? "v" : "mean_velocity";
          ld::examples::run_plot_script("plot_lib.py", "series '" + (dir / csv).string() + "' t " + col + " '" +
                                                           (dir / (r + ".png")).string() + "'", P.quiet);
        }
        summary.set("wall_seconds", ld::wall_seconds() - t0);
        ld::examples::write_summary(out, summary);
        if (!P.quiet) std::cout << summary.str() << "\nresults in " << out << "\n";
        return 0;
      });
}
