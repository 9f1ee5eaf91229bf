// SPDX-License-Identifier: MIT
// Accuracy vs cost of the coupling knobs, each against an honest reference:
//  1. coupling interval (DEM steps per fluid step): a 0.5 mm bead released from rest in still
//     water (Schiller-Naumann drag, pressure gradient, added mass); error of v(t = 20 ms)
//     against the same code converged in the interval (fluid_dt = 1e-5 s, 2 DEM steps).
//  2. void-fraction method on a wall-refined grid: a fixed bed of 0.5 mm grains resting on
//     the wall, on three wall-refined grids; error of the porosity the cells see against
//     the packing's (worst row inside the bed, and the bed mean).
//  3. drag closure: the hindered settling velocity each closure predicts for a homogeneous
//     suspension of the paper's grains (force balance K(eps, w) w = eps (rho_p - rho_f) V g,
//     v_s = eps w in the zero-volume-flux frame) against Richardson-Zaki with Rowe's exponent,
//     an experimental correlation, over eps = 0.45 .. 0.95; cost = ns per coefficient().
// Prints markdown tables, writes coupling_interval.csv, coupling_voidfraction.csv and
// coupling_drag.csv. Wall times are medians of `reps` runs (argv[1], default 3) on this
// machine. argv[2] = "drag" runs section 3 only.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lesdem/coupling.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"
#include "lesdem/io/csv.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

namespace ld = lesdem;
namespace cp = lesdem::coupling;
using UGrid = ld::grid::ChannelGrid<ld::grid::UniformStretching>;
using GGrid = ld::grid::ChannelGrid<ld::grid::GeometricStretching>;
using Grains = ld::dem::System<ld::dem::contact::HertzMindlin>;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

ld::dem::SystemConfig box(ld::Vec3 hi, ld::Vec3 g) {
  ld::dem::SystemConfig c;
  c.domain.hi = hi;
  c.domain.periodic = {true, false, true};
  c.gravity = g;
  c.allow_unsafe_dt = true;
  return c;
}

// 1. One bead released from rest; returns v at t_end and the wall time.
std::pair<double, double> settling(double fluid_dt, double dem_dt, double t_end) {
  using Fluid = ld::fluid::ChannelFlow<UGrid, ld::fluid::sgs::None, ld::fluid::forcing::ConstantPressureGradient>;
  using F = cp::Forces<cp::force::Drag<cp::drag::SchillerNaumann>, cp::force::PressureGradient, cp::force::AddedMass>;
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::OneWay<cp::voidfraction::Centre, F>>;
  // A 16 x 32 x 16 fluid, so that the number of fluid steps (the interval) carries a real cost.
  Scene sim([] { return Fluid(UGrid(0.01, 0.04, 0.01, 16, 32, 16), {}); }, Grains({}, box(ld::Vec3(0.01, 0.04, 0.01), ld::Vec3(0, -9.81, 0))),
            {}, ld::StepperConfig{.dem_dt = dem_dt, .fluid_dt = fluid_dt});
  sim.grains().add_grain(ld::Vec3(0.005, 0.035, 0.005), 2.5e-4, 2500.0);
  const double t0 = ld::wall_seconds();
  sim.run_until(t_end);
  return {-sim.grains().particles().get<ld::dem::field::Velocity>(0)[1], ld::wall_seconds() - t0};
}

