// SPDX-License-Identifier: MIT
// Whether grains rotate. rotation::Free gives grains angular velocity, torque and inertia
// fields and integrates them; rotation::None has none of them (no storage, no loop), e.g.
// for sliding-block tests or frictionless scenes.
#pragma once
#include <concepts>

namespace lesdem::dem {
struct rotation_tag {};
template <class R>
concept RotationPolicy = std::same_as<typename R::category, rotation_tag> &&
                         std::convertible_to<decltype(R::enabled), bool>;
namespace rotation {
/// Grains rotate: angular velocity, torque and inertia are stored and integrated.
struct Free { using category = rotation_tag; static constexpr bool enabled = true; /**< rotation on */ };
/// Grains do not rotate: no rotational storage or loop.
struct None { using category = rotation_tag; static constexpr bool enabled = false; /**< rotation off */ };
static_assert(RotationPolicy<Free> && RotationPolicy<None>);
}  // namespace rotation
}  // namespace lesdem::dem
