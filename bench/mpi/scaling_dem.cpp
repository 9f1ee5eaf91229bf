// SPDX-License-Identifier: MIT
// The DEM over z slabs, timed: the settled bed of bench/dem (the paper's 0.5 mm grains,
// Hertz-Mindlin with LIGGGHTS' damping, dt = 5e-6 s, box periodic in x and z, floor and lid,
// 0.03 x 0.05 x 0.03 m for 40,000 grains) with the barchan's rolling torque, built by every
// rank alike and split in equal z slabs. Not a Google Benchmark program (one process per
// rank): it settles the bed untimed, times --steps steps, and rank 0 prints one JSON line
// with the slowest rank's time per step, the grains and ghosts per rank, the rebuilds and the
// grains migrated. Run under mpirun by scripts/scaling; `--grains 1000 --steps 20` is its
// smoke test (ctest mpi.scaling_dem). `--drift U` sets every grain moving along the span at
// U m/s after the settling, over the floor at rest: grains cross the slab faces and the
// lists are rebuilt every few tens of steps, as in a flowing bed (the settled bed rebuilds
// twice per 1,000 steps).
//   [mpirun -np R] lesdem_scaling_dem [--grains N] [--steps S] [--drift U]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <mpi.h>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/parallel.hpp"

#include "../dem/settled_bed.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;

namespace {
// The settled base bed of bench/dem (the same pour and cache file): rank 0 pours it or reads
// the cache, every rank reads the file it wrote.
std::vector<Vec3> base_bed(std::size_t n, double l, const lesdem::parallel::Mpi& comm) {
  if (comm.rank() == 0 && lesdem::bench::read_bed(lesdem::bench::bed_cache(n)).size() != n) lesdem::bench::pour_bed(n, l);
  comm.barrier();
  return lesdem::bench::read_bed(lesdem::bench::bed_cache(n));
}
}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    std::size_t grains = 40000;
    int steps = 1000;
    double drift = 0.0;
    for (int a = 1; a + 1 < argc; a += 2) {
      const std::string k = argv[a];
      if (k == "--grains") grains = static_cast<std::size_t>(std::atoll(argv[a + 1]));
      else if (k == "--steps") steps = std::atoi(argv[a + 1]);
      else if (k == "--drift") drift = std::atof(argv[a + 1]);
      else throw lesdem::Error("lesdem_scaling_dem option", k, "--grains N, --steps S, --drift U");
    }
    if (grains != 1000 && grains != 10000 && grains != 40000 && grains != 160000)
      throw lesdem::Error("lesdem_scaling_dem --grains", std::to_string(grains), "1000, 10000, 40000 or 160000 (bench/dem's beds)");
    lesdem::require_at_least("lesdem_scaling_dem --steps", steps, 1);
    if (!(drift >= 0.0 && drift <= 5.0)) throw lesdem::Error("lesdem_scaling_dem --drift", std::to_string(drift), "0 to 5 m/s");
    const lesdem::parallel::Mpi comm;
    const std::size_t n0 = std::min<std::size_t>(grains, 10000);
    const int tiles = static_cast<int>(std::lround(std::sqrt(static_cast<double>(grains) / static_cast<double>(n0))));
    const double l0 = 0.03 * std::sqrt(static_cast<double>(n0) / 40000.0);
    const auto x0 = base_bed(n0, l0, comm);
    using Bed = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque, dem::rotation::Free, lesdem::parallel::Mpi>;
    Bed s(lesdem::bench::bed_law(), lesdem::bench::bed_config(l0 * tiles, l0 * tiles), dem::rolling::ConstantTorque{0.05}, comm);
    for (int a = 0; a < tiles; ++a)
      for (int b = 0; b < tiles; ++b)
        for (const auto& q : x0) s.add_grain(q + Vec3(a * l0, 0, b * l0), 0.5 * lesdem::bench::bed_diameter, lesdem::bench::bed_density);
    for (int k = 0; k < 2000; ++k) s.step(lesdem::bench::bed_dt);  // rest, histories built, Morton sorted (as bench/dem)
    if (drift > 0.0) {
      auto* v = s.particles().template data<dem::field::Velocity>();
      for (std::size_t i = 0; i < s.size(); ++i) v[3 * i + 2] += drift;
    }
    const long long rebuilds0 = s.rebuild_count();
    const double rebuild_s0 = s.rebuild_seconds();
    comm.barrier();
    const double t0 = lesdem::wall_seconds();
    for (int k = 0; k < steps; ++k) s.step(lesdem::bench::bed_dt);
    const double mine = lesdem::wall_seconds() - t0;
    const double slowest = comm.max(mine), mean = comm.sum(mine) / comm.size();
    const auto owned = static_cast<std::int64_t>(s.size()), ghosts = static_cast<std::int64_t>(s.ghost_count());
    const std::int64_t total = comm.sum(owned), most = comm.max(owned), ghost_sum = comm.sum(ghosts);
    if (comm.rank() == 0)
      std::printf("{\"grains\": %lld, \"ranks\": %d, \"threads\": %d, \"steps\": %d, \"ms_per_step\": %.6g, \"ms_per_step_mean_rank\": %.6g, "
                  "\"most_grains_per_rank\": %lld, \"ghosts\": %lld, \"ghost_fraction\": %.4g, \"rebuilds\": %lld, \"contacts_rank0\": %zu, "
                  "\"particle_steps_per_s\": %.6g, \"drift\": %.6g, \"rebuild_seconds_rank0\": %.6g}\n",
                  static_cast<long long>(total), comm.size(), lesdem::max_threads(), steps, 1e3 * slowest / steps, 1e3 * mean / steps,
                  static_cast<long long>(most), static_cast<long long>(ghost_sum), static_cast<double>(ghost_sum) / static_cast<double>(total),
                  s.rebuild_count() - rebuilds0, s.contact_count(), static_cast<double>(total) * steps / slowest, drift, s.rebuild_seconds() - rebuild_s0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lesdem_scaling_dem: %s\n", e.what());
    status = 1;
  }
  MPI_Finalize();
  return status;
}
