// SPDX-License-Identifier: MIT
// The grain updates of velocity Verlet: the half kick (v += h a, with the external hook's
// implicit drag and added mass; w += h T / I) and the drift (x += dt v, returning the
// largest squared displacement since the last neighbour build), plus the hook's explicit
// force added to the contact forces. A step fuses them into two passes over the grains
// (kick + drift, force + kick): one OpenMP region each instead of four, and each grain's
// columns read once.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>

#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/external.hpp"

namespace lesdem::dem {

/// Grain columns the kick writes (omega, torque, inertia: null without rotation).
struct KickColumns {
  double* v = nullptr;              ///< velocities, 3 n
  double* force = nullptr;          ///< 3 n (the hook's explicit force is added to it)
  const double* mass = nullptr;     ///< n
  double* omega = nullptr;          ///< 3 n (rotation only)
  const double* torque = nullptr;   ///< 3 n (rotation only)
  const double* inertia = nullptr;  ///< n (rotation only)
  std::size_t n = 0;                ///< grains
};

/// F += ext.force(i) for every grain (nothing unless External::has_force).
template <class External>
void add_external_forces(External& ext, double* F, std::size_t n, detail::GrainLoops loops) {
  if constexpr (External::has_force) {
    loops.for_each("lesdem::dem::external_force", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
      const Vec3 f = ext.force(static_cast<std::size_t>(i));
      for (int d = 0; d < 3; ++d) F[3 * i + d] += f[d];
    });
  } else {
    (void)ext, (void)F, (void)n, (void)loops;
  }
}

/// Half kick of grain i by h seconds: v += h a (drag implicit), w += h T / I. With `load`
/// (a sleep check's step), load[3 i..] = F + m_eff k u + m g: the net force the grain would
/// feel at rest (F: contacts and the hook's explicit force).
template <bool Rotation, class External>
inline void kick_grain(std::size_t i, double h, const KickColumns& c, const Vec3& g, External& ext, double* load = nullptr) {
  const double* F = c.force;
  const double* m = c.mass;
  // Scalar components, no Vec3 temporaries: GCC spills those to the stack in pieces and
  // reloads them across the pieces (a failed store forward stalls every grain).
  double me = m[i], inv_m = 1.0 / me, gs = 1.0;
  if constexpr (External::has_added_mass) {
    me = ext.effective_mass(i);
    inv_m = 1.0 / me, gs = m[i] * inv_m;
  }
  double* vi = c.v + 3 * i;
  double a[3];
  for (int d = 0; d < 3; ++d) a[d] = F[3 * i + d] * inv_m + gs * g[d];
  if constexpr (External::has_drag) {
    const double k = ext.drag_rate(i);
    const Vec3 u = ext.drag_velocity(i);
    const double cc = 1.0 / (1.0 + h * k), to_impulse = h * k * me;
    Vec3 j;
    for (int d = 0; d < 3; ++d) {
      const double vn = (vi[d] + h * (a[d] + k * u[d])) * cc;
      j[d] = to_impulse * (u[d] - vn);
      vi[d] = vn;
    }
    ext.add_drag_impulse(i, j);
    if (load)
      for (int d = 0; d < 3; ++d) load[3 * i + d] = F[3 * i + d] + me * k * u[d] + m[i] * g[d];
  } else {
    for (int d = 0; d < 3; ++d) vi[d] += h * a[d];
    if (load)
      for (int d = 0; d < 3; ++d) load[3 * i + d] = F[3 * i + d] + m[i] * g[d];
  }
  if constexpr (Rotation) {
    const double s = h / c.inertia[i];
    for (int d = 0; d < 3; ++d) c.omega[3 * i + d] += s * c.torque[3 * i + d];
  }
}

