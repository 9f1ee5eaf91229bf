// SPDX-License-Identifier: MIT
// Linear spring-dashpot (Cundall-Strack): F_n = k_n d - gamma_n vn with
// gamma_n = -2 ln(e) sqrt(m* k_n) / sqrt(pi^2 + ln^2 e) (PHYSICS.md), tangential history
// spring k_t = ratio k_n with gamma_t from the same damping ratio and the Coulomb limit.
#pragma once
#include <cmath>
#include <numbers>

#include "lesdem/core/error.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/contact/tangential_spring.hpp"
#include "lesdem/dem/detail/restitution.hpp"

namespace lesdem::dem::contact {

/// Cundall-Strack linear spring-dashpot: F_n = k_n d - gamma_n vn, F_t = -k_t xi - gamma_t v_t
/// (Coulomb-limited tangential history spring, as HertzMindlin). A model for calibration
/// studies and tests: constant contact duration, independent of the impact speed.
struct LinearSpringDashpot {
  using category = contact_law_tag;
  using history_type = TangentialSpring;  ///< the tangential spring xi

  double normal_stiffness = 1.0e3;            ///< k_n, N/m (> 0)
  double tangential_stiffness_ratio = 2.0 / 7.0;  ///< k_t / k_n, >= 0 (2/7: equal normal/tangential periods)
  double restitution = 0.5;                   ///< e, in (0, 1]
  double friction = 0.5;                      ///< Coulomb mu, >= 0 (grain-grain, and grain-wall unless wall_friction >= 0)
  double wall_friction = -1.0;                ///< grain-wall Coulomb mu, >= 0; < 0 (default) = friction
  RestitutionModel restitution_model = RestitutionModel::exact;  ///< exact: force clamped >= 0, damping calibrated
  CoulombLimit coulomb_limit = CoulombLimit::spring;  ///< LIGGGHTS' limit (default) or the strict total

  double damping = 0.0;      ///< gamma_n / sqrt(m* k_n), derived
  double tangential_damping = 0.0;  ///< gamma_t / sqrt(m* k_t) = -2 beta(e) (as LIGGGHTS), derived
  bool attraction = false;   ///< derived

  /// Checks the parameters (throws lesdem::Error) and computes the derived damping terms.
  LinearSpringDashpot validated() const {
    require_positive("dem.contact.normal_stiffness", normal_stiffness);
    require_non_negative("dem.contact.tangential_stiffness_ratio", tangential_stiffness_ratio);
    require_in_range("dem.contact.restitution", restitution, 0.0, 1.0, {false, true});
    require_non_negative("dem.contact.friction", friction);
    require_unset_or_non_negative("dem.contact.wall_friction", wall_friction);  // < 0: same as friction
    require_coulomb_limit("dem.contact.coulomb_limit", coulomb_limit);
    lesdem::dem::detail::require_restitution_model(restitution_model);
    LinearSpringDashpot c = *this;
    c.tangential_damping = -2.0 * lesdem::dem::detail::restitution_beta(restitution);
    if (restitution_model == RestitutionModel::liggghts) {
      c.damping = -2.0 * lesdem::dem::detail::restitution_beta(restitution);
      c.attraction = true;
    } else {
      c.damping = lesdem::dem::detail::damping_for_restitution(restitution, false);
      c.attraction = false;
    }
    return c;
  }

  /// Normal and tangential force on i at contact cp; updates the spring h.
  LESDEM_ALWAYS_INLINE ContactForce force(const ContactPoint& cp, TangentialSpring& h) const {
    const double kn = normal_stiffness;
    const double gn = damping * std::sqrt(cp.m_eff * kn);
    double fn = kn * cp.overlap - gn * cp.vn;
    if (!attraction && fn < 0.0) fn = 0.0;
    const double kt = tangential_stiffness_ratio * kn;
    const double gt = tangential_damping * std::sqrt(cp.m_eff * kt);
    return {fn, detail::tangential_force(h, cp, kt, gt, grain_or_wall(cp, friction, wall_friction), fn,
                                              coulomb_limit == CoulombLimit::total)};
  }

  /// Undamped contact duration t_c = pi sqrt(m*/k_n) of two equal grains (m* = m/2), or the
  /// damping time m*/gamma_n = t_c / (pi damping) when shorter (explicit damping needs
  /// dt << m*/gamma_n: at e = 0.1 the realised e is off by 4x at dt = 0.16 t_c), s.
  double critical_time(const GrainPair& g) const {
    const double m = g.density * 4.0 / 3.0 * std::numbers::pi * g.radius * g.radius * g.radius;
    const double tc = std::numbers::pi * std::sqrt(0.5 * m / normal_stiffness);
    return damping > 1.0 / std::numbers::pi ? tc / (std::numbers::pi * damping) : tc;
  }
};
static_assert(ContactLaw<LinearSpringDashpot>);

}  // namespace lesdem::dem::contact
