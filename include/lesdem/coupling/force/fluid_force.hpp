// SPDX-License-Identifier: MIT
// The contract of a fluid force on a grain (concept FluidForce). A force reads the fluid
// sampled at the grain (only the fields it declares in `needs`), adds its share to the
// grain's forcing (explicit force, implicit drag coefficient, added mass), and says
// whether its reaction goes back to the fluid (disturbance forces: drag, added mass,
// lift) or not (undisturbed-flow forces: pressure gradient incl. buoyancy, viscous stress;
// DESIGN.md §3).
#pragma once
#include <concepts>
#include <numbers>
#include <type_traits>

#include "lesdem/core/vec3.hpp"

namespace lesdem::coupling {

struct fluid_force_tag {};

/// Fluid fields a force may need at the grain (tags; the coupling computes the union).
namespace field {
struct Velocity {};            ///< u_f
struct VoidFraction {};        ///< eps
struct PressureGradient {};    ///< grad P / rho_f, full pressure (dynamic + driving + hydrostatic), m/s^2
struct ViscousStress {};       ///< nu lap(u), m/s^2
struct MaterialDerivative {};  ///< Du/Dt, m/s^2
struct Vorticity {};           ///< curl u, 1/s
}  // namespace field

/// A compile-time set of field tags.
template <class... F>
struct fields {
  /// True when tag T is in the set.
  template <class T>
  static constexpr bool contains = (std::is_same_v<T, F> || ...);
};

/// The fluid at one grain (only the fields some force needs are filled).
struct FluidSample {
  Vec3 velocity = Vec3::Zero();             ///< u_f, m/s
  double void_fraction = 1.0;               ///< eps in (0, 1]; 1 when no force needs it
  Vec3 pressure_gradient = Vec3::Zero();    ///< grad P / rho_f, m/s^2
  Vec3 viscous_stress = Vec3::Zero();       ///< nu lap u, m/s^2
  Vec3 material_derivative = Vec3::Zero();  ///< Du/Dt, m/s^2
  Vec3 vorticity = Vec3::Zero();            ///< 1/s
  double density = 1000.0;                  ///< rho_f, kg/m^3
  double viscosity = 1e-6;                  ///< nu, m^2/s
};

/// The grain as the fluid forces see it.
struct GrainSample {
  Vec3 velocity;    ///< v, m/s
  double diameter;  ///< m
  double mass;      ///< kg
  /// V_p = pi d^3 / 6, m^3.
  double volume() const { return std::numbers::pi * diameter * diameter * diameter / 6.0; }
};

/// What the forces add up to on one grain over a coupling interval.
struct GrainForcing {
  Vec3 explicit_force = Vec3::Zero();   ///< N, constant over the interval
  Vec3 returned_force = Vec3::Zero();   ///< N, the explicit part whose reaction goes to the fluid
  double drag_coefficient = 0.0;        ///< K, kg/s: F_D = K (u_f - v), implicit
  double added_mass = 0.0;              ///< C_m rho_f V_p, kg (implicit part of added mass)
};

/// A fluid force: opted in, trivially copyable, declares `needs` (a fields<...>) and
/// `returns_to_fluid`, and adds its share with contribute(fluid, grain, forcing).
template <class F>
concept FluidForce =
    std::same_as<typename F::category, fluid_force_tag> &&    // opted in
    std::is_trivially_copyable_v<F> &&                        // hot-loop value type
    std::convertible_to<decltype(F::returns_to_fluid), bool> &&  // disturbance force?
    requires(const F f, const FluidSample& s, const GrainSample& g, GrainForcing& out) {
      typename F::needs;                                      // fields<...> it reads
      f.contribute(s, g, out);
    };

}  // namespace lesdem::coupling