// 2. A fixed bed on the wall of a wall-refined grid.
struct BedResult { double row_eps_error, eps_error, seconds; };
template <class VF>
BedResult bed(int ny, double ratio, VF method = {}) {
  using Fluid = ld::fluid::ChannelFlow<GGrid, ld::fluid::sgs::None, ld::fluid::forcing::ConstantFlowRate>;
  using F = cp::Forces<cp::force::Drag<cp::drag::Ergun>>;
  using Scene = ld::CoupledStepper<Fluid, Grains, cp::TwoWay<VF, F>>;
  auto policy = [](VF m) {
    cp::TwoWay<VF, F> p;
    p.void_fraction = m;
    return p;
  };
  const double a = 5.5e-4, d = 5e-4, u = 1e-3, ly = 0.01;
  const int n = 8;
  const double lx = n * a, lz = n * a;
  Scene sim([&] { return Fluid(GGrid(lx, ly, lz, 4, ny, 4, ld::grid::GeometricStretching{.expansion_ratio = ratio}), {}, {},
                               {.bulk_velocity = u}); },
            Grains({}, box(ld::Vec3(lx, ly, lz), ld::Vec3::Zero())), policy(method), ld::StepperConfig{.dem_dt = 1e-3, .fluid_dt = 1e-3});
  // A bed 4 grains deep filling the channel's lower 2.2 mm (simple cubic, solid fraction 0.393).
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < n; ++k) sim.grains().add_grain(ld::Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), 0.5 * d, 1e12);
  const double t0 = ld::wall_seconds();
  sim.run_until(0.03);
  const double secs = ld::wall_seconds() - t0;
  // The eps the grains see, averaged, against the packing's (0.607).
  const auto& vf = sim.coupling().void_fraction();
  const double phi = M_PI / 6 * std::pow(d / a, 3), eps_true = 1 - phi;
  double solid = 0, vol = 0;
  const auto& g = sim.fluid().grid();
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      if (g.yc(j) < 4 * a)
        for (int i = 0; i < g.nx(); ++i) {
          const auto c = cp::CellIndex(g)(i, j, k);
          const double v = cp::cell_volume(g, c);
          solid += (1 - vf.eps[static_cast<std::size_t>(c)]) * v, vol += v;
        }
  const double eps_seen = 1 - solid / vol;
  // The porosity the cells under the bed top see, row by row: the largest error of a row
  // against the packing (a method that crams volume into thin cells fails here).
  double worst = 0;
  for (int j = 0; j < g.ny(); ++j)
    if (g.yf(j + 1) < 4 * a - 0.5 * d) {  // rows fully inside the bed, away from its top
      double s = 0, v = 0;
      for (int k = 0; k < g.nz(); ++k)
        for (int i = 0; i < g.nx(); ++i) {
          const auto c = cp::CellIndex(g)(i, j, k);
          s += (1 - vf.eps[static_cast<std::size_t>(c)]) * cp::cell_volume(g, c), v += cp::cell_volume(g, c);
        }
      worst = std::max(worst, std::abs((1 - s / v) - eps_true) / eps_true);
    }
  return {worst, std::abs(eps_seen - eps_true) / eps_true, secs};
}
}  // namespace

// 3. Hindered settling velocity of closure C at void fraction eps (paper's grains in water).
constexpr double kD = 5e-4, kRhoP = 2500.0, kRhoF = 1000.0, kNu = 1e-6, kG = 9.81;
template <class C>
double hindered_settling(const C& c, double eps) {
  const double weight = eps * (kRhoP - kRhoF) * cp::detail::sphere_volume(kD) * kG;
  double lo = 0.0, hi = 1e-3;
  auto excess = [&](double w) { return c.coefficient({kD, eps, w, kRhoF, kRhoF * kNu}) * w - weight; };
  while (excess(hi) < 0.0) lo = hi, hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return eps * 0.5 * (lo + hi);
}

// ns per coefficient() call over varied inputs (the sum is printed so nothing is elided).
template <class C>
double closure_ns(const C& c, int reps, double& sink) {
  std::vector<double> t;
  const int n = 2'000'000;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      const double eps = 0.4 + 0.6 * static_cast<double>(i % 997) / 997.0, w = 1e-3 + 1e-4 * static_cast<double>(i % 1009);
      s += c.coefficient({kD, eps, w, kRhoF, kRhoF * kNu});
    }
    t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n);
    sink += s;
  }
  return median(t);
}

