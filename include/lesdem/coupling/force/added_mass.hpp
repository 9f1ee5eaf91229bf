// SPDX-License-Identifier: MIT
// Added mass, F = C_m rho_f V_p (Du_f/Dt - dv/dt), C_m = 0.5 for a sphere. The dv/dt part
// moves to the left side (effective mass m + C_m rho_f V_p, implicit); the Du_f/Dt part is
// explicit. A disturbance force: its reaction goes back to the fluid. `grain_acceleration =
// false` keeps only the fluid-acceleration part, C_m rho_f V_p Du_f/Dt, as CFDEMcoupling's
// virtualMassForce does with a plain LIGGGHTS integrator (no added inertia).
#pragma once
#include "lesdem/core/error.hpp"
#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling::force {

/// Added mass C_m rho_f V_p (Du_f/Dt - dv/dt): implicit in dv/dt, explicit in Du_f/Dt.
struct AddedMass {
  using category = fluid_force_tag;
  using needs = fields<field::MaterialDerivative>;  ///< reads Du_f/Dt
  static constexpr bool returns_to_fluid = true;  ///< a disturbance force: the reaction goes to the fluid
  double coefficient = 0.5;  ///< C_m, accepted [0, 2]
  /// Include -C_m rho_f V_p dv/dt (as added inertia, implicit); false: the fluid-acceleration
  /// part only (CFDEMcoupling's virtualMassForce).
  bool grain_acceleration = true;
  /// A copy after checking coefficient in [0, 2] (throws lesdem::Error).
  AddedMass validated() const {
    require_in_range("force::AddedMass.coefficient", coefficient, 0.0, 2.0);
    return *this;
  }
  /// Adds C_m rho_f V_p to the added mass (grain_acceleration) and C_m rho_f V_p Du_f/Dt to the explicit and
  /// returned forces.
  void contribute(const FluidSample& f, const GrainSample& g, GrainForcing& out) const {
    const double ma = coefficient * f.density * g.volume();
    if (grain_acceleration) out.added_mass += ma;
    out.explicit_force += ma * f.material_derivative;
    out.returned_force += ma * f.material_derivative;
  }
};
static_assert(FluidForce<AddedMass>);

}  // namespace lesdem::coupling::force
