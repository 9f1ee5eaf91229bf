// SPDX-License-Identifier: MIT
// Pressure-gradient force of the undisturbed flow, F = -V_p grad P, with P the full
// pressure: dynamic + mean driving gradient + hydrostatic, so a grain at rest in still
// water feels exactly the buoyancy -rho_f V_p g. Acts on grains only: the fluid equations
// already carry this stress (DESIGN.md §3).
#pragma once
#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling::force {

/// Undisturbed-flow pressure-gradient force -V_p grad P (full pressure: buoyancy included).
struct PressureGradient {
  using category = fluid_force_tag;
  using needs = fields<field::PressureGradient>;  ///< reads grad P / rho_f
  static constexpr bool returns_to_fluid = false;  ///< acts on grains only (the fluid already carries this stress)
  /// Adds -rho_f V_p (grad P / rho_f) to the explicit force.
  void contribute(const FluidSample& f, const GrainSample& g, GrainForcing& out) const {
    out.explicit_force -= f.density * g.volume() * f.pressure_gradient;
  }
};
static_assert(FluidForce<PressureGradient>);

}  // namespace lesdem::coupling::force
