// SPDX-License-Identifier: MIT
// The contract of a fluid-equations policy: which set of mass and momentum equations the
// channel solver integrates (with or without the fluid volume fraction eps).
#pragma once
#include <concepts>
#include <type_traits>

namespace lesdem::fluid::equations {

/// Nominal opt-in tag of the Equations role.
struct equations_tag {};

/// A set of fluid equations.
template <class E>
concept Equations =
    std::same_as<typename E::category, equations_tag> &&  // opted in
    std::is_trivially_copyable_v<E> &&
    requires(const E e) {
      { E::volume_averaged } -> std::convertible_to<bool>;  // eps enters the equations
      { e.validate() };                                      // throws lesdem::Error
    };

}  // namespace lesdem::fluid::equations
