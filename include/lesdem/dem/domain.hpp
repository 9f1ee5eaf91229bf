// SPDX-License-Identifier: MIT
// Boundaries of a grain scene: the box and its periodic axes, plane walls (same contact law
// as grain-grain), an outflow face that removes grains and records what left. No inflow.
#pragma once
#include <array>
#include <cmath>
#include <string>
#include <cstdint>
#include <numeric>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"

namespace lesdem::dem {

/// The box [lo, hi). Periodic axes wrap grains back into [lo, hi) at neighbour rebuilds and
/// see periodic images; along other axes lo/hi are only informative (walls bound grains).
struct Domain {
  Vec3 lo = Vec3::Zero();                      ///< m
  Vec3 hi = Vec3::Ones();                      ///< m, > lo on periodic axes
  std::array<bool, 3> periodic{false, false, false};  ///< periodic x, y, z; default none

  Vec3 length() const { return hi - lo; }  ///< hi - lo, m
  /// Throws lesdem::Error unless lo and hi are finite and hi > lo on every periodic axis.
  void validate() const {
    for (int d = 0; d < 3; ++d) {
      require_finite("dem.domain.lo[" + std::to_string(d) + "]", lo[d]);
      require_finite("dem.domain.hi[" + std::to_string(d) + "]", hi[d]);
    }
    for (int d = 0; d < 3; ++d)
      if (periodic[d] && !(hi[d] > lo[d]))
        throw Error("dem.domain.hi[" + std::to_string(d) + "]", lesdem::detail::to_text(hi[d]),
                    "> domain.lo on a periodic axis (" + lesdem::detail::to_text(lo[d]) + ")");
  }
};

/// An infinite plane wall through `point` with unit `normal` pointing into the grains' side.
struct PlaneWall {
  Vec3 point = Vec3::Zero();        ///< m
  Vec3 normal = Vec3::UnitY();      ///< unit (normalised by validate), into the domain
  Vec3 velocity = Vec3::Zero();     ///< in-plane wall velocity, m/s (moving floor / lid)

  /// Wall y = const facing +y (a floor).
  static PlaneWall floor(double y) { return {Vec3(0, y, 0), Vec3::UnitY(), Vec3::Zero()}; }
  /// Wall y = const facing -y (a lid).
  static PlaneWall lid(double y) { return {Vec3(0, y, 0), -Vec3::UnitY(), Vec3::Zero()}; }
  /// A copy with a unit normal and the velocity projected into the plane; throws
  /// lesdem::Error for a zero or non-finite normal, or a point or velocity with a NaN or
  /// infinite component.
  PlaneWall validated() const {
    auto finite = [](const char* name, const Vec3& v) {
      if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()))
        throw Error(name, "(" + lesdem::detail::to_text(v.x()) + ", " + lesdem::detail::to_text(v.y()) + ", " +
                              lesdem::detail::to_text(v.z()) + ")", "a vector of finite components");
    };
    finite("dem.wall.point", point);
    finite("dem.wall.velocity", velocity);
    const double l = normal.norm();
    if (!(l > 0.0) || !std::isfinite(l)) throw Error("dem.wall.normal", lesdem::detail::to_text(l) + " (norm)", "a non-zero finite vector");
    PlaneWall w = *this;
    w.normal /= l;
    w.velocity -= w.velocity.dot(w.normal) * w.normal;
    return w;
  }
};

/// Outflow face: grains whose centre has coordinate[axis] > position are removed at the end
/// of the step in which they crossed, and recorded.
struct Outflow {
  bool enabled = false;    ///< default false: no outflow
  int axis = 0;            ///< 0 = x, 1 = y, 2 = z; must not be periodic
  double position = 0.0;   ///< m, finite
};

/// Grains that left through the outflow face, in the order they left.
struct OutflowRecord {
  std::vector<std::uint64_t> ids;  ///< global ids
  std::vector<double> masses;      ///< kg
  std::vector<double> times;       ///< s, end of the step in which they were removed
  std::size_t size() const { return ids.size(); }  ///< grains removed
  /// Mass of the grains removed, kg.
  double total_mass() const { return std::accumulate(masses.begin(), masses.end(), 0.0); }
};

}  // namespace lesdem::dem
