// SPDX-License-Identifier: MIT
// rolling::ConstantTorque: directional constant rolling resistance (LIGGGHTS `rolling_friction
// cdt`): T_i = -mu_r R* |F_n| w_r / |w_r|, with w_r the rolling part (normal spin removed) of
// w_i - w_j. The magnitude is capped at the torque that would stop w_r in one step, so the
// torque never reverses the rotation it resists (no chatter at rest).
#pragma once
#include <algorithm>
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/core/simd.hpp"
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
  /// wall when it is set, else coefficient), cap = I* |w_r| / dt.
  /// \param cp the contact (normal, effective radius R*, time step)
  /// \param fn normal force magnitude, N
  /// \param omega_rel w_i - w_j (w_i for a wall), rad/s
  /// \param inertia the reduced moment of inertia I* of the contact
  LESDEM_ALWAYS_INLINE Vec3 torque(const ContactPoint& cp, double fn, const Vec3& omega_rel, const ReducedInertia& inertia) const {
    // t / |w_r| = min(T_max / w, I* / dt) = min(T_max dt den, w num) / (w dt den): one
    // division, and no branch (the contact loop stays vectorised); w = 0 gives w_r = 0.
    const Vec3 wr = omega_rel - omega_rel.dot(cp.normal) * cp.normal;
    const double w = std::sqrt(wr.squaredNorm());
    const double ws = w > 0.0 ? w : 1.0;
    const double t_max = grain_or_wall(cp, coefficient, wall_coefficient) * cp.r_eff * std::abs(fn);
    const double dt_den = cp.dt * inertia.den;
    const double t_over_w = std::min(t_max * dt_den, ws * inertia.num) / (ws * dt_den);
    return -t_over_w * wr;
  }
};
static_assert(RollingResistance<ConstantTorque>);
}  // namespace lesdem::dem::rolling
