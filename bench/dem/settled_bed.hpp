// SPDX-License-Identifier: MIT
// The settled bed of the DEM benchmarks (bench_dem.cpp, and its MPI timing in bench/mpi):
// the paper's grains (d = 0.5 mm, E = 5 MPa, e = 0.1 with LIGGGHTS' damping mapping,
// mu = 0.6, dt = 5e-6 s) in LIGGGHTS' bench geometry: a box periodic in x and z with a
// floor and a lid, 0.03 x 0.05 x 0.03 m for 40,000 grains. The base bed of up to 10,000
// grains is poured as in LIGGGHTS' in.settle and cached as CSV in the working directory.
#pragma once
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "lesdem/dem.hpp"

namespace lesdem::bench {

inline constexpr double bed_diameter = 0.5e-3, bed_density = 2500.0, bed_dt = 5e-6, bed_height = 0.05;

/// The paper's grains, LIGGGHTS' damping mapping as in the peer run.
inline dem::contact::HertzMindlin bed_law() {
  dem::contact::HertzMindlin l;
  l.restitution_model = dem::RestitutionModel::liggghts;
  return l;
}

/// The box: periodic in x and z, floor and lid, LIGGGHTS' skin.
inline dem::SystemConfig bed_config(double lx, double lz) {
  dem::SystemConfig c;
  c.domain.lo = Vec3::Zero();
  c.domain.hi = Vec3(lx, bed_height, lz);
  c.domain.periodic = {true, false, true};
  c.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(bed_height)};
  c.skin = 1e-4;  // LIGGGHTS: neighbor 0.0001 bin
  return c;
}

/// The cache file of the base bed of n grains.
inline std::string bed_cache(std::size_t n) { return "lesdem_bench_dem_bed_" + std::to_string(n) + ".csv"; }

/// The positions in a cache file (empty when there is none).
inline std::vector<Vec3> read_bed(const std::string& file) {
  std::vector<Vec3> x;
  std::ifstream in(file);
  double a, b, c;
  char s1, s2;
  while (in >> a >> s1 >> b >> s2 >> c) x.emplace_back(a, b, c);
  return x;
}

/// Pours n grains into an l x l footprint, settles them (LIGGGHTS' settled criterion) and
/// writes the positions to bed_cache(n); returns them.
inline std::vector<Vec3> pour_bed(std::size_t n, double l) {
  dem::System<dem::contact::HertzMindlin> s(bed_law(), bed_config(l, l));
  const double slab_top = 0.0003 + 0.012 * static_cast<double>(n) / 40000.0 * (0.03 * 0.03) / (l * l);
  const auto g = dem::insertion::random_fill(dem::insertion::Box{Vec3(0, 0.0003, 0), Vec3(l, slab_top, l)}, n,
                                             dem::insertion::Diameters{bed_diameter, bed_diameter}, 32452867);
  for (const auto& q : g) s.add_grain(q.centre, q.radius, bed_density, Vec3(0, -0.05, 0));
  const double ke_limit = 2e-9 * static_cast<double>(n) / 40000.0;
  for (int chunk = 0; chunk < 24; ++chunk) {
    for (int k = 0; k < 5000; ++k) s.step(bed_dt);
    if (chunk >= 2 && s.kinetic_energy() < ke_limit) break;
  }
  std::vector<Vec3> x;
  std::ofstream out(bed_cache(n));
  char buf[128];
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 q = s.particles().get<dem::field::Position>(i);
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", q.x(), q.y(), q.z());
    out << buf;
    x.push_back(q);
  }
  return x;
}

}  // namespace lesdem::bench
