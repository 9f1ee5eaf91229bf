// SPDX-License-Identifier: MIT
// The volume-averaged equations of Anderson & Jackson (1967), "model A" (the pressure
// split of Zhou et al. 2010 in which the fluid carries eps grad p and each grain V_p grad p;
// CFDEM's default): the fluid fills the fraction eps of each cell,
//   d eps / dt + div(eps u) = 0,
//   d(eps u)/dt + div(eps u u) = -eps grad p / rho + div(eps 2 nu_eff S) + eps f_drive + s / rho,
// u the interstitial velocity, s the grains' reaction per unit volume. With continuity:
//   du/dt = -(u . grad) u - grad p / rho + div(eps 2 nu_eff S) / eps + f_drive + s / (eps rho).
// The solver integrates its incompressible form plus u div(u) (so that the advection is
// (u . grad) u where div u != 0, in and around a bed), the source divided by eps, and
// projects onto div(eps u) = -d eps / dt with a variable-coefficient Poisson equation
// div(eps grad phi) = ..., solved by conjugate gradients preconditioned with the direct
// FFT-tridiagonal solver of the constant-coefficient Laplacian: the iterations grow with
// eps_max / eps_min (<= 1 / min_void_fraction), not with the grid.
// Left out (docs/physics.md): the viscous term is div(2 nu_eff S), without the part
// grad(eps) . 2 nu_eff S / eps of div(eps 2 nu_eff S) / eps (small against the drag in a
// bed); d eps / dt is the change over the previous interval (one interval late).
#pragma once
#include <cmath>

#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/equations/equations.hpp"

namespace lesdem::fluid::equations {

/// Volume-averaged equations (model A); eps comes from the coupler every interval.
struct VolumeAveraged {
  using category = equations_tag;
  static constexpr bool volume_averaged = true;  ///< eps enters continuity and momentum
  /// Stop the pressure iterations when the residual's volume-weighted 2-norm is below
  /// tolerance times the right-hand side's. In (0, 1e-2].
  double tolerance = 1e-10;
  /// Iterations allowed per projection before lesdem::Error, in [1, 1e6] (each one is a
  /// pressure solve: a larger bound would only hide a projection that cannot converge).
  int max_iterations = 100;
  /// Throws lesdem::Error naming a parameter outside its range.
  void validate() const {
    require_in_range("VolumeAveraged.tolerance", tolerance, 0.0, 1e-2, {false, true});
    if (max_iterations < 1 || max_iterations > 1000000)
      throw Error("VolumeAveraged.max_iterations", std::to_string(max_iterations), "[1, 1000000]");
  }
};
static_assert(Equations<VolumeAveraged>);

}  // namespace lesdem::fluid::equations
