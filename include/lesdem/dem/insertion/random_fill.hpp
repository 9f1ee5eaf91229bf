// SPDX-License-Identifier: MIT
// Insertion of grains: a regular lattice, and a seeded random non-overlapping fill of a box
// or vertical cylinder with polydisperse diameters (random sequential addition on a hash
// grid, also avoiding grains already present). Used to pour piles and build beds.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/insertion/random.hpp"

namespace lesdem::dem::insertion {

/// A sphere to insert.
struct Sphere {
  Vec3 centre;    ///< m
  double radius;  ///< m
};

/// Diameters uniformly distributed in [d_min, d_max] (equal: monodisperse), m.
struct Diameters {
  double d_min = 0.5e-3;  ///< smallest diameter, m, > 0; default 0.5 mm
  double d_max = 0.5e-3;  ///< largest diameter, m, >= d_min; default 0.5 mm
  /// Throws lesdem::Error unless 0 < d_min <= d_max, both finite.
  void validate() const {
    require_positive("dem.insertion.d_min", d_min);
    require_positive("dem.insertion.d_max", d_max);
    if (!(d_max >= d_min)) throw Error("dem.insertion.d_max", lesdem::detail::to_text(d_max), ">= d_min");
  }
  /// One diameter drawn from rng, m.
  double sample(Random& rng) const { return d_min == d_max ? d_min : rng.uniform(d_min, d_max); }
};

/// Axis-aligned box [lo, hi] that inserted spheres lie inside.
struct Box {
  /// Corners, m.
  ///@{
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();
  ///@}
  /// A uniform random centre for a sphere of radius r lying inside the box, m.
  Vec3 sample(Random& rng, double r) const {
    return {rng.uniform(lo.x() + r, hi.x() - r), rng.uniform(lo.y() + r, hi.y() - r), rng.uniform(lo.z() + r, hi.z() - r)};
  }
  bool fits(double r) const { return (hi - lo).minCoeff() > 2 * r; }  ///< a sphere of radius r fits
  Vec3 centre() const { return 0.5 * (lo + hi); }  ///< (lo + hi) / 2, m
  /// Throws lesdem::Error unless the corners are finite.
  void validate() const {
    for (int d = 0; d < 3; ++d) {
      require_finite("dem.insertion.box.lo", lo[d]);
      require_finite("dem.insertion.box.hi", hi[d]);
    }
  }
};

/// Vertical (y) cylinder: axis through (x, z) = (centre.x, centre.z), y in [y_lo, y_hi].
struct Cylinder {
  Vec3 centre = Vec3::Zero();  ///< x, z of the axis (y ignored)
  double radius = 1e-3;        ///< m
  /// y range, m.
  ///@{
  double y_lo = 0.0, y_hi = 1e-2;
  ///@}
  /// A uniform random centre for a sphere of radius r lying inside the cylinder, m.
  Vec3 sample(Random& rng, double r) const {
    const double rr = radius - r;
    for (;;) {
      const double a = rng.uniform(-rr, rr), b = rng.uniform(-rr, rr);
      if (a * a + b * b <= rr * rr) return {centre.x() + a, rng.uniform(y_lo + r, y_hi - r), centre.z() + b};
    }
  }
  bool fits(double r) const { return radius > r && y_hi - y_lo > 2 * r; }  ///< a sphere of radius r fits
  /// Throws lesdem::Error unless every coordinate and the radius are finite (an infinite
  /// radius would never draw a point inside).
  void validate() const {
    require_finite("dem.insertion.cylinder.centre", centre.x());
    require_finite("dem.insertion.cylinder.centre", centre.z());
    require_finite("dem.insertion.cylinder.radius", radius);
    require_finite("dem.insertion.cylinder.y_lo", y_lo);
    require_finite("dem.insertion.cylinder.y_hi", y_hi);
  }
};

/// The most spheres lattice() lays (a bound on what it allocates).
inline constexpr double max_lattice_spheres = 1e8;

/// Cubic lattice of spheres of diameter d with spacing `spacing` (>= d) filling the box
/// (at most max_lattice_spheres).
inline std::vector<Sphere> lattice(const Box& box, double d, double spacing) {
  box.validate();
  require_positive("dem.insertion.diameter", d);
  if (!(spacing >= d)) throw Error("dem.insertion.spacing", lesdem::detail::to_text(spacing), ">= diameter");
  std::vector<Sphere> out;
  const Vec3 len = box.hi - box.lo;
  double count = 1.0;
  for (int e = 0; e < 3; ++e) count *= std::max(0.0, std::floor((len[e] - d) / spacing) + 1.0);
  if (!(count <= max_lattice_spheres))
    throw Error("dem.insertion.spacing", lesdem::detail::to_text(spacing),
                "a spacing that lays at most 1e8 spheres in the box (this one: " + lesdem::detail::to_text(count) + ")");
  const int nx = static_cast<int>(std::floor((len.x() - d) / spacing)) + 1;
  const int ny = static_cast<int>(std::floor((len.y() - d) / spacing)) + 1;
  const int nz = static_cast<int>(std::floor((len.z() - d) / spacing)) + 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        out.push_back({box.lo + Vec3(0.5 * d + i * spacing, 0.5 * d + j * spacing, 0.5 * d + k * spacing), 0.5 * d});
  return out;
}

/// Seeded random non-overlapping fill: up to `count` spheres inside `region` that overlap
/// neither each other nor `existing`. Stops early (returns fewer) when max_attempts
/// consecutive trials fail (max_attempts in [1, 1e9]: a full region then costs a bounded
/// time). Deterministic for a given seed. A region with a validate() member is validated.
template <class Region>
std::vector<Sphere> random_fill(const Region& region, std::size_t count, const Diameters& dist, std::uint64_t seed,
                                const std::vector<Sphere>& existing = {}, std::size_t max_attempts = 10000) {
  dist.validate();
  if constexpr (requires { region.validate(); }) region.validate();
  if (max_attempts < 1 || max_attempts > 1000000000)
    throw Error("dem.insertion.max_attempts", std::to_string(max_attempts), "[1, 1e9]");
  if (!region.fits(0.5 * dist.d_max)) throw Error("dem.insertion.region", "too small", "larger than the largest diameter");
  Random rng(seed);
  const double h = dist.d_max;
  auto key = [&](const Vec3& x, int ox, int oy, int oz) {
    // Clamped before the cast: a cell index beyond int64 (a region 1e300 diameters wide) is
    // undefined behaviour; only its low 21 bits enter the key (the hash aliases, the overlap
    // test stays exact).
    const auto c = [&](double v, int o) { return static_cast<std::int64_t>(std::clamp(std::floor(v / h), -0x1p62, 0x1p62)) + o; };
    return (static_cast<std::uint64_t>(c(x.x(), ox) & 0x1fffff) << 42) | (static_cast<std::uint64_t>(c(x.y(), oy) & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(c(x.z(), oz) & 0x1fffff);
  };
  std::unordered_multimap<std::uint64_t, Sphere> grid;
  for (const auto& s : existing) grid.emplace(key(s.centre, 0, 0, 0), s);
  std::vector<Sphere> out;
  out.reserve(std::min<std::size_t>(count, 1u << 16));  // count may be "as many as fit"
  std::size_t fails = 0;
  while (out.size() < count && fails < max_attempts) {
    const double r = 0.5 * dist.sample(rng);
    const Vec3 x = region.sample(rng, r);
    bool ok = true;
    for (int oz = -1; oz <= 1 && ok; ++oz)
      for (int oy = -1; oy <= 1 && ok; ++oy)
        for (int ox = -1; ox <= 1 && ok; ++ox) {
          auto [a, b] = grid.equal_range(key(x, ox, oy, oz));
          for (auto it = a; it != b; ++it) {
            const double rs = r + it->second.radius;
            if ((it->second.centre - x).squaredNorm() < rs * rs) { ok = false; break; }
          }
        }
    if (!ok) { ++fails; continue; }
    fails = 0;
    out.push_back({x, r});
    grid.emplace(key(x, 0, 0, 0), out.back());
  }
  return out;
}

}  // namespace lesdem::dem::insertion
