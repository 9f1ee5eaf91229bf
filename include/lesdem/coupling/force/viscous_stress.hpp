// SPDX-License-Identifier: MIT
// Viscous-stress force of the undisturbed flow, F = V_p div(tau) = V_p rho_f nu lap(u).
// Acts on grains only (DESIGN.md §3).
#pragma once
#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling::force {

/// Undisturbed-flow viscous-stress force V_p rho_f nu lap(u).
struct ViscousStress {
  using category = fluid_force_tag;
  using needs = fields<field::ViscousStress>;  ///< reads nu lap(u_f)
  static constexpr bool returns_to_fluid = false;  ///< acts on grains only (the fluid already carries this stress)
  /// Adds rho_f V_p nu lap(u_f) to the explicit force.
  void contribute(const FluidSample& f, const GrainSample& g, GrainForcing& out) const {
    out.explicit_force += f.density * g.volume() * f.viscous_stress;
  }
};
static_assert(FluidForce<ViscousStress>);

}  // namespace lesdem::coupling::force
