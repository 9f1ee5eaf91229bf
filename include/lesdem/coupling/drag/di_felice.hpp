// SPDX-License-Identifier: MIT
// Di Felice (1994) drag with the void-fraction correction eps^(-chi):
//   Re_p = eps rho_f d w / mu, C_D = (0.63 + 4.8 / sqrt(Re_p))^2,
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re_p)^2 / 2),
//   F_D = (1/2) C_D rho_f (pi d^2/4) eps^2 w (u_f - u_p) eps^(-chi).
#pragma once
#include <numbers>
#include <algorithm>
#include <cmath>

#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Di Felice (1994): single-sphere C_D with the void-fraction correction eps^(-chi).
struct DiFelice {
  using category = drag_closure_tag;
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    const double eps = in.void_fraction, w = in.slip_speed;
    const double re = eps * detail::reynolds(in);
    // C_D w expanded so that w -> 0 is finite: 0.63^2 w + 2 (0.63)(4.8) sqrt(w) sqrt(w/Re) + 4.8^2 w/Re.
    const double w_over_re = in.viscosity / (eps * in.fluid_density * in.diameter);  // w / Re_p
    const double cd_w = 0.3969 * w + 6.048 * std::sqrt(w * w_over_re) + 23.04 * w_over_re;
    const double log_re = std::log10(std::max(re, 1e-30));
    const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - log_re) * (1.5 - log_re));
    const double area = 0.25 * std::numbers::pi * in.diameter * in.diameter;
    return 0.5 * cd_w * in.fluid_density * area * eps * eps * std::pow(eps, -chi);
  }
};
static_assert(DragClosure<DiFelice>);

}  // namespace lesdem::coupling::drag
