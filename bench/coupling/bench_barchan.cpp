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

#include "barchan_bench_scene.hpp"

namespace ld = lesdem;
using Scene = ld::presets::PaperBarchan;
using ld::bench::paper;
using ld::bench::reduced;

namespace {
std::unique_ptr<Scene> make_scene(const ld::bench::BarchanCase& c) {
  return std::make_unique<Scene>(ld::bench::barchan_fluid<Scene::fluid_type>(c), ld::bench::barchan_grains<Scene::grains_type>(c),
                                 Scene::coupling_type{}, ld::bench::barchan_stepper_config());
}

void interval(benchmark::State& st, const ld::bench::BarchanCase& c, int warm_up) {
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
