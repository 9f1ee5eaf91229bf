// SPDX-License-Identifier: MIT
// No subgrid model (DNS or under-resolved DNS): the solver keeps no nu_t field and does no
// SGS work at all (if constexpr on has_viscosity, [[no_unique_address]] storage).
#pragma once
#include "lesdem/fluid/sgs/subgrid_model.hpp"

namespace lesdem::fluid::sgs {

/// The null SGS model: nu_t = 0, never evaluated.
struct None {
  using category = subgrid_model_tag;
  static constexpr bool has_viscosity = false;  ///< no nu_t field, no work
  static constexpr bool needs_u_tau = false;    ///< u_tau not needed
  double nu_t(const VelocityGradient&, const SgsCell&) const { return 0.0; }  ///< 0, m^2/s
  void validate() const {}  ///< nothing to check
};
static_assert(SubgridModel<None>);
static_assert(std::is_empty_v<None>);

}  // namespace lesdem::fluid::sgs
