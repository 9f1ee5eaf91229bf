// SPDX-License-Identifier: MIT
// One coupled interval of the barchan scene (presets::PaperBarchan: Hertz-Mindlin with the
// rolling torque mu_r = 0.05, two-way Kernel coupling, the paper's four forces, adaptive
// fluid step at CFL 0.5), in the barchan example's DEM configuration (x open with an inlet
// wall and an outflow face at the outlet, z periodic, floor and lid), with the phase split
// (fluid, DEM, coupling) and the DEM's rebuilds as counters. Two sizes:
//   reduced: the `reduced` preset's grid, 0.14 x 0.025 x 0.06 m, 56 x 48 x 48 cells, 5,000 grains
//   paper:   the paper's grid, 0.3 x 0.05 x 0.16 m, 150 x 150 x 160 cells, 40,000 grains
// How the state differs from a real run's (a run's state needs minutes of spin-up and pour):
// the flow is the spin-up's initial perturbed log law at the preset's u*, not a developed
// field, and the pile is a loose cubic lattice cone of the preset's radius that slumps while
// it is timed (a moving bed, like a dune's surface, but denser in motion). The examples'
// progress lines and summary.json report the same split for the real runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "lesdem/presets.hpp"

namespace ld = lesdem;
using Scene = ld::presets::PaperBarchan;
using Fluid = Scene::fluid_type;
using Grains = Scene::grains_type;
using Grid = Fluid::grid_type;

namespace {
struct Case {
  double lx, ly, lz;
  int nx, ny, nz;
  double expansion_ratio, first_cell;
  double u_bulk, u_tau;
  long long grains;
  double pile_radius, pile_x;
};
constexpr Case reduced{0.14, 0.025, 0.06, 56, 48, 48, 0.0, 5.0e-5, 0.272, 0.0168, 5000, 0.0125, 0.03};
constexpr Case paper{0.3, 0.05, 0.16, 150, 150, 160, 19.0, 0.0, 0.294, 0.0168, 40000, 0.025, 0.05};

Grains make_grains(const Case& c) {
  ld::dem::SystemConfig cfg;
  cfg.domain.hi = ld::Vec3(c.lx, c.ly, c.lz);
  cfg.domain.periodic = {false, false, true};
  cfg.walls = {ld::dem::PlaneWall::floor(0.0), ld::dem::PlaneWall::lid(c.ly),
               ld::dem::PlaneWall{ld::Vec3::Zero(), ld::Vec3::UnitX(), ld::Vec3::Zero()}};
  cfg.outflow = ld::dem::Outflow{true, 0, c.lx};
  cfg.gravity = ld::Vec3(0.0, -9.81, 0.0);
  Grains g(ld::dem::contact::HertzMindlin{}, cfg, ld::dem::rolling::ConstantTorque{0.05});
  // A cubic lattice cone (spacing 1.01 d) holding the preset's grains, filled from the floor up.
  const double d = 0.5e-3, a = 1.01 * d;
  const double h = 3.0 * static_cast<double>(c.grains) * a * a * a / (std::numbers::pi * c.pile_radius * c.pile_radius);
  long long added = 0;
  for (int iy = 0; added < c.grains; ++iy) {
    const double y = 0.5 * d + iy * a, rmax = c.pile_radius * (1.0 - y / (1.3 * h));
    if (rmax <= 0.0) break;
    const int m = static_cast<int>(rmax / a);
    for (int ix = -m; ix <= m && added < c.grains; ++ix)
      for (int iz = -m; iz <= m && added < c.grains; ++iz)
        if (std::hypot(ix * a, iz * a) < rmax) {
          g.add_grain(ld::Vec3(c.pile_x + ix * a, y, 0.5 * c.lz + iz * a), 0.5 * d, 2500.0);
          ++added;
        }
  }
  return g;
}

std::unique_ptr<Scene> make_scene(const Case& c) {
  auto fluid = [c] {
    Fluid f(Grid(c.lx, c.ly, c.lz, c.nx, c.ny, c.nz, ld::grid::GeometricStretching{c.expansion_ratio, c.first_cell}),
            ld::fluid::FluidProperties{1000.0, 1e-6}, ld::fluid::sgs::Wale{0.325}, ld::fluid::forcing::ConstantFlowRate{c.u_bulk});
    f.set_turbulent(c.u_bulk, c.u_tau, 0.15, 1);
    return f;
  };
  return std::make_unique<Scene>(fluid, make_grains(c), Scene::coupling_type{},
                                 ld::StepperConfig{.dem_dt = 5e-6, .fluid_dt = 0.0, .cfl = 0.5, .max_fluid_dt = 2e-3});
}

void interval(benchmark::State& st, const Case& c, int warm_up) {
  auto sim = make_scene(c);
  // Untimed intervals first: the plans, the weights, the first neighbour builds, and the
  // first touch of every buffer (a page fault costs ~20 us on this VM: in the first few
  // intervals the fresh pages, not the work, set the time).
  for (int k = 0; k < warm_up; ++k) sim->step();
  sim->timers().reset();
  const long long rebuilds0 = sim->grains().rebuild_count();
  const double rebuild_s0 = sim->grains().rebuild_seconds();
  long long intervals = 0;
  double simulated = 0.0;
  for (auto _ : st) {
    const double t0 = sim->time();
    sim->step();
    simulated += sim->time() - t0;
    ++intervals;
  }
  const auto& t = sim->timers();
  const double fluid = t.seconds("fluid"), dem = t.seconds("dem"), coupling = t.seconds("coupling");
  const double total = fluid + dem + coupling;
  st.counters["fluid_fraction"] = fluid / total;
  st.counters["dem_fraction"] = dem / total;
  st.counters["coupling_fraction"] = coupling / total;
  st.counters["wall_s_per_simulated_s"] = total / simulated;
  st.counters["dem_substeps_per_interval"] = simulated / static_cast<double>(intervals) / 5e-6;
  st.counters["rebuilds_per_interval"] = static_cast<double>(sim->grains().rebuild_count() - rebuilds0) / static_cast<double>(intervals);
  st.counters["rebuild_fraction_of_dem"] = (sim->grains().rebuild_seconds() - rebuild_s0) / dem;
  st.counters["dem_particle_steps/s"] = static_cast<double>(sim->grains().size()) * (simulated / 5e-6) / dem;
  st.counters["threads"] = ld::max_threads();
}
}  // namespace

static void BM_barchan_interval_reduced(benchmark::State& st) { interval(st, reduced, 20); }
static void BM_barchan_interval_paper(benchmark::State& st) { interval(st, paper, 4); }
BENCHMARK(BM_barchan_interval_reduced)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(40);
BENCHMARK(BM_barchan_interval_paper)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

BENCHMARK_MAIN();
