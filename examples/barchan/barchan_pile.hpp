// SPDX-License-Identifier: MIT
// The barchan example's own small pieces: the conical pouring region used to build the
// initial pile, the save/restore of a grain system's public state (positions, velocities,
// spins, sizes, masses, global ids) in an io checkpoint archive, and the settled pile read
// back (its shape, its radial profile, the grain whose force series is followed).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/radial_profile.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/insertion/random.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/csv.hpp"

namespace lesdem::examples::barchan {

/// Upright cone on the floor, apex up: base radius `radius` (m) centred at (x, z) of
/// `centre`, height `height` (m). A Region for dem::insertion::random_fill.
struct Cone {
  Vec3 centre = Vec3::Zero();  ///< x, z of the axis (y ignored)
  double radius = 0.01;        ///< m, > 0
  double height = 0.003;       ///< m, > 0
  double y0 = 0.0;             ///< m, floor

  Vec3 sample(dem::insertion::Random& rng, double r) const {
    // Rejection from the bounding cylinder: a sphere of radius r fits when its centre lies
    // at least r inside the lateral surface (measured horizontally, conservative) and above
    // the floor.
    for (;;) {
      const double a = rng.uniform(-radius, radius), b = rng.uniform(-radius, radius);
      const double y = rng.uniform(y0 + r, y0 + height);
      const double rho = std::sqrt(a * a + b * b);
      const double rmax = radius * (1.0 - (y - y0) / height) - r;
      if (rmax > 0.0 && rho <= rmax) return {centre.x() + a, y, centre.z() + b};
    }
  }
  bool fits(double r) const { return radius > 2 * r && height > 3 * r; }
  double volume() const { return std::numbers::pi * radius * radius * height / 3.0; }
};

/// Writes the public state of every grain under `prefix`.
template <class Grains>
void save_grains(io::CheckpointWriter& w, const std::string& prefix, const Grains& g) {
  const auto& p = g.particles();
  const std::size_t n = p.size();
  std::vector<double> x(3 * n), v(3 * n), om(3 * n, 0.0), r(n), m(n);
  std::vector<std::uint64_t> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      x[3 * i + d] = p.template get<dem::field::Position>(i)[d];
      v[3 * i + d] = p.template get<dem::field::Velocity>(i)[d];
      if constexpr (Grains::has_rotation) om[3 * i + d] = p.template get<dem::field::Omega>(i)[d];
    }
    r[i] = p.template get<dem::field::Radius>(i);
    m[i] = p.template get<dem::field::Mass>(i);
    id[i] = p.template get<dem::field::GlobalId>(i);
  }
  w.put(prefix + "/count", static_cast<std::uint64_t>(n));
  w.put(prefix + "/time", g.time());
  w.put(prefix + "/position", x);
  w.put(prefix + "/velocity", v);
  w.put(prefix + "/omega", om);
  w.put(prefix + "/radius", r);
  w.put(prefix + "/mass", m);
  w.put(prefix + "/id", id);
  w.put(prefix + "/outflow_ids", g.outflow().ids);
  w.put(prefix + "/outflow_times", g.outflow().times);
}

