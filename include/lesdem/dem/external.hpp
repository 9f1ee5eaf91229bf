// SPDX-License-Identifier: MIT
// The hook through which the outside world (the fluid) acts on grains during a DEM step
// (concept ExternalForcing). Every part is opted in by a static flag and compiled out when
// off, so NoExternal costs nothing. Calls happen inside parallel loops, one i per thread, and
// each call may read or write grain i's own state only: a step handles grain by grain
// (force(i) then the kick's calls for i, or the kick then the drift of i) in one pass.
#pragma once
#include <concepts>
#include <cstddef>

#include "lesdem/core/vec3.hpp"

namespace lesdem::dem {

/// Contract (indices are the current storage indices of System::particles()):
/// - has_force:      Vec3 force(i)             explicit force on grain i, N (added to contacts)
/// - has_drag:       double drag_rate(i) k_i >= 0, 1/s, and Vec3 drag_velocity(i) u_i, m/s: the
///                   grain feels m_eff k (u - v), integrated implicitly in each half kick,
///                   v' = (v + h (F/m_eff + k u)) / (1 + h k), h = dt/2; and
///                   void add_drag_impulse(i, Vec3 J) receives J = m_eff h k (u - v'), N s.
/// - has_added_mass: double effective_mass(i), kg, replaces m in the translational kicks
///                   (gravity stays m g; all forces are divided by m_eff).
template <class E>
concept ExternalForcing =
    std::convertible_to<decltype(E::has_force), bool> && std::convertible_to<decltype(E::has_drag), bool> &&
    std::convertible_to<decltype(E::has_added_mass), bool> &&
    (!E::has_force || requires(E& e, std::size_t i) { { e.force(i) } -> std::convertible_to<Vec3>; }) &&
    (!E::has_drag || requires(E& e, std::size_t i, const Vec3& j) {
      { e.drag_rate(i) } -> std::convertible_to<double>;
      { e.drag_velocity(i) } -> std::convertible_to<Vec3>;
      e.add_drag_impulse(i, j);
    }) &&
    (!E::has_added_mass || requires(E& e, std::size_t i) { { e.effective_mass(i) } -> std::convertible_to<double>; });

/// No external forcing: a pure DEM step.
struct NoExternal {
  /// All parts off.
  ///@{
  static constexpr bool has_force = false, has_drag = false, has_added_mass = false;
  ///@}
};
static_assert(ExternalForcing<NoExternal>);

}  // namespace lesdem::dem
