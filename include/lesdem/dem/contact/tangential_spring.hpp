// SPDX-License-Identifier: MIT
// The tangential history spring shared by HertzMindlin and LinearSpringDashpot (LIGGGHTS
// `tangential history`): the accumulated tangential displacement xi is rotated into the
// current tangent plane (keeping its length), incremented by vt dt, and truncated to the
// Coulomb limit while sliding.
#pragma once
#include <cmath>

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

namespace detail {
/// Updates the spring and returns the tangential force on i:
/// F_t = -k_t xi - gamma_t v_t, and |k_t xi| <= mu |F_n| (sliding: F_t = -mu |F_n| xi/|xi|,
/// no damping, xi rescaled), exactly as LIGGGHTS' tangential_model_history.
LESDEM_ALWAYS_INLINE Vec3 tangential_force(TangentialSpring& h, const ContactPoint& cp, double kt, double gt,
                             double mu, double fn) {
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
  if (fs2 > limit * limit) {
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
