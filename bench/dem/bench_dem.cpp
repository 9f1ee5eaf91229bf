// SPDX-License-Identifier: MIT
// DEM kernels on a settled bed of the paper's grains (d = 0.5 mm, E = 5 MPa, e = 0.1,
// mu = 0.6, dt = 5e-6 s), LIGGGHTS' bench geometry: box periodic in x and z, floor and lid,
// 0.03 x 0.05 x 0.03 m for 40,000 grains (footprint scaled with N). The bed is poured and
// settled once for up to 10,000 grains, cached as CSV in the working directory, and tiled
// 2 x 2 or 4 x 4 in x and z for 40k and 160k (a periodic bed tiles into a settled bed).
// `_rolling` variants are the same bed with the barchan scene's rolling resistance
// (rolling::ConstantTorque, mu_r = 0.05 grain-grain and grain-wall), which LIGGGHTS' bench
// leaves out. Counters: particle-steps/s (and per core), contacts/s, pairs/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "lesdem/dem.hpp"
#include "settled_bed.hpp"

namespace dem = lesdem::dem;
using lesdem::Vec3;
using Grains = dem::System<dem::contact::HertzMindlin>;
using RollingGrains = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque>;

namespace {
constexpr double kD = lesdem::bench::bed_diameter, kRho = lesdem::bench::bed_density, kDt = lesdem::bench::bed_dt;
using lesdem::bench::bed_law;

dem::contact::HertzMindlin law() { return bed_law(); }
dem::SystemConfig config(double lx, double lz) { return lesdem::bench::bed_config(lx, lz); }

/// Settled base bed of n grains (positions), poured as in LIGGGHTS' in.settle, cached.
std::vector<Vec3> base_bed(std::size_t n, double l) {
  if (auto x = lesdem::bench::read_bed(lesdem::bench::bed_cache(n)); x.size() == n) return x;
  return lesdem::bench::pour_bed(n, l);
}

template <class G>
std::unique_ptr<G> make_system(double lx, double lz) {
  if constexpr (std::is_same_v<G, RollingGrains>)
    return std::make_unique<G>(law(), config(lx, lz), dem::rolling::ConstantTorque{0.05});  // the barchan's mu_r
  else
    return std::make_unique<G>(law(), config(lx, lz));
}

/// A settled bed of n grains: 1000, 10000, or 10000 tiled 2x2 (40k) / 4x4 (160k).
template <class G = Grains>
G& bed(std::size_t n) {
  static std::vector<std::pair<std::size_t, std::unique_ptr<G>>> cache;
  for (auto& [m, s] : cache)
    if (m == n) return *s;
  const std::size_t n0 = n <= 10000 ? n : 10000;
  const int tiles = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / static_cast<double>(n0))));
  const double l0 = 0.03 * std::sqrt(static_cast<double>(n0) / 40000.0);
  const auto x0 = base_bed(n0, l0);
  auto s = make_system<G>(l0 * tiles, l0 * tiles);
  s->particles().reserve(n);
  for (int a = 0; a < tiles; ++a)
    for (int b = 0; b < tiles; ++b)
      for (const auto& q : x0) s->add_grain(q + Vec3(a * l0, 0, b * l0), 0.5 * kD, kRho);
  for (int k = 0; k < 2000; ++k) s->step(kDt);  // rest, histories built, Morton sorted
  cache.emplace_back(n, std::move(s));
  return *cache.back().second;
}

void counters(benchmark::State& st, double items, const char* name) {
  st.counters[name] = benchmark::Counter(items, benchmark::Counter::kIsIterationInvariantRate);
  st.counters[std::string(name) + "_per_core"] =
      benchmark::Counter(items / lesdem::max_threads(), benchmark::Counter::kIsIterationInvariantRate);
}
}  // namespace

