// SPDX-License-Identifier: MIT
// One coupled interval of the barchan scene over z slabs, timed: bench/coupling's
// BM_barchan_interval scene (presets::PaperBarchan's policies on parallel::Mpi: the fluid,
// the grains and the coupling all in the fluid's z slabs), built by every rank alike. It
// steps --warm-up untimed intervals, then times --intervals, and rank 0 prints one JSON
// line with the slowest rank's time per interval and its phase split (fluid, DEM,
// coupling), the grains per rank and the rebuilds, and the busiest rank's traffic per interval
// (parallel::MpiTraffic: point-to-point messages and bytes, collectives, the pressure solves'
// all-to-all transposes and their bytes), from which scripts/scaling projects to more ranks. The state differs from a run's as
// bench/coupling/barchan_bench_scene.hpp says. Run under mpirun by scripts/scaling;
// `--case reduced --warm-up 1 --intervals 1` is its smoke test (ctest mpi.scaling_barchan).
//   [mpirun -np R] lesdem_scaling_barchan [--case reduced|paper] [--warm-up W] [--intervals N]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <mpi.h>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/parallel.hpp"
#include "lesdem/presets.hpp"

#include "../coupling/barchan_bench_scene.hpp"

namespace ld = lesdem;
using Comm = ld::parallel::Mpi;
using Scene = ld::presets::PaperBarchanOn<Comm>;  // the paper's scene, every part over the fluid's z slabs
using Fluid = Scene::fluid_type;
using Grains = Scene::grains_type;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    std::string which = "reduced";
    int warm_up = -1, intervals = -1;
    for (int a = 1; a + 1 < argc; a += 2) {
      const std::string k = argv[a];
      if (k == "--case") which = argv[a + 1];
      else if (k == "--warm-up") warm_up = std::atoi(argv[a + 1]);
      else if (k == "--intervals") intervals = std::atoi(argv[a + 1]);
      else throw ld::Error("lesdem_scaling_barchan option", k, "--case, --warm-up, --intervals");
    }
    if (which != "reduced" && which != "paper") throw ld::Error("lesdem_scaling_barchan --case", which, "reduced or paper");
    const ld::bench::BarchanCase& c = which == "paper" ? ld::bench::paper : ld::bench::reduced;
    if (warm_up < 0) warm_up = which == "paper" ? 4 : 20;  // bench/coupling's
    if (intervals < 0) intervals = which == "paper" ? 10 : 40;
    ld::require_at_least("lesdem_scaling_barchan --intervals", intervals, 1);
    const Comm comm;
    Scene sim(ld::bench::barchan_fluid<Fluid>(c, comm), ld::bench::barchan_grains<Grains>(c, comm, c.nz), Scene::coupling_type{},
              ld::bench::barchan_stepper_config());
    for (int k = 0; k < warm_up; ++k) sim.step();
    sim.timers().reset();
    Comm::traffic() = {};  // what the timed intervals send
    const long long rebuilds0 = sim.grains().rebuild_count();
    comm.barrier();
    const double t0 = ld::wall_seconds(), sim0 = sim.time();
    for (int k = 0; k < intervals; ++k) sim.step();
    const double mine = ld::wall_seconds() - t0, simulated = sim.time() - sim0;
    const double slowest = comm.max(mine);
    const auto& t = sim.timers();
    const double fluid = comm.max(t.seconds("fluid")), dem = comm.max(t.seconds("dem")), coupling = comm.max(t.seconds("coupling"));
    const auto owned = static_cast<std::int64_t>(sim.grains().size());
    const std::int64_t total = comm.sum(owned), most = comm.max(owned);
    const ld::parallel::MpiTraffic tr = Comm::traffic();  // this rank's, before the reductions below add theirs
    auto per_interval = [&](std::int64_t n) { return static_cast<double>(comm.max(n)) / intervals; };  // the busiest rank's
    const double msgs = per_interval(tr.messages), bytes = per_interval(tr.bytes), colls = per_interval(tr.collectives),
                 a2a = per_interval(tr.all_to_all), a2a_bytes = per_interval(tr.all_to_all_bytes);
    const auto ghosts = comm.max(static_cast<std::int64_t>(sim.grains().ghost_count()));
    if (comm.rank() == 0)
      std::printf("{\"case\": \"%s\", \"grains\": %lld, \"ranks\": %d, \"threads\": %d, \"intervals\": %d, \"ms_per_interval\": %.6g, "
                  "\"wall_s_per_simulated_s\": %.6g, \"fluid_ms\": %.6g, \"dem_ms\": %.6g, \"coupling_ms\": %.6g, "
                  "\"most_grains_per_rank\": %lld, \"rebuilds_per_interval\": %.4g, \"most_ghosts_per_rank\": %lld, "
                  "\"messages_per_interval\": %.6g, \"message_bytes_per_interval\": %.6g, \"collectives_per_interval\": %.6g, "
                  "\"all_to_all_per_interval\": %.6g, \"all_to_all_bytes_per_interval\": %.6g}\n",
                  which.c_str(), static_cast<long long>(total), comm.size(), ld::max_threads(), intervals, 1e3 * slowest / intervals,
                  slowest / simulated, 1e3 * fluid / intervals, 1e3 * dem / intervals, 1e3 * coupling / intervals,
                  static_cast<long long>(most), static_cast<double>(sim.grains().rebuild_count() - rebuilds0) / intervals,
                  static_cast<long long>(ghosts), msgs, bytes, colls, a2a, a2a_bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lesdem_scaling_barchan: %s\n", e.what());
    status = 1;
  }
  MPI_Finalize();
  return status;
}
