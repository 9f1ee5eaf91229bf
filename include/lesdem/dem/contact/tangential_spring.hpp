// SPDX-License-Identifier: MIT
// The tangential history spring shared by HertzMindlin and LinearSpringDashpot (LIGGGHTS
// `tangential history`): the accumulated tangential displacement xi is rotated into the
// current tangent plane (keeping its length), incremented by vt dt, and truncated to the
// Coulomb limit while sliding. Two limits: LIGGGHTS' (the spring is truncated, damping is
// added only while sticking, so spring + damping may briefly exceed mu F_n) and the strict
// one (the total tangential force never exceeds mu |F_n|).
#pragma once
#include <cmath>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"

namespace lesdem::dem::contact {

/// History of a tangential spring: accumulated tangential displacement of i relative to j, m.
struct TangentialSpring {
  double xi[3] = {0.0, 0.0, 0.0};  ///< accumulated tangential displacement of i relative to j, m
  void reset() { xi[0] = xi[1] = xi[2] = 0.0; }  ///< contact opened: the spring is relaxed
  TangentialSpring flipped() const { return {{-xi[0], -xi[1], -xi[2]}}; }  ///< the spring seen from j
  bool active() const { return xi[0] != 0.0 || xi[1] != 0.0 || xi[2] != 0.0; }  ///< stretched
};
static_assert(ContactHistory<TangentialSpring>);

/// How the Coulomb limit bounds the tangential force.
enum class CoulombLimit {
  /// LIGGGHTS' `tangential history`: |k_t xi| <= mu |F_n|; the damping -gamma_t v_t is added
  /// only while the spring is below the limit (the total may exceed mu |F_n| while sticking).
  spring,
  /// The total: |F_t| = |-k_t xi - gamma_t v_t| <= mu |F_n|; when the trial force exceeds
  /// it, F_t is scaled onto the limit (in the trial's direction) and the spring is set to
  /// carry exactly that force.
  total,
};

/// Throws lesdem::Error unless `limit` is one of CoulombLimit's values.
inline void require_coulomb_limit(const char* name, CoulombLimit limit) {
  if (limit != CoulombLimit::spring && limit != CoulombLimit::total)
    throw Error(name, std::to_string(static_cast<int>(limit)), "spring (0), total (1)");
}

namespace detail {
/// Updates the spring and returns the tangential force on i:
/// F_t = -k_t xi - gamma_t v_t, and |k_t xi| <= mu |F_n| (sliding: F_t = -mu |F_n| xi/|xi|,
/// no damping, xi rescaled), exactly as LIGGGHTS' tangential_model_history.
LESDEM_ALWAYS_INLINE Vec3 tangential_force(TangentialSpring& h, const ContactPoint& cp, double kt, double gt,
                             double mu, double fn, bool strict = false) {
  Vec3 xi(h.xi[0], h.xi[1], h.xi[2]);
  const double xn = xi.dot(cp.normal);
  if (xn != 0.0) {  // rotate into the current tangent plane, keeping |xi|
    const double x2 = xi.squaredNorm();
    xi -= xn * cp.normal;
    const double q = xn * xn / x2;  // sin^2 of the tilt since the last step: tiny
    // |xi| x 1/sqrt(1 - q): a series while q < 1e-3 (error < 4e-10), saving a sqrt in the
    // hottest loop of the code.
    xi *= q < 1e-3 ? 1.0 + q * (0.5 + 0.375 * q) : (q < 1.0 ? 1.0 / std::sqrt(1.0 - q) : 0.0);
  }
  xi += cp.vt * cp.dt;
  const double limit = mu * std::abs(fn);
  const double fs2 = kt * kt * xi.squaredNorm();
  Vec3 ft;
  if (strict) {  // CoulombLimit::total
    ft = -kt * xi - gt * cp.vt;
    const double f2 = ft.squaredNorm();
    if (f2 > limit * limit) {
      ft *= limit / std::sqrt(f2);
      // The spring holds the sliding force alone (|k_t xi| = mu |F_n|). Holding the damping
      // as well (Luding's xi = -(F_t + gamma_t v_t) / k_t) stores a spring ~ gamma_t |v_t| /
      // k_t against the slip, which the next step's larger Hertz k_t turns into a force
      // along the slip while the contact loads.
      xi = kt > 0.0 ? Vec3(-ft / kt) : Vec3::Zero();
    }
  } else if (fs2 > limit * limit) {
    const double ratio = limit / std::sqrt(fs2);
    xi *= ratio;
    ft = -kt * xi;
  } else {
    ft = -kt * xi - gt * cp.vt;
  }
  h.xi[0] = xi.x(); h.xi[1] = xi.y(); h.xi[2] = xi.z();
  return ft;
}
}  // namespace detail
}  // namespace lesdem::dem::contact
