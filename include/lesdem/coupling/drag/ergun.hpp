// SPDX-License-Identifier: MIT
// Ergun (1952) packed-bed drag (the dense branch of Gidaspow):
//   beta = 150 (1 - eps)^2 mu / (eps d^2) + 1.75 (1 - eps) rho_f w / d,
//   F_D = beta V_p / (1 - eps) (u_f - u_p).
#pragma once
#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Ergun (1952) packed-bed drag (the dense branch of Gidaspow).
struct Ergun {
  using category = drag_closure_tag;
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    const double eps = in.void_fraction, d = in.diameter;
    // beta / (1 - eps), the (1 - eps) cancelled so eps -> 1 stays finite.
    const double beta_over = 150.0 * (1.0 - eps) * in.viscosity / (eps * d * d) +
                             1.75 * in.fluid_density * in.slip_speed / d;
    return beta_over * detail::sphere_volume(d);
  }
};
static_assert(DragClosure<Ergun>);

}  // namespace lesdem::coupling::drag
