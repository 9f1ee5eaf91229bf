// SPDX-License-Identifier: MIT
// Damping <-> restitution mapping. A contact X'' = -X^a - c X^b X' (a = 3/2, b = 1/4 for
// Hertz with the LIGGGHTS damping ~ sqrt(S_n m*); a = 1, b = 0 for a linear spring) has a
// coefficient of restitution that depends on c only (not on the impact speed), so the
// damping that realises a given e is found once, at validation, by integrating that ODE.
// IWYU pragma: private, include <lesdem/dem.hpp>
#pragma once
#include <cmath>
#include <numbers>
#include <string>

#include "lesdem/core/error.hpp"

namespace lesdem::dem {

/// How a law turns the restitution coefficient e into normal damping.
enum class RestitutionModel {
  /// Damping calibrated so that the REALISED restitution equals e, and the normal force is
  /// clamped at zero (never attractive) at the end of a damped contact. Default.
  exact,
  /// LIGGGHTS verbatim: beta = ln e / sqrt(ln^2 e + pi^2), and the normal force may turn
  /// attractive at the end of the contact (LIGGGHTS' default, limitForce off). The realised
  /// restitution then differs from e for Hertz (see docs/dem-notes.md).
  liggghts,
};

namespace detail {

/// Throws lesdem::Error unless `model` is one of the enumerators (a cast such as
/// RestitutionModel(7) would otherwise fall through to the `exact` branch silently).
inline void require_restitution_model(RestitutionModel model) {
  if (model != RestitutionModel::exact && model != RestitutionModel::liggghts)
    throw Error("dem.contact.restitution_model", std::to_string(static_cast<int>(model)),
                "RestitutionModel::exact (0) or RestitutionModel::liggghts (1)");
}

/// beta = ln e / sqrt(ln^2 e + pi^2) (<= 0).
inline double restitution_beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Realised restitution of X'' = -F, F = X^a + c X^b X' from X = 0, X' = 1 (hertz: a = 3/2,
/// b = 1/4; otherwise a = 1, b = 0). attraction = false clamps F >= 0. RK4, step h.
inline double realised_restitution(double c, bool hertz, bool attraction, double h = 1.0e-3) {
  auto acc = [&](double x, double v) {
    double f;
    if (x <= 0.0) f = 0.0;
    else if (hertz) f = x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * v;
    else f = x + c * v;
    if (!attraction && f < 0.0) f = 0.0;
    return -f;
  };
  double x = 0.0, v = 1.0;
  for (int step = 0; step < 2000000; ++step) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && step > 0) {  // separation: interpolate v at x = 0
      const double s = x / (x - xn);
      return -(v + s * (vn - v));
    }
    if (!attraction && vn < 0.0 && acc(xn, vn) == 0.0) return -vn;  // force off: free flight
    x = xn, v = vn;
  }
  return 0.0;  // never separated (fully overdamped)
}

/// Damping c (>= 0) whose realised restitution without attraction is e, by bisection.
inline double damping_for_restitution(double e, bool hertz) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (realised_restitution(hi, hertz, false) > e && hi < 1e6) lo = hi, hi *= 2.0;
  for (int it = 0; it < 48; ++it) {
    const double mid = 0.5 * (lo + hi);
    (realised_restitution(mid, hertz, false) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace detail
}  // namespace lesdem::dem
