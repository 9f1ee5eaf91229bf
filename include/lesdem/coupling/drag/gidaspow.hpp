// SPDX-License-Identifier: MIT
// Gidaspow (1994) drag, the reference paper's closure: Ergun for eps < 0.8, Wen & Yu for
// eps >= 0.8 (discontinuous at 0.8, as published and as CFDEM/OpenFOAM implement it).
// Forms in PHYSICS.md; F_D = beta V_p / (1 - eps) (u_f - u_p).
#pragma once
#include "lesdem/core/error.hpp"
#include "lesdem/coupling/drag/drag_closure.hpp"
#include "lesdem/coupling/drag/ergun.hpp"
#include "lesdem/coupling/drag/wen_yu.hpp"

namespace lesdem::coupling::drag {

/// Gidaspow (1994) drag: Ergun below switch_void_fraction, Wen & Yu at and above.
struct Gidaspow {
  using category = drag_closure_tag;
  /// Ergun below, Wen-Yu at and above; in [0, 1] (0: Wen-Yu everywhere). Default 0.8.
  double switch_void_fraction = 0.8;
  /// A copy after checking switch_void_fraction in [0, 1] (throws lesdem::Error).
  Gidaspow validated() const {
    require_in_range("drag::Gidaspow.switch_void_fraction", switch_void_fraction, 0.0, 1.0);
    return *this;
  }
  /// K in kg/s (F_D = K (u_f - v)), finite at zero slip.
  double coefficient(const DragInput& in) const {
    return in.void_fraction < switch_void_fraction ? Ergun{}.coefficient(in) : WenYu{}.coefficient(in);
  }
};
static_assert(DragClosure<Gidaspow>);

}  // namespace lesdem::coupling::drag