/// A sleeping grain's half kick: it stays at rest (v = w = 0) and the fluid still feels it as
/// a grain at rest (drag impulse m_eff h k u); with `load`, its net force as in kick_grain.
template <bool Rotation, class External>
inline void hold_grain(std::size_t i, double h, const KickColumns& c, const Vec3& g, External& ext, double* load) {
  for (int d = 0; d < 3; ++d) c.v[3 * i + d] = 0.0;
  if constexpr (Rotation)
    for (int d = 0; d < 3; ++d) c.omega[3 * i + d] = 0.0;
  Vec3 f(c.force[3 * i] + c.mass[i] * g[0], c.force[3 * i + 1] + c.mass[i] * g[1], c.force[3 * i + 2] + c.mass[i] * g[2]);
  if constexpr (External::has_drag) {
    double me = c.mass[i];
    if constexpr (External::has_added_mass) me = ext.effective_mass(i);
    const double k = ext.drag_rate(i);
    const Vec3 u = ext.drag_velocity(i);
    ext.add_drag_impulse(i, Vec3(h * k * me * u));
    f += me * k * u;
  } else {
    (void)h, (void)ext;
  }
  if (load)
    for (int d = 0; d < 3; ++d) load[3 * i + d] = f[d];
}

/// The hook's explicit force added to F, then the half kick, grain by grain in one pass (the
/// same arithmetic as add_external_forces followed by a kick: both touch grain i only).
/// frozen (null: none) marks sleeping grains, which are held (hold_grain); load (null: not
/// wanted) receives every grain's net force at rest.
template <bool Rotation, class External>
void force_and_half_kick(double h, const KickColumns& c, const Vec3& g, External& ext, detail::GrainLoops loops,
                         const std::uint8_t* frozen = nullptr, double* load = nullptr) {
  double* F = c.force;
  loops.for_each("lesdem::dem::force_kick", 0, static_cast<std::ptrdiff_t>(c.n), [&](std::ptrdiff_t ii) {
    const auto i = static_cast<std::size_t>(ii);
    if constexpr (External::has_force) {
      const Vec3 f = ext.force(i);
      for (int d = 0; d < 3; ++d) F[3 * i + d] += f[d];
    }
    if (frozen && frozen[i]) return hold_grain<Rotation>(i, h, c, g, ext, load);
    kick_grain<Rotation>(i, h, c, g, ext, load);
  });
}

/// What a drift pass reports: the largest squared displacement since the last neighbour
/// build, and the largest coordinate along the outflow axis (-inf when there is none).
struct DriftExtent {
  double disp2 = 0.0;  ///< m^2
  double lead = -std::numeric_limits<double>::infinity();  ///< m
};

/// x += dt v for grain i; its squared displacement from x_ref.
inline double drift_grain(std::size_t i, double dt, double* x, const double* v, const double* x_ref) {
  double d2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    x[3 * i + d] += dt * v[3 * i + d];
    const double u = x[3 * i + d] - x_ref[3 * i + d];
    d2 += u * u;
  }
  return d2;
}

/// The first half kick (h) and the drift (dt) of velocity Verlet, grain by grain in one
/// pass (a kick, then x += dt v), with the extent of the move;
/// `lead_axis` < 0: no outflow axis to watch.
/// frozen (null: none) marks sleeping grains: held, not moved.
template <bool Rotation, class External>
DriftExtent kick_and_drift(double h, double dt, const KickColumns& c, double* x, const double* x_ref, const Vec3& g,
                           External& ext, int lead_axis, detail::GrainLoops loops, const std::uint8_t* frozen = nullptr) {
  const DriftExtent none{};
  return loops.reduce("lesdem::dem::kick_drift", 0, static_cast<std::ptrdiff_t>(c.n), none,
      [&](std::ptrdiff_t ii) {
        const auto i = static_cast<std::size_t>(ii);
        DriftExtent e;
        if (frozen && frozen[i]) {
          hold_grain<Rotation>(i, h, c, g, ext, nullptr);
          e.disp2 = drift_grain(i, 0.0, x, c.v, x_ref);
        } else {
          kick_grain<Rotation>(i, h, c, g, ext);
          e.disp2 = drift_grain(i, dt, x, c.v, x_ref);
        }
        if (lead_axis >= 0) e.lead = x[3 * i + static_cast<std::size_t>(lead_axis)];
        return e;
      },
      [](const DriftExtent& a, const DriftExtent& b) {
        return DriftExtent{a.disp2 < b.disp2 ? b.disp2 : a.disp2, a.lead < b.lead ? b.lead : a.lead};
      });
}

}  // namespace lesdem::dem
