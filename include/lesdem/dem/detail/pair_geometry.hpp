// SPDX-License-Identifier: MIT
// The geometry of a contact, in one place: the separation of a grain from a neighbour's
// periodic image (the list scan, the history carry across rebuilds and the overlap monitor
// all use it, so they agree on which pairs touch to the last bit), and the reduction of a
// grain-grain or grain-wall contact to the ContactPoint a law sees. Filled coefficient by
// coefficient: a whole Eigen object copy inside the vectorised contact loop stops GCC from
// vectorising it.
#pragma once
#include <cstddef>

#include "lesdem/core/simd.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/domain.hpp"

namespace lesdem::dem::detail {

/// d = x_i - x_j + shift (j's periodic image) and r2 = |d|^2.
struct Separation {
  double d[3];
  double r2;
};

/// The separation of a grain at (xi0, xi1, xi2) from grain xj's image shifted by s.
inline Separation separation(double xi0, double xi1, double xi2, const double* xj, const Vec3& s) {
  Separation p;
  p.d[0] = xi0 - xj[0] + s[0], p.d[1] = xi1 - xj[1] + s[1], p.d[2] = xi2 - xj[2] + s[2];
  p.r2 = p.d[0] * p.d[0] + p.d[1] * p.d[1] + p.d[2] * p.d[2];
  return p;
}
/// The separation of grain i from grain j's image shifted by s (x: 3 n coordinates).
inline Separation separation(const double* x, std::size_t i, std::size_t j, const Vec3& s) {
  return separation(x[3 * i], x[3 * i + 1], x[3 * i + 2], x + 3 * j, s);
}
/// True when two spheres at squared distance r2 with radii summing to rs overlap.
inline bool touching(double r2, double rs) { return r2 < rs * rs; }

/// A grain-grain contact at distance `dist` (1/dist = inv) along (d0, d1, d2) (from j to i):
/// normal, overlap, effective radius and mass, time step.
LESDEM_ALWAYS_INLINE ContactPoint pair_point(double d0, double d1, double d2, double dist, double inv, double ri, double rj,
                               double mi, double mj, double dt) {
  ContactPoint cp;
  const double rs = ri + rj;
  cp.normal[0] = d0 * inv, cp.normal[1] = d1 * inv, cp.normal[2] = d2 * inv;
  cp.overlap = rs - dist;
  cp.r_eff = ri * rj / rs;
  cp.m_eff = mi * mj / (mi + mj);
  cp.dt = dt;
  return cp;
}

/// A grain-wall contact of a grain of radius ri and mass mi whose centre lies `dist` from
/// the wall (dist < ri).
LESDEM_ALWAYS_INLINE ContactPoint wall_point(const PlaneWall& wall, double dist, double ri, double mi, double dt) {
  ContactPoint cp;
  cp.normal = wall.normal;
  cp.overlap = ri - dist;
  cp.r_eff = ri;
  cp.m_eff = mi;
  cp.dt = dt;
  cp.wall = true;
  return cp;
}

/// Completes cp from vr, the velocity of i's centre relative to j's (or the wall's): the
/// normal part vn, and the tangential velocity of the contact point once the spin part
/// `spin_velocity` ((a_i w_i + a_j w_j) x n, lever arms a to the contact point) is removed.
LESDEM_ALWAYS_INLINE void set_relative_motion(ContactPoint& cp, Vec3 vr, const Vec3& spin_velocity) {
  const Vec3& n = cp.normal;
  cp.vn = vr.dot(n);
  vr -= spin_velocity;
  cp.vt = vr - vr.dot(n) * n;
}
/// The same without rotation (no spin part).
LESDEM_ALWAYS_INLINE void set_relative_motion(ContactPoint& cp, const Vec3& vr) {
  const Vec3& n = cp.normal;
  cp.vn = vr.dot(n);
  cp.vt = vr - vr.dot(n) * n;
}

}  // namespace lesdem::dem::detail
