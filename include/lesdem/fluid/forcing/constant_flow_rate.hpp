// SPDX-License-Identifier: MIT
// Constant flow rate: after every projection the streamwise velocity is shifted uniformly
// (divergence-free, wall-compatible; with the volume-averaged equations just before it,
// where a uniform shift would not keep div(eps u)) so that the bulk velocity equals the
// target to round-off, as the experiments' pumps do; the shift per unit time is the driving force.
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/forcing/flow_forcing.hpp"

namespace lesdem::fluid::forcing {

/// Holds the bulk velocity U_b = (1 / (Lx Ly Lz)) int u dV.
struct ConstantFlowRate {
  using category = flow_forcing_tag;
  static constexpr bool holds_flow_rate = true;  ///< the bulk velocity is held
  /// Target bulk velocity in m/s; 0 (default) holds the bulk velocity the flow has when
  /// the first step starts. Finite.
  double bulk_velocity = 0.0;
  /// Throws lesdem::Error unless bulk_velocity is finite.
  void validate() const {
    if (!std::isfinite(bulk_velocity)) throw Error("ConstantFlowRate.bulk_velocity", "non-finite", "a finite velocity, m/s");
  }
};
static_assert(FlowForcing<ConstantFlowRate>);

}  // namespace lesdem::fluid::forcing