void drag_study(int reps, lesdem::io::CsvTable& table) {
  const double ut = cp::drag::terminal_velocity(cp::drag::SchillerNaumann{}, kD, kRhoP, kRhoF, kNu, kG);
  const double re = ut * kD / kNu, r75 = std::pow(re, 0.75), n = (4.7 + 0.41 * r75) / (1 + 0.175 * r75);
  const std::vector<double> eps_list{0.45, 0.55, 0.65, 0.75, 0.85, 0.95};
  std::printf("\n### Drag closure (hindered settling of the paper's grains vs Richardson-Zaki)\n\n"
              "Reference: v_RZ = u_t eps^n, u_t = %.4f m/s (single grain, standard drag curve), Re_t = %.1f, "
              "Rowe's n = %.2f. Error = |v_s - v_RZ| / v_RZ of the closure's force balance (drag against the buoyant "
              "weight in the suspension, as the coupled solver realises it: lesdem-settling --preset suspension). "
              "Richardson-Zaki is an experimental correlation for fluidised and sedimenting suspensions, "
              "reliable for eps >~ 0.5.\n\n"
              "| closure | error at eps = 0.45 / 0.55 / 0.65 / 0.75 / 0.85 / 0.95 | worst | ns per call (median of %d) |\n"
              "|---|---|---|---|\n", ut, re, n, reps);
  double sink = 0.0;
  auto row = [&](const char* name, int id, const auto& c) {
    std::string cells;
    double worst = 0.0;
    for (double eps : eps_list) {
      const double ref = ut * std::pow(eps, n), err = std::abs(hindered_settling(c, eps) - ref) / ref;
      worst = std::max(worst, err);
      char b[32];
      std::snprintf(b, sizeof b, "%s%.3f", cells.empty() ? "" : " / ", err);
      cells += b;
      table.add_row({static_cast<double>(id), eps, err, 0.0});
    }
    const double ns = closure_ns(c, reps, sink);
    table.add_row({static_cast<double>(id), -1.0, worst, ns});  // eps = -1: the closure's worst case and cost
    std::printf("| %s | %s | %.3f | %.1f |\n", name, cells.c_str(), worst, ns);
  };
  row("Gidaspow", 0, cp::drag::Gidaspow{});
  row("Ergun", 1, cp::drag::Ergun{});
  row("WenYu", 2, cp::drag::WenYu{});
  row("DiFelice", 3, cp::drag::DiFelice{});
  row("KochHill", 4, cp::drag::KochHill{});
  row("SchillerNaumann (no eps)", 5, cp::drag::SchillerNaumann{});
  row("Stokes (no eps, no inertia)", 6, cp::drag::Stokes{});
  std::printf("\n(closure ids in coupling_drag.csv: 0 Gidaspow .. 6 Stokes, in table order; checksum %.3g)\n", sink);
}

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  lesdem::io::CsvTable c3({"closure", "void_fraction", "v_rel_error", "ns_per_call"});
  if (argc > 2 && std::string(argv[2]) == "drag") {
    drag_study(reps, c3);
    c3.write("coupling_drag.csv");
    return 0;
  }
  // 1. Coupling interval.
  const double t_end = 0.02, dem_dt = 5e-6;
  const double ref = settling(1e-5, dem_dt, t_end).first;
  lesdem::io::CsvTable c1({"fluid_dt", "dem_steps_per_fluid_step", "v_rel_error", "wall_seconds"});
  std::printf("### Coupling interval (bead released from rest, v(20 ms) vs the converged interval)\n\n"
              "| fluid dt (s) | DEM steps per fluid step | relative error of v | wall s (median of %d) |\n|---|---|---|---|\n", reps);
  for (double fdt : {2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3}) {
    std::vector<double> t;
    double v = 0;
    for (int r = 0; r < reps; ++r) {
      auto [vv, s] = settling(fdt, dem_dt, t_end);
      v = vv, t.push_back(s);
    }
    const double err = std::abs(v - ref) / ref, sec = median(t);
    c1.add_row({fdt, std::round(fdt / dem_dt), err, sec});
    std::printf("| %.0e | %.0f | %.2e | %.3f |\n", fdt, std::round(fdt / dem_dt), err, sec);
  }
  c1.write("coupling_interval.csv");

  // 2. Void fraction on a wall-refined grid.
  lesdem::io::CsvTable c2({"method", "ny", "first_cell_over_d", "worst_row_eps_rel_error", "eps_rel_error", "wall_seconds"});
  std::printf("\n### Void-fraction method on a wall-refined grid (fixed bed of 0.5 mm grains on the wall)\n\n"
              "| method | ny | first cell / d | worst row porosity error | bed-mean porosity error | wall s (median of %d) |\n"
              "|---|---|---|---|---|---|\n", reps);
  const char* names[] = {"Centre", "Divided", "Kernel (sigma = d)", "Kernel (sigma = d/2)"};
  for (int ny : {16, 32, 64}) {
    const double ratio = 8.0;
    const GGrid probe(0.01, 0.01, 0.01, 1, ny, 1, ld::grid::GeometricStretching{.expansion_ratio = ratio});
    for (int m = 0; m < 4; ++m) {
      std::vector<double> t;
      BedResult r{};
      for (int k = 0; k < reps; ++k) {
        r = m == 0   ? bed<cp::voidfraction::Centre>(ny, ratio)
            : m == 1 ? bed<cp::voidfraction::Divided>(ny, ratio)
            : m == 2 ? bed<cp::voidfraction::Kernel>(ny, ratio, cp::voidfraction::Kernel{.smoothing = 1.0})
                     : bed<cp::voidfraction::Kernel>(ny, ratio, cp::voidfraction::Kernel{.smoothing = 0.5});
        t.push_back(r.seconds);
      }
      c2.add_row({static_cast<double>(m), static_cast<double>(ny), probe.dy(0) / 5e-4, r.row_eps_error, r.eps_error, median(t)});
      std::printf("| %s | %d | %.3f | %.2e | %.2e | %.3f |\n", names[m], ny, probe.dy(0) / 5e-4, r.row_eps_error, r.eps_error, median(t));
    }
  }
  c2.write("coupling_voidfraction.csv");

  // 3. Drag closure.
  drag_study(reps, c3);
  c3.write("coupling_drag.csv");
  return 0;
}
