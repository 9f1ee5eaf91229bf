// SPDX-License-Identifier: MIT
// Smagorinsky (1963) eddy viscosity with van Driest (1956) wall damping:
// nu_t = (C_s Delta f)^2 |S|, |S| = sqrt(2 S_ij S_ij), f = 1 - exp(-y+ / A+), y+ = y u_tau / nu.
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/sgs/subgrid_model.hpp"

namespace lesdem::fluid::sgs {

/// Smagorinsky model with optional van Driest damping.
struct Smagorinsky {
  using category = subgrid_model_tag;
  static constexpr bool has_viscosity = true;  ///< stores nu_t
  static constexpr bool needs_u_tau = true;    ///< van Driest damping uses y+ = y u_tau / nu
  double cs = 0.17;         ///< Smagorinsky constant, in (0, 1]; default 0.17
  double a_plus = 26.0;     ///< van Driest constant A+, > 0; default 26
  bool van_driest = true;   ///< apply wall damping f = 1 - exp(-y+/A+)

  /// Throws lesdem::Error unless cs in (0, 1] and a_plus > 0.
  void validate() const {
    require_in_range("Smagorinsky.cs", cs, 0.0, 1.0, {false, true});
    require_positive("Smagorinsky.a_plus", a_plus);
  }
  /// nu_t = (cs Delta f)^2 |S|, |S| = sqrt(2 S_ij S_ij), f = 1 - exp(-y+/A+) (1 without
  /// van Driest), m^2/s.
  double nu_t(const VelocityGradient& g, const SgsCell& c) const {
    const double s = std::sqrt(2.0 * strain_squared(g));
    double f = 1.0;
    if (van_driest) f = 1.0 - std::exp(-c.wall_distance * c.u_tau / (c.nu * a_plus));
    const double l = cs * c.delta * f;
    return l * l * s;
  }
};
static_assert(SubgridModel<Smagorinsky>);

}  // namespace lesdem::fluid::sgs
