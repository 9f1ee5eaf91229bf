// SPDX-License-Identifier: MIT
// Saffman (1965) shear lift with Mei's (1992) finite-Reynolds correction, in the vector
// form of Loth & Dorgan (2009):
//   F_L = 1.615 rho_f d^2 sqrt(nu / |omega|) C (u_f - v) x omega,
//   C = (1 - 0.3314 sqrt(beta)) exp(-Re_p / 10) + 0.3314 sqrt(beta)   for Re_p <= 40,
//   C = 0.0524 sqrt(beta Re_p)                                        for Re_p > 40,
//   beta = d |omega| / (2 |u_f - v|), Re_p = |u_f - v| d / nu.
// A disturbance force: its reaction goes back to the fluid.
#pragma once
#include <cmath>

#include <Eigen/Geometry>  // cross product

#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling::force {

/// Saffman shear lift with Mei's finite-Reynolds correction (vector form of Loth & Dorgan).
struct SaffmanMeiLift {
  using category = fluid_force_tag;
  using needs = fields<field::Velocity, field::Vorticity>;  ///< reads u_f and curl u_f
  static constexpr bool returns_to_fluid = true;  ///< a disturbance force: the reaction goes to the fluid
  /// Adds the lift F_L to the explicit and returned forces (nothing at zero slip or vorticity).
  void contribute(const FluidSample& f, const GrainSample& g, GrainForcing& out) const {
    const Vec3 slip = f.velocity - g.velocity;
    const double w = slip.norm(), om = f.vorticity.norm();
    if (w <= 0.0 || om <= 0.0) return;
    const double d = g.diameter, re = w * d / f.viscosity, beta = 0.5 * d * om / w;
    const double c = re <= 40.0 ? (1.0 - 0.3314 * std::sqrt(beta)) * std::exp(-0.1 * re) + 0.3314 * std::sqrt(beta)
                                : 0.0524 * std::sqrt(beta * re);
    const Vec3 lift = 1.615 * f.density * d * d * std::sqrt(f.viscosity / om) * c * slip.cross(f.vorticity);
    out.explicit_force += lift;
    out.returned_force += lift;
  }
};
static_assert(FluidForce<SaffmanMeiLift>);

}  // namespace lesdem::coupling::force
