// SPDX-License-Identifier: MIT
// Schiller & Naumann (1933) drag of a single sphere, blind to the void fraction:
//   C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above;
//   F_D = (1/2) C_D rho_f (pi d^2 / 4) w (u_f - u_p).
#pragma once
#include <numbers>
#include <cmath>

#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Schiller-Naumann (1933) single-sphere drag (no void-fraction correction).
struct SchillerNaumann {
  using category = drag_closure_tag;
  /// C_D times the slip speed, finite at w = 0 (the Stokes limit 24 mu / (rho d)).
  static double cd_times_slip(double re, const DragInput& in) {
    if (re < 1000.0)
      return 24.0 * in.viscosity / (in.fluid_density * in.diameter) * (1.0 + 0.15 * std::pow(re, 0.687));
    return 0.44 * in.slip_speed;
  }
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    const double area = 0.25 * std::numbers::pi * in.diameter * in.diameter;
    return 0.5 * cd_times_slip(detail::reynolds(in), in) * in.fluid_density * area;
  }
};
static_assert(DragClosure<SchillerNaumann>);

}  // namespace lesdem::coupling::drag
