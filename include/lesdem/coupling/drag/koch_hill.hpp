// SPDX-License-Identifier: MIT
// Koch-Hill drag (Hill, Koch & Ladd 2001; Koch & Hill 2001), fitted to lattice-Boltzmann
// simulations of flow through random sphere arrays, in the form CFDEM (KochHillDrag, model
// A) and MFiX use for moderate Reynolds numbers. The worked example of
// docs/writing-a-policy.md: it is added exactly as that page says.
#pragma once
#include <cmath>
#include <numbers>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Koch-Hill drag closure. With phi = 1 - eps the solid fraction and
/// Re = eps rho_f d w / mu the (interstitial) particle Reynolds number:
///
///     F0 = (1 + 3 sqrt(phi/2) + (135/64) phi ln(phi) + 16.14 phi)
///          / (1 + 0.681 phi - 8.48 phi^2 + 8.16 phi^3)      for phi < dense_solid_fraction
///     F0 = 10 phi / eps^3                                    otherwise
///     F3 = 0.0673 + 0.212 phi + 0.0232 / eps^5
///     K  = 3 pi mu d eps^2 (F0 + F3 Re / 2),   F_D = K (u_f - u_p).
///
/// The factor 1/2 on F3 converts Koch & Hill's radius-based Reynolds number to the
/// diameter-based one (van Buijtenen et al. 2011). In clear fluid (eps = 1) K reduces to
/// 3 pi mu d (1 + 0.0905 Re / 2): Stokes drag with a small inertial correction. The fit is
/// calibrated for Re up to ~ O(100). CFDEM's source writes 135/64 in integer arithmetic
/// (= 2); the published coefficient 2.109375 is used here.
struct KochHill {
  using category = drag_closure_tag;
  /// Solid fraction at which F0 switches from the dilute fit to the dense (Carman-like)
  /// form; dimensionless, default 0.4 (Hill, Koch & Ladd), meaningful in (0, 0.6).
  double dense_solid_fraction = 0.4;
  /// A copy after checking dense_solid_fraction in (0, 0.6) (throws lesdem::Error).
  KochHill validated() const {
    require_in_range("drag::KochHill.dense_solid_fraction", dense_solid_fraction, 0.0, 0.6, {false, false});
    return *this;
  }

  /// Drag coefficient K (kg/s) of one grain, finite at zero slip.
  double coefficient(const DragInput& in) const {
    const double eps = in.void_fraction;
    const double phi = eps < 1.0 ? 1.0 - eps : 0.0;
    double f0;
    if (phi < dense_solid_fraction) {
      const double phi_log_phi = phi > 0.0 ? phi * std::log(phi) : 0.0;  // -> 0 in clear fluid
      f0 = (1.0 + 3.0 * std::sqrt(0.5 * phi) + (135.0 / 64.0) * phi_log_phi + 16.14 * phi) /
           (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
    } else {
      f0 = 10.0 * phi / (eps * eps * eps);
    }
    const double eps2 = eps * eps;
    const double f3 = 0.0673 + 0.212 * phi + 0.0232 / (eps2 * eps2 * eps);
    const double re = eps * detail::reynolds(in);
    return 3.0 * std::numbers::pi * in.viscosity * in.diameter * eps2 * (f0 + 0.5 * f3 * re);
  }
};
static_assert(DragClosure<KochHill>);

}  // namespace lesdem::coupling::drag
