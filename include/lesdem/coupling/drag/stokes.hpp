// SPDX-License-Identifier: MIT
// Stokes drag of a single sphere at vanishing Reynolds number: F_D = 3 pi mu d (u_f - u_p).
#pragma once
#include <numbers>

#include "lesdem/coupling/drag/drag_closure.hpp"

namespace lesdem::coupling::drag {

/// Stokes drag of a single sphere, K = 3 pi mu d (no slip or void-fraction dependence).
struct Stokes {
  using category = drag_closure_tag;
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    return 3.0 * std::numbers::pi * in.viscosity * in.diameter;
  }
};
static_assert(DragClosure<Stokes>);

}  // namespace lesdem::coupling::drag
