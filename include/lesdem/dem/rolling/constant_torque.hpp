// SPDX-License-Identifier: MIT
// rolling::ConstantTorque: directional constant rolling resistance (LIGGGHTS `rolling_friction
// cdt`): T_i = -mu_r R* |F_n| w_r / |w_r|, with w_r the rolling part (normal spin removed) of
// w_i - w_j. The magnitude is capped at the torque that would stop w_r in one step, so the
// torque never reverses the rotation it resists (no chatter at rest).
#pragma once
#include <algorithm>
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/rolling/rolling_resistance.hpp"

namespace lesdem::dem::rolling {
/// Constant directional rolling resistance (LIGGGHTS `rolling_friction cdt`), capped so it
/// never reverses the rolling it resists.
struct ConstantTorque {
  using category = rolling_resistance_tag;
  static constexpr bool enabled = true;  ///< evaluated in the contact kernel
  double coefficient = 0.1;        ///< mu_r (dimensionless), >= 0 (grain-grain, and grain-wall unless wall_coefficient >= 0)
  double wall_coefficient = -1.0;  ///< grain-wall mu_r, >= 0; < 0 (default) = coefficient

  /// A copy after checking coefficient >= 0 and wall_coefficient >= 0 or < 0 (not NaN)
  /// (throws lesdem::Error).
  ConstantTorque validated() const {
    require_non_negative("dem.rolling.coefficient", coefficient);
    require_unset_or_non_negative("dem.rolling.wall_coefficient", wall_coefficient);  // < 0: same as coefficient
    return *this;
  }
  /// Torque on grain i, N m: -min(mu_r R* |F_n|, cap) w_r / |w_r| (mu_r: wall_coefficient on a
  /// wall when it is set, else coefficient).
  /// \param cp the contact (normal, effective radius R*, time step)
  /// \param fn normal force magnitude, N
  /// \param omega_rel w_i - w_j (w_i for a wall), rad/s
  /// \param inv_inertia_sum 1/I_i + 1/I_j (1/I_i for a wall), 1/(kg m^2)
  Vec3 torque(const ContactPoint& cp, double fn, const Vec3& omega_rel, double inv_inertia_sum) const {
    const Vec3 wr = omega_rel - omega_rel.dot(cp.normal) * cp.normal;
    const double w = wr.norm();
    if (w == 0.0) return Vec3::Zero();
    const double cap = w / (cp.dt * inv_inertia_sum);
    const double t = std::min(grain_or_wall(cp, coefficient, wall_coefficient) * cp.r_eff * std::abs(fn), cap);
    return (-t / w) * wr;
  }
};
static_assert(RollingResistance<ConstantTorque>);
}  // namespace lesdem::dem::rolling
