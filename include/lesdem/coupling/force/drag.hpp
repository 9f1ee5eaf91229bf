// SPDX-License-Identifier: MIT
// Drag force F_D = K (u_f - v) with K from a DragClosure; integrated implicitly on the
// grain side (so a response time far below the step stays stable) and returned to the
// fluid as the exact impulse the grain received.
#pragma once
#include <concepts>

#include "lesdem/coupling/drag/drag_closure.hpp"
#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling::force {

namespace detail {
template <class T>
struct not_a_drag_closure;
}

/// Drag F_D = K (u_f - v), K from the closure; implicit on the grain side.
/// \tparam Closure a DragClosure (drag::Gidaspow, drag::DiFelice, drag::WenYu, ...)
template <class Closure>
struct Drag {
  static_assert(DragClosure<Closure>,
                "lesdem::coupling::force::Drag<Closure>: Closure must model DragClosure (see coupling/drag/drag_closure.hpp)");
  using category = fluid_force_tag;
  using needs = fields<field::Velocity, field::VoidFraction>;  ///< reads u_f and eps
  using closure_type = Closure;  ///< the drag closure
  static constexpr bool returns_to_fluid = true;  ///< the impulse the grain received goes back to the fluid
  Closure closure{};  ///< closure and its parameters
  /// A copy with the closure's parameters validated (closures with a validated() member;
  /// throws lesdem::Error naming the bad parameter).
  Drag validated() const {
    Drag d = *this;
    if constexpr (requires { { closure.validated() } -> std::same_as<Closure>; }) d.closure = closure.validated();
    return d;
  }
  /// Adds K(d, eps, |u_f - v|, rho_f, mu) to the implicit drag coefficient.
  void contribute(const FluidSample& f, const GrainSample& g, GrainForcing& out) const {
    const double slip = (f.velocity - g.velocity).norm();
    out.drag_coefficient += closure.coefficient({g.diameter, f.void_fraction, slip, f.density, f.density * f.viscosity});
  }
};

}  // namespace lesdem::coupling::force
