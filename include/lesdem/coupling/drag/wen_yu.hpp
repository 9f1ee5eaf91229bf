// SPDX-License-Identifier: MIT
// Wen & Yu (1966) drag for dilute to moderately dense suspensions (the dilute branch of
// Gidaspow, used at every void fraction):
//   beta = (3/4) C_D eps (1 - eps) rho_f w / d * eps^-2.65,
//   C_D = 24/(eps Re) (1 + 0.15 (eps Re)^0.687) for eps Re < 1000, else 0.44, Re = rho_f d w / mu;
//   F_D = beta V_p / (1 - eps) (u_f - u_p)  =>  K = (3/4) C_D w rho_f V_p / d * eps^-1.65.
#pragma once
#include <cmath>

#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Wen & Yu (1966): Schiller-Naumann C_D at eps Re_p with the eps^(-2.65) correction.
struct WenYu {
  using category = drag_closure_tag;
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    const double eps = in.void_fraction;
    const double re_eps = eps * detail::reynolds(in);
    // C_D w, finite at w = 0.
    const double cd_w = re_eps < 1000.0
        ? 24.0 * in.viscosity / (eps * in.fluid_density * in.diameter) * (1.0 + 0.15 * std::pow(re_eps, 0.687))
        : 0.44 * in.slip_speed;
    // K = beta V_p / (1 - eps) with the (1 - eps) factors cancelled analytically.
    return 0.75 * cd_w * eps * in.fluid_density / in.diameter * std::pow(eps, -2.65) *
           detail::sphere_volume(in.diameter);
  }
};
static_assert(DragClosure<WenYu>);

}  // namespace lesdem::coupling::drag
