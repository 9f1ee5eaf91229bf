// SPDX-License-Identifier: MIT
// rolling::None: no rolling resistance (the default; compiled out of the contact kernel).
#pragma once
#include "lesdem/dem/rolling/rolling_resistance.hpp"

namespace lesdem::dem::rolling {
/// No rolling resistance (the default).
struct None {
  using category = rolling_resistance_tag;
  static constexpr bool enabled = false;  ///< compiled out of the contact kernel
  None validated() const { return *this; }  ///< nothing to check
  Vec3 torque(const ContactPoint&, double, const Vec3&, const ReducedInertia&) const { return Vec3::Zero(); }  ///< zero, N m
};
static_assert(RollingResistance<None>);
}  // namespace lesdem::dem::rolling
