// SPDX-License-Identifier: MIT
// Forces<...>: the unordered, duplicate-checked list of fluid forces of a scene. It folds
// their contributions, and its `needs<Field>` is the union of what they read, which is all
// the coupling samples or computes: a field no force needs costs nothing.
#pragma once
#include <concepts>
#include <tuple>
#include <type_traits>

#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/fluid_force.hpp"

namespace lesdem::coupling {

namespace detail {
template <class T>
struct is_drag : std::false_type {};
template <class C>
struct is_drag<force::Drag<C>> : std::true_type {};

template <class T, class... Ts>
constexpr int count_same = (0 + ... + (std::is_same_v<T, Ts> ? 1 : 0));

/// Named in the compile error when an entry is not a force.
template <class T>
struct not_a_fluid_force;
template <class T>
constexpr bool check_force() {
  if constexpr (FluidForce<T>) return true;
  else return sizeof(not_a_fluid_force<T>) == 0;
}
}  // namespace detail

/// \tparam F... fluid forces (models of FluidForce), in any order, each at most once,
///         at most one Drag<...>.
template <class... F>
class Forces {
  static_assert((detail::check_force<F>() && ...),
                "lesdem::coupling::Forces<...>: every entry must model FluidForce (see coupling/force/fluid_force.hpp)");
  static_assert(((detail::count_same<F, F...> == 1) && ...),
                "lesdem::coupling::Forces<...>: a force is listed more than once");
  static_assert((0 + ... + (detail::is_drag<F>::value ? 1 : 0)) <= 1,
                "lesdem::coupling::Forces<...>: more than one Drag<...> given");

 public:
  /// True when some force reads field tag T.
  template <class T>
  static constexpr bool needs = (F::needs::template contains<T> || ...);
  static constexpr bool has_drag = (detail::is_drag<F>::value || ...);  ///< a Drag<...> is listed
  /// True when some force returns momentum to the fluid (two-way coupling has work to do).
  static constexpr bool any_returns = (F::returns_to_fluid || ...);
  /// True when force T is listed.
  template <class T>
  static constexpr bool has = (std::is_same_v<T, F> || ...);
  static constexpr std::size_t size = sizeof...(F);  ///< number of forces
  /// The same list with force X appended (X must not be listed already).
  template <class X>
  using with = Forces<F..., X>;

  Forces() = default;
  /// The forces with these parameters.
  explicit Forces(F... f) : items_(f...) {}

  /// The force of type T (its parameters).
  template <class T>
  T& get() { return std::get<T>(items_); }
  /// The force of type T (its parameters).
  template <class T>
  const T& get() const { return std::get<T>(items_); }

  /// A copy with every force's parameters validated (forces with a validated() member;
  /// throws lesdem::Error naming the bad parameter).
  Forces validated() const {
    Forces f = *this;
    std::apply([](auto&... x) { ((x = validate_one(x)), ...); }, f.items_);
    return f;
  }

  /// Sum of every force's contribution on one grain.
  GrainForcing evaluate(const FluidSample& s, const GrainSample& g) const {
    GrainForcing out;
    std::apply([&](const auto&... f) { (f.contribute(s, g, out), ...); }, items_);
    return out;
  }

 private:
  template <class T>
  static T validate_one(const T& x) {
    if constexpr (requires { { x.validated() } -> std::same_as<T>; }) return x.validated();
    else return x;
  }
  std::tuple<F...> items_;
};

}  // namespace lesdem::coupling