/// Adds the grains stored under `prefix` to an empty system (same order, ids restored).
/// The DEM's private state (tangential contact histories, neighbour list, re-sort
/// schedule) is not part of the System's public interface and restarts from zero.
/// Returns the stored DEM time.
template <class Grains>
double load_grains(const io::CheckpointReader& rd, const std::string& prefix, Grains& g) {
  if (g.size() != 0) throw Error("load_grains: target system", std::to_string(g.size()) + " grains", "an empty system");
  const auto n = static_cast<std::size_t>(rd.get_uint64(prefix + "/count"));
  const auto x = rd.get_vector<double>(prefix + "/position"), v = rd.get_vector<double>(prefix + "/velocity");
  const auto om = rd.get_vector<double>(prefix + "/omega"), r = rd.get_vector<double>(prefix + "/radius");
  const auto m = rd.get_vector<double>(prefix + "/mass");
  const auto id = rd.get_vector<std::uint64_t>(prefix + "/id");
  if (x.size() != 3 * n || v.size() != 3 * n || om.size() != 3 * n || r.size() != n || m.size() != n || id.size() != n)
    throw Error("checkpoint " + prefix + " array sizes in " + rd.path(), "inconsistent", std::to_string(n) + " grains");
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = m[i] / (4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i]);
    const std::size_t k = g.add_grain(Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]), r[i], rho,
                                      Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]), Vec3(om[3 * i], om[3 * i + 1], om[3 * i + 2]));
    g.particles().template get<dem::field::Mass>(k) = m[i];  // bit for bit, not via rho
    g.particles().template get<dem::field::GlobalId>(k) = id[i];
  }
  return rd.get_double(prefix + "/time");
}


/// The settled pile the coupled run starts from, as stored under "pile" in pile.bin.
struct InitialPile {
  std::vector<std::uint64_t> ids;  ///< grain ids
  std::vector<double> xyz;         ///< positions, interleaved x y z, m
  analysis::DuneGeometry geometry; ///< its shape (height, L, W, centroid)
};

/// Reads the pile from `file` into `map` (rebuilt from it), measures it, and writes its bed
/// (bed_pile.vti) and its radial profile about the centroid beside the cone of the same
/// height (pile_profile.csv: rings of 1 mm out to 1.6 R) into `out`.
inline InitialPile read_initial_pile(const std::filesystem::path& file, analysis::BedHeightMap& map, const analysis::DuneOptions& dopt,
                                     double pile_radius, const std::filesystem::path& out) {
  InitialPile pile;
  const io::CheckpointReader rd(file);
  pile.ids = rd.get_vector<std::uint64_t>("pile/id");
  pile.xyz = rd.get_vector<double>("pile/position");
  map.build(pile.xyz, rd.get_vector<double>("pile/radius"));
  pile.geometry = analysis::measure_dune(map, dopt);
  analysis::write_vti(out / "bed_pile.vti", map);
  const double dr = 1e-3;
  const auto nr = static_cast<std::size_t>(std::ceil(1.6 * pile_radius / dr));
  const auto h = analysis::radial_profile(map, pile.geometry.centroid.x, pile.geometry.centroid.z, dr, nr);
  double h_max = 0;
  for (double v : map.heights()) h_max = std::max(h_max, v);
  io::CsvTable prof({"r", "r_over_R", "h_mean", "cone_h"});
  for (std::size_t b = 0; b < nr; ++b) {
    const double r = (b + 0.5) * dr;
    prof.add_row({r, r / pile_radius, h[b], std::max(0.0, h_max * (1.0 - r / pile_radius))});
  }
  prof.write(out / "pile_profile.csv");
  return pile;
}

/// The grain whose force series is followed: on the pile's surface (not buried more than
/// 0.6 d below the bed map), nearest the upstream periphery (x_c - 0.6 R) on the symmetry
/// line; it starts upstream and is entrained toward the crest. d: grain diameter, m.
inline std::uint64_t upstream_surface_grain(const InitialPile& pile, const analysis::BedHeightMap& map, double d, double pile_radius) {
  double best = 1e300;
  std::uint64_t id = 0;
  for (std::size_t i = 0; i < pile.ids.size(); ++i) {
    const double x = pile.xyz[3 * i], y = pile.xyz[3 * i + 1], z = pile.xyz[3 * i + 2];
    if (y + 0.5 * d < map.height_at(x, z) - 0.6 * d) continue;  // buried
    const double score = std::abs(x - (pile.geometry.centroid.x - 0.6 * pile_radius)) + std::abs(z - pile.geometry.centroid.z);
    if (score < best) best = score, id = pile.ids[i];
  }
  return id;
}

}  // namespace lesdem::examples::barchan
