// SPDX-License-Identifier: MIT
// Low-storage three-stage Runge-Kutta (Wray 1990), the scheme of the best channel codes:
// u^{s+1} = u^s + dt (gamma_s H^s + zeta_s H^{s-1}) - alpha_s dt grad p, alpha = gamma + zeta,
// with a pressure projection after every substage. The wall-normal diffusion treatment
// is a policy slot (explicit by default).
#pragma once
#include <array>
#include <concepts>

namespace lesdem::fluid::time {

/// Nominal tag of the TimeScheme role.
struct time_scheme_tag {};
/// Nominal tag of the wall-normal diffusion treatment role.
struct diffusion_treatment_tag {};

/// All viscous terms explicit (RK3); viscous time-step limit applies to all directions.
struct ExplicitDiffusion {
  using category = diffusion_treatment_tag;
  static constexpr bool implicit_wall_normal = false;  ///< all diffusion explicit
};

/// Wall-normal viscous term d/dy(nu_eff d u_i/dy) implicit (Crank-Nicolson per substage,
/// one tridiagonal solve per grid line), the rest explicit: removes the viscous time-step
/// limit of the thin wall cells, so dt follows the CFL number alone.
struct CrankNicolsonWallNormal {
  using category = diffusion_treatment_tag;
  static constexpr bool implicit_wall_normal = true;  ///< d/dy diffusion implicit
};

/// A diffusion treatment.
template <class D>
concept DiffusionTreatment = std::same_as<typename D::category, diffusion_treatment_tag> &&
                             requires { { D::implicit_wall_normal } -> std::convertible_to<bool>; };

/// Wray's low-storage RK3.
/// \tparam Diffusion a DiffusionTreatment (ExplicitDiffusion, CrankNicolsonWallNormal)
template <class Diffusion = ExplicitDiffusion>
struct LowStorageRK3 {
  static_assert(DiffusionTreatment<Diffusion>, "lesdem::fluid::time::LowStorageRK3<Diffusion>: Diffusion must model DiffusionTreatment");
  using category = time_scheme_tag;
  using diffusion_type = Diffusion;  ///< the wall-normal diffusion treatment
  static constexpr int stages = 3;   ///< substages per step
  /// Weights of the current right-hand side per substage.
  static constexpr std::array<double, 3> gamma{8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0};
  /// Weights of the previous substage's right-hand side per substage.
  static constexpr std::array<double, 3> zeta{0.0, -17.0 / 60.0, -5.0 / 12.0};
  static constexpr std::array<double, 3> c{8.0 / 15.0, 2.0 / 3.0, 1.0};  ///< substage end times / dt
};

/// A fluid time scheme.
template <class T>
concept TimeScheme = std::same_as<typename T::category, time_scheme_tag> &&
                     DiffusionTreatment<typename T::diffusion_type> && requires {
                       { T::stages } -> std::convertible_to<int>;
                     };

static_assert(TimeScheme<LowStorageRK3<>>);
static_assert(TimeScheme<LowStorageRK3<CrankNicolsonWallNormal>>);

}  // namespace lesdem::fluid::time