template <class G>
static void dem_step(benchmark::State& st) {
  G& s = bed<G>(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) s.step(kDt);
  counters(st, static_cast<double>(s.size()), "particle_steps/s");
  st.counters["contacts_per_grain"] = static_cast<double>(s.contact_count()) / static_cast<double>(s.size());
  st.counters["max_speed"] = s.max_speed();
  st.counters["threads"] = lesdem::max_threads();
}
static void BM_dem_step(benchmark::State& st) { dem_step<Grains>(st); }
static void BM_dem_step_rolling(benchmark::State& st) { dem_step<RollingGrains>(st); }
BENCHMARK(BM_dem_step)->Arg(1000)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The rolling bed with sleeping grains on (dem/sleeping.hpp, default thresholds), stepped
// until it is asleep: what a sleeper still costs (its kick, the checks every 100 steps).
// A settled bed is the best case; the barchan runs' cost with sleeping is measured by
// scripts/barchan-sleep.
static void BM_dem_step_rolling_asleep(benchmark::State& st) {
  static std::unique_ptr<RollingGrains> s;
  if (!s) {
    s = std::make_unique<RollingGrains>(bed<RollingGrains>(static_cast<std::size_t>(st.range(0))));
    dem::Sleeping on;
    on.enabled = true;
    s->set_sleeping(on);
    for (int k = 0; k < 4000; ++k) s->step(kDt);
  }
  for (auto _ : st) s->step(kDt);
  counters(st, static_cast<double>(s->size()), "particle_steps/s");
  st.counters["asleep_fraction"] = static_cast<double>(s->sleeping_count()) / static_cast<double>(s->size());
  st.counters["threads"] = lesdem::max_threads();
}
BENCHMARK(BM_dem_step_rolling)->Arg(1000)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_dem_step_rolling_asleep)->Arg(40000)->Unit(benchmark::kMillisecond)->UseRealTime();

template <class G>
static void dem_contacts(benchmark::State& st) {
  G& s = bed<G>(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) s.compute_forces();
  counters(st, static_cast<double>(s.contact_count()), "contacts/s");
  counters(st, static_cast<double>(s.neighbor_list().num_pairs()), "pairs/s");
}
static void BM_dem_contacts(benchmark::State& st) { dem_contacts<Grains>(st); }
static void BM_dem_contacts_rolling(benchmark::State& st) { dem_contacts<RollingGrains>(st); }
BENCHMARK(BM_dem_contacts)->Arg(1000)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_dem_contacts_rolling)->Arg(1000)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_dem_neighbour_build(benchmark::State& st) {
  Grains& s = bed(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) s.rebuild_neighbors();
  counters(st, static_cast<double>(s.size()), "grains/s");
  st.counters["pairs_per_grain"] = static_cast<double>(s.neighbor_list().num_pairs()) / static_cast<double>(s.size());
}
BENCHMARK(BM_dem_neighbour_build)->Arg(1000)->Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same bed as the start of a barchan's outflow in the paper's channel (0.3 x 0.16 m
// floor, x open, z periodic): one grain in a hundred moved downstream and across, spread
// over the channel (the grains a dune sheds stream to the outlet), so the grains' box is
// the channel's floor, 50 times the bed's.
static void BM_dem_neighbour_build_streaming(benchmark::State& st) {
  const Grains& s = bed(static_cast<std::size_t>(st.range(0)));
  const auto& p = s.particles();
  const std::size_t n = s.size();
  std::vector<double> x(p.data<dem::field::Position>(), p.data<dem::field::Position>() + 3 * n);
  std::vector<double> r(p.data<dem::field::Radius>(), p.data<dem::field::Radius>() + n);
  const double bed_length = s.config().domain.hi.x();
  for (std::size_t i = 0; i < n; i += 100) {
    const double f = static_cast<double>(i) / static_cast<double>(n);
    x[3 * i] = bed_length + (0.3 - bed_length) * f;
    x[3 * i + 2] = std::fmod(0.16 * 37.0 * f, 0.16);
  }
  dem::Domain dom = s.config().domain;
  dom.hi.x() = 0.3, dom.hi.z() = 0.16;
  dom.periodic[0] = false;
  dem::NeighborList list;
  for (auto _ : st) list.build(x.data(), r.data(), n, dom, 1e-4);
  counters(st, static_cast<double>(n), "grains/s");
  st.counters["pairs_per_grain"] = static_cast<double>(list.num_pairs()) / static_cast<double>(n);
  st.counters["cells_along_x"] = list.cells()[0];
  st.counters["cells_along_z"] = list.cells()[2];
}
BENCHMARK(BM_dem_neighbour_build_streaming)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
