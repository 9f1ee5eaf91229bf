// SPDX-License-Identifier: MIT
// WALE (Nicoud & Ducros 1999): nu_t = (C_w Delta)^2 (Sd:Sd)^(3/2) / ((S:S)^(5/2) + (Sd:Sd)^(5/4)),
// Sd_ij = (g_ik g_kj + g_jk g_ki)/2 - delta_ij g_kl g_lk / 3. Zero in pure shear and y^3 at
// walls by construction, so no damping function is needed.
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/sgs/subgrid_model.hpp"

namespace lesdem::fluid::sgs {

/// WALE model.
struct Wale {
  using category = subgrid_model_tag;
  static constexpr bool has_viscosity = true;  ///< stores nu_t
  static constexpr bool needs_u_tau = false;   ///< no wall damping needed
  double cw = 0.325;  ///< WALE constant, in (0, 1]; default 0.325 (OpenFOAM's)

  /// Throws lesdem::Error unless cw in (0, 1].
  void validate() const { require_in_range("Wale.cw", cw, 0.0, 1.0, {false, true}); }
  /// WALE eddy viscosity (cw Delta)^2 (Sd:Sd)^(3/2) / ((S:S)^(5/2) + (Sd:Sd)^(5/4)), m^2/s
  /// (0 where the denominator vanishes).
  double nu_t(const VelocityGradient& g, const SgsCell& c) const {
    double g2[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) g2[i][j] = g[i][0] * g[0][j] + g[i][1] * g[1][j] + g[i][2] * g[2][j];
    const double tr = (g2[0][0] + g2[1][1] + g2[2][2]) / 3.0;
    double sd2 = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double sd = 0.5 * (g2[i][j] + g2[j][i]) - (i == j ? tr : 0.0);
        sd2 += sd * sd;
      }
    const double s2 = strain_squared(g);
    const double den = s2 * s2 * std::sqrt(s2) + sd2 * std::sqrt(std::sqrt(sd2));
    if (!(den > 0.0)) return 0.0;
    const double l = cw * c.delta;
    return l * l * sd2 * std::sqrt(sd2) / den;
  }
};
static_assert(SubgridModel<Wale>);

}  // namespace lesdem::fluid::sgs
