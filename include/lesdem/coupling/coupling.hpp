// SPDX-License-Identifier: MIT
// The coupling policies a scene names: OneWay<VoidFraction, Forces> (the fluid drives the
// grains, no feedback) and TwoWay<VoidFraction, Forces> (disturbance forces go back to the
// fluid). They hold parameters only; CoupledStepper builds their engine (coupler.hpp).
#pragma once
#include <type_traits>

#include "lesdem/coupling/forces.hpp"
#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling {

struct coupling_tag {};

/// Where a grain's fluid velocity (the drag's and the lift's) is read.
enum class DragVelocity {
  /// Interpolated at the grain's centre (trilinear on the staggered faces; the default).
  interpolated,
  /// The cell-centre velocities of the grain's void-fraction cells, averaged with its
  /// weights: the transpose of how its reaction is spread, so a grain never drags against
  /// water its cells do not hold. With Centre it is the velocity of the cell holding the
  /// centre, as CFDEMcoupling with interpolation off.
  cells,
};

/// What fluid velocity a grain's implicit drag relaxes towards during a coupling interval.
enum class DragResponse {
  /// The grain drags against its own fluid parcel (rho_f V_p sum_c w eps / (1 - eps)),
  /// whose velocity loses the impulse the grain receives within the interval (the default:
  /// a dense bed relaxes to the mixture velocity at any interval length).
  parcel,
  /// The fluid velocity is held for the whole interval and the grain relaxes towards it,
  /// as CFDEMcoupling's implicit DEM-side drag (implForceDEM) does; the fluid receives the
  /// impulse at the interval's end. Agrees with `parcel` as the interval goes to zero;
  /// with long intervals in a dense bed the returned impulse can exceed the parcel's
  /// momentum (the fluid side is explicit here, implicit in CFDEM).
  held,
};

namespace detail {
template <class T>
struct is_forces : std::false_type {};
template <class... F>
struct is_forces<Forces<F...>> : std::true_type {};
}  // namespace detail

/// Parameters shared by both couplings.
template <class VoidFraction, class ForceList, bool Feedback>
struct CouplingPolicy {
  static_assert(VoidFractionMethod<VoidFraction>,
                "lesdem::coupling::OneWay/TwoWay<VoidFraction, Forces>: VoidFraction must model VoidFractionMethod "
                "(voidfraction::Centre, Divided, Kernel)");
  static_assert(detail::is_forces<ForceList>::value,
                "lesdem::coupling::OneWay/TwoWay<VoidFraction, Forces>: the second slot must be a coupling::Forces<...>");
  using category = coupling_tag;
  using void_fraction_type = VoidFraction;  ///< the void-fraction method
  using forces_type = ForceList;            ///< the coupling::Forces<...> list
  /// Disturbance forces return to the fluid.
  static constexpr bool two_way = Feedback;

  VoidFraction void_fraction{};  ///< spreading method and its parameters
  ForceList forces{};            ///< the forces and their parameters
  double min_void_fraction = 0.3;  ///< clamp of eps, accepted (0, 1)
  DragResponse drag_response = DragResponse::parcel;  ///< see DragResponse
  DragVelocity drag_velocity = DragVelocity::interpolated;  ///< see DragVelocity
};

/// The fluid drives the grains; nothing goes back.
template <class VoidFraction, class ForceList>
struct OneWay : CouplingPolicy<VoidFraction, ForceList, false> {
  /// The same coupling with fluid force X added to its list.
  template <class X>
  using with_force = OneWay<VoidFraction, typename ForceList::template with<X>>;
};

/// Two-way: the drag, added-mass and lift reactions go back to the fluid, spread by the
/// void-fraction method; momentum of fluid + grains is conserved to round-off.
template <class VoidFraction, class ForceList>
struct TwoWay : CouplingPolicy<VoidFraction, ForceList, true> {
  /// The same coupling with fluid force X added to its list.
  template <class X>
  using with_force = TwoWay<VoidFraction, typename ForceList::template with<X>>;
};

}  // namespace lesdem::coupling
