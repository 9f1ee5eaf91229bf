// SPDX-License-Identifier: MIT
// Terminal settling speed of one grain under a drag closure: the root w of
// (rho_p - rho_f) V_p g = K(w) w, found by bracketing and bisection (K w is increasing
// in w for every closure here). The reference the settling tests and example compare to.
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// \tparam Closure a DragClosure
/// \param d grain diameter (m), rho_p grain density, rho_f fluid density (kg/m^3),
///        nu kinematic viscosity (m^2/s), g gravity (m/s^2), eps void fraction.
/// \return terminal slip speed (m/s), relative accuracy ~1e-14.
template <DragClosure Closure>
double terminal_velocity(const Closure& closure, double d, double rho_p, double rho_f, double nu,
                         double g, double eps = 1.0) {
  require_positive("diameter", d);
  require_positive("fluid density", rho_f);
  require_positive("viscosity", nu);
  require_positive("gravity", g);
  require_in_range("terminal_velocity eps", eps, 0.0, 1.0, {false, true});
  if (!(rho_p > rho_f) || !std::isfinite(rho_p))
    throw Error("grain density", lesdem::detail::to_text(rho_p), "> fluid density (a settling grain), finite");
  if constexpr (requires { closure.validated(); }) (void)closure.validated();
  const double weight = (rho_p - rho_f) * detail::sphere_volume(d) * g;
  if (!std::isfinite(weight))
    throw Error("terminal velocity: submerged weight (rho_p - rho_f) V g", lesdem::detail::to_text(weight), "finite (N)");
  auto excess = [&](double w) {
    return closure.coefficient({d, eps, w, rho_f, rho_f * nu}) * w - weight;
  };
  double lo = 0.0, hi = 1e-3;
  while (excess(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e4) throw Error("terminal velocity", ">1e4 m/s", "a closure whose drag grows with slip");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace lesdem::coupling::drag
