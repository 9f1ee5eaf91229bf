// SPDX-License-Identifier: MIT
// The single-phase incompressible equations, div u = 0 (the paper's eqs. 6-7): grains act
// on the fluid only through the returned forces; the fluid does not see the volume they
// take. The default: no void fraction is stored, no extra work is done.
#pragma once
#include "lesdem/fluid/equations/equations.hpp"

namespace lesdem::fluid::equations {

/// div u = 0; du/dt + div(uu) = -grad p / rho + div(2 nu_eff S) + f_drive + s / rho.
struct Incompressible {
  using category = equations_tag;
  static constexpr bool volume_averaged = false;  ///< eps does not enter
  void validate() const {}                        ///< nothing to check
};
static_assert(Equations<Incompressible>);

}  // namespace lesdem::fluid::equations
