// SPDX-License-Identifier: MIT
// Constant mean pressure gradient: a uniform streamwise body force per unit mass
// f_drive = -dP/dx / rho, e.g. u_tau^2 / delta for a target Re_tau.
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/forcing/flow_forcing.hpp"

namespace lesdem::fluid::forcing {

/// Uniform driving acceleration.
struct ConstantPressureGradient {
  using category = flow_forcing_tag;
  static constexpr bool holds_flow_rate = false;  ///< the driving force is held, not the flow rate
  double acceleration = 0.0;  ///< f_drive in m/s^2 (finite); default 0
  /// Throws lesdem::Error unless acceleration is finite.
  void validate() const {
    if (!std::isfinite(acceleration))
      throw Error("ConstantPressureGradient.acceleration", "non-finite", "a finite acceleration, m/s^2");
  }
};
static_assert(FlowForcing<ConstantPressureGradient>);

}  // namespace lesdem::fluid::forcing
