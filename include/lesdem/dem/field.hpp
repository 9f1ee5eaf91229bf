// SPDX-License-Identifier: MIT
// Field tags of the grain store (STYLE.md §9): each tag names one per-grain quantity and
// says its kind (3-vector or scalar of some type). Particles<Fields...> holds one
// contiguous column per tag; kernels ask for columns by tag, never by position.
#pragma once
#include <concepts>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace lesdem::dem::field {

/// Kind of a field: a 3-vector of doubles per grain.
struct Vector3 {
  using value_type = double;            ///< element type
  static constexpr int components = 3;  ///< values per grain
};
/// Kind of a field: one value of type T per grain.
template <class T>
struct Scalar {
  using value_type = T;                 ///< element type
  static constexpr int components = 1;  ///< values per grain
};

struct Position : Vector3 { static constexpr std::string_view label = "position"; /**< record name in checkpoints */ };        ///< m
struct Velocity : Vector3 { static constexpr std::string_view label = "velocity"; /**< record name in checkpoints */ };        ///< m/s
struct Force : Vector3 { static constexpr std::string_view label = "force"; /**< record name in checkpoints */ };              ///< N
struct Omega : Vector3 { static constexpr std::string_view label = "angular_velocity"; /**< record name in checkpoints */ };   ///< rad/s
struct Torque : Vector3 { static constexpr std::string_view label = "torque"; /**< record name in checkpoints */ };            ///< N m
struct Radius : Scalar<double> { static constexpr std::string_view label = "radius"; /**< record name in checkpoints */ };     ///< m
struct Mass : Scalar<double> { static constexpr std::string_view label = "mass"; /**< record name in checkpoints */ };         ///< kg
struct Inertia : Scalar<double> { static constexpr std::string_view label = "inertia"; /**< record name in checkpoints */ };   ///< kg m^2 (2/5 m R^2)
/// Material index (reserved for per-material tables; the shipped laws use one grain material).
struct Material : Scalar<std::uint16_t> { static constexpr std::string_view label = "material"; /**< record name in checkpoints */ };
/// Stable global id: set once when a grain is added, never reused, survives re-sorting and removal.
struct GlobalId : Scalar<std::uint64_t> { static constexpr std::string_view label = "global_id"; /**< record name in checkpoints */ };

/// A field tag is a type with a value_type, a component count (1 or 3) and a label.
template <class F>
concept FieldTag = requires {
  typename F::value_type;
  { F::components } -> std::convertible_to<int>;
  { F::label } -> std::convertible_to<std::string_view>;
} && (F::components == 1 || F::components == 3);

/// A compile-time list of field tags, with membership queries.
template <class... Fs>
struct list {
  /// True when F is listed.
  template <class F>
  static constexpr bool contains = (std::is_same_v<F, Fs> || ...);
  static constexpr std::size_t size = sizeof...(Fs);  ///< number of tags
};

}  // namespace lesdem::dem::field
