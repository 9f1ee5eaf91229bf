// SPDX-License-Identifier: MIT
// The contract of a rolling-resistance model (concept RollingResistance): a torque on grain
// i from the contact, the normal force, the relative angular velocity and the pair's reduced
// moment of inertia. `enabled = false` (rolling::None) removes the call from the contact
// kernel at compile time.
#pragma once
#include <concepts>
#include <type_traits>

#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"

namespace lesdem::dem {

struct rolling_resistance_tag {};

/// The reduced moment of inertia of a contact, I* = num / den: I_i I_j / (I_i + I_j) for a
/// pair, I_i / 1 for a wall. Kept as a fraction so that a policy that needs I* (to cap its
/// torque at what stops the rolling in one step) divides once per contact, not three times.
struct ReducedInertia {
  double num = 0.0;  ///< I_i I_j (I_i for a wall), (kg m^2)^2 (kg m^2 for a wall)
  double den = 1.0;  ///< I_i + I_j (1 for a wall), kg m^2 (dimensionless for a wall)
};

template <class R>
concept RollingResistance =
    std::same_as<typename R::category, rolling_resistance_tag> &&  // nominal opt-in
    std::is_trivially_copyable_v<R> &&                             // hot-loop value type
    std::convertible_to<decltype(R::enabled), bool> &&             // false: costs nothing
    requires(const R r, const ContactPoint& cp, double fn, const Vec3& w, const ReducedInertia& I) {
      { r.torque(cp, fn, w, I) } -> std::same_as<Vec3>;            // torque on i, N m
      { r.validated() } -> std::same_as<R>;                        // throws lesdem::Error
    };

}  // namespace lesdem::dem
