// SPDX-License-Identifier: MIT
// The contract of a drag closure: from the local void fraction, slip speed and grain size
// it gives the coefficient K (kg/s) of the drag on one grain, F_D = K (u_f - u_p). Writing
// every closure in this form lets the grain side integrate drag implicitly (rate K / m)
// and keeps the w -> 0 limit finite (each closure writes C_D w, never C_D alone).
#pragma once
#include <numbers>
#include <concepts>
#include <type_traits>

namespace lesdem::coupling {

struct drag_closure_tag {};

/// What a closure sees at one grain (SI units).
struct DragInput {
  double diameter;       ///< grain diameter d, m
  double void_fraction;  ///< fluid volume fraction eps in (0, 1]
  double slip_speed;     ///< |u_f - u_p|, m/s, >= 0
  double fluid_density;  ///< rho_f, kg/m^3
  double viscosity;      ///< dynamic viscosity mu = rho_f nu, Pa s
};

/// A drag closure: opted in by `category`, a trivially copyable value with
/// `coefficient(DragInput) -> double` (K in kg/s, >= 0, finite at zero slip).
template <class D>
concept DragClosure =
    std::same_as<typename D::category, drag_closure_tag> &&  // opted in
    std::is_trivially_copyable_v<D> &&                       // hot-loop value type
    requires(const D d, const DragInput& in) {
      { d.coefficient(in) } -> std::convertible_to<double>;  // K, kg/s
    };

namespace detail {
/// Volume of a sphere of diameter d.
constexpr double sphere_volume(double d) { return std::numbers::pi * d * d * d / 6.0; }
/// Particle Reynolds number rho w d / mu.
constexpr double reynolds(const DragInput& in) {
  return in.fluid_density * in.slip_speed * in.diameter / in.viscosity;
}
}  // namespace detail

}  // namespace lesdem::coupling
