// SPDX-License-Identifier: MIT
// Hertz-Mindlin contact with tangential history spring and Coulomb limit, damping from the
// restitution coefficient: the LIGGGHTS `hertz` + `tangential history` convention
// (PHYSICS.md), so results compare with LIGGGHTS. Also HertzFrictionless: the same normal
// law with no tangential force and no history (an empty history costs no storage).
#pragma once
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/contact/tangential_spring.hpp"
#include "lesdem/dem/detail/restitution.hpp"
#include "lesdem/dem/time_step.hpp"

namespace lesdem::dem::contact {

namespace detail {
/// Effective moduli of two materials (PHYSICS.md): 1/E* = sum (1-nu^2)/E,
/// 1/G* = sum 2 (2-nu)(1+nu)/E.
inline double effective_youngs(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}
inline double effective_shear(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2);
}

/// The elastic-damped Hertz normal part shared by the Hertz laws. Derived terms per pair kind.
struct HertzNormal {
  double e_eff[2] = {0, 0};      ///< E* grain-grain, grain-wall, Pa
  double g_eff[2] = {0, 0};      ///< G*, Pa
  double gt_ratio[2] = {0, 0};   ///< gamma_t / gamma_n
  double damping = 0.0;          ///< normal: gamma_n / sqrt(S_n m*) (-2 sqrt(5/6) beta for LIGGGHTS)
  bool attraction = false;       ///< normal force may go negative

  void setup(double e, double nu, double ew, double nuw, double restitution, RestitutionModel model) {
    lesdem::dem::detail::require_restitution_model(model);
    e_eff[0] = effective_youngs(e, nu, e, nu);
    g_eff[0] = effective_shear(e, nu, e, nu);
    e_eff[1] = effective_youngs(e, nu, ew, nuw);
    g_eff[1] = effective_shear(e, nu, ew, nuw);
    // Tangential damping is always LIGGGHTS' -2 sqrt(5/6) beta sqrt(S_t m*), also when the
    // normal damping is calibrated (which needs ~2x more at e = 0.1): a grain's rotation
    // collects the tangential damping of all its contacts through a small inertia, and twice
    // LIGGGHTS' value is at the explicit-damping stability limit for the paper's dt = 0.16 t_R
    // (a settled bed then never comes to rest). See docs/dem-notes.md.
    const double tangential_damping = -2.0 * std::sqrt(5.0 / 6.0) * lesdem::dem::detail::restitution_beta(restitution);
    if (model == RestitutionModel::liggghts) {
      damping = -2.0 * std::sqrt(5.0 / 6.0) * lesdem::dem::detail::restitution_beta(restitution);
      attraction = true;
    } else {
      // X'' = -X^1.5 - c X^0.25 X' with c = damping sqrt(3/2) (see detail/restitution.hpp)
      damping = lesdem::dem::detail::damping_for_restitution(restitution, true) / std::sqrt(1.5);
      attraction = false;
    }
    for (int k = 0; k < 2; ++k)
      gt_ratio[k] = damping > 0.0 ? 2.0 * std::sqrt(g_eff[k] / e_eff[k]) * tangential_damping / damping : 0.0;
  }
  /// Normal force (N, > 0 repulsive); also gives sqrt(R* delta), S_n-based gamma_n.
  LESDEM_ALWAYS_INLINE double force(const ContactPoint& cp, double& sq, double& gn) const {
    const int k = cp.wall ? 1 : 0;
    sq = std::sqrt(cp.r_eff * cp.overlap);
    const double kn = (4.0 / 3.0) * e_eff[k] * sq;
    gn = damping * std::sqrt(2.0 * e_eff[k] * sq * cp.m_eff);
    const double fn = kn * cp.overlap - gn * cp.vn;
    return (!attraction && fn < 0.0) ? 0.0 : fn;
  }
};

inline void validate_hertz_material(double e, double nu, double ew, double nuw, double rest) {
  require_positive("dem.contact.youngs_modulus", e);
  require_in_range("dem.contact.poisson_ratio", nu, -1.0, 0.5, {false, true});
  if (ew != 0.0) require_positive("dem.contact.wall_youngs_modulus", ew);
  // checked even while unused (wall_youngs_modulus 0): a NaN is never a setting
  require_in_range("dem.contact.wall_poisson_ratio", nuw, -1.0, 0.5, {false, true});
  require_in_range("dem.contact.restitution", rest, 0.0, 1.0, {false, true});
}
}  // namespace detail

/// Hertz-Mindlin with tangential history (LIGGGHTS hertz + tangential history).
/// k_n = 4/3 E* sqrt(R* d), S_n = 2 E* sqrt(R* d), k_t = S_t = 8 G* sqrt(R* d),
/// gamma_{n,t} = -2 sqrt(5/6) beta sqrt(S_{n,t} m*) (normal damping calibrated, see RestitutionModel); F_n = k_n d - gamma_n vn (vn < 0 on
/// approach, so damping opposes the relative motion); F_t = -k_t xi - gamma_t v_t, Coulomb-limited.
/// Defaults are the paper's grains (Alvarez & Franklin 2020).
struct HertzMindlin {
  using category = contact_law_tag;
  using history_type = TangentialSpring;  ///< the tangential spring xi

  double youngs_modulus = 5.0e6;     ///< E of the grains, Pa (> 0)
  double poisson_ratio = 0.45;       ///< nu of the grains, in (-1, 0.5]
  double restitution = 0.1;          ///< e, in (0, 1]
  double friction = 0.6;             ///< Coulomb coefficient mu, >= 0 (grain-grain, and grain-wall unless wall_friction >= 0)
  double wall_friction = -1.0;       ///< grain-wall Coulomb mu, >= 0 (glass beads on acrylic); < 0 (default) = friction
  double wall_youngs_modulus = 0.0;  ///< E of the walls, Pa; 0 = same material as the grains
  double wall_poisson_ratio = 0.45;  ///< nu of the walls (used when wall_youngs_modulus > 0)
  RestitutionModel restitution_model = RestitutionModel::exact;  ///< see RestitutionModel
  CoulombLimit coulomb_limit = CoulombLimit::spring;  ///< LIGGGHTS' limit (default) or the strict total

  detail::HertzNormal normal{};      ///< derived by validated()

  /// Checks the parameters (throws lesdem::Error) and computes the derived terms.
  HertzMindlin validated() const {
    detail::validate_hertz_material(youngs_modulus, poisson_ratio, wall_youngs_modulus, wall_poisson_ratio, restitution);
    require_non_negative("dem.contact.friction", friction);
    require_unset_or_non_negative("dem.contact.wall_friction", wall_friction);  // < 0: same as friction
    require_coulomb_limit("dem.contact.coulomb_limit", coulomb_limit);
    HertzMindlin c = *this;
    const bool same = wall_youngs_modulus == 0.0;
    c.normal.setup(youngs_modulus, poisson_ratio, same ? youngs_modulus : wall_youngs_modulus,
                   same ? poisson_ratio : wall_poisson_ratio, restitution, restitution_model);
    return c;
  }

  /// Normal and tangential force on i at contact cp; updates the spring h. Branch-free
  /// enough to vectorise across contacts (see System's contact loop).
  LESDEM_ALWAYS_INLINE ContactForce force(const ContactPoint& cp, TangentialSpring& h) const {
    double sq, gn;
    const double fn = normal.force(cp, sq, gn);
    const int k = cp.wall ? 1 : 0;
    const double kt = 8.0 * normal.g_eff[k] * sq;
    const double gt = gn * normal.gt_ratio[k];
    return {fn, detail::tangential_force(h, cp, kt, gt, grain_or_wall(cp, friction, wall_friction), fn,
                                              coulomb_limit == CoulombLimit::total)};
  }

  /// E* of a grain-grain (wall = false) or grain-wall pair, Pa.
  double effective_youngs(bool wall = false) const { return normal.e_eff[wall ? 1 : 0]; }
  /// The Rayleigh time of the grain, s: the time step must be a fraction of it.
  double critical_time(const GrainPair& g) const {
    return rayleigh_time(g.radius, g.density, youngs_modulus, poisson_ratio);
  }
};
static_assert(ContactLaw<HertzMindlin>);

/// Hertz normal law with the same damping, and no tangential force: no history at all.
struct HertzFrictionless {
  using category = contact_law_tag;
  using history_type = NoHistory;  ///< nothing is remembered between steps

  double youngs_modulus = 5.0e6;     ///< Pa (> 0)
  double poisson_ratio = 0.45;       ///< in (-1, 0.5]
  double restitution = 0.1;          ///< in (0, 1]
  double wall_youngs_modulus = 0.0;  ///< Pa; 0 = same as grains
  double wall_poisson_ratio = 0.45;  ///< nu of the walls (used when wall_youngs_modulus > 0)
  RestitutionModel restitution_model = RestitutionModel::exact;  ///< see RestitutionModel
  detail::HertzNormal normal{};      ///< derived by validated()

  /// Checks the parameters (throws lesdem::Error) and computes the derived terms.
  HertzFrictionless validated() const {
    detail::validate_hertz_material(youngs_modulus, poisson_ratio, wall_youngs_modulus, wall_poisson_ratio, restitution);
    HertzFrictionless c = *this;
    const bool same = wall_youngs_modulus == 0.0;
    c.normal.setup(youngs_modulus, poisson_ratio, same ? youngs_modulus : wall_youngs_modulus,
                   same ? poisson_ratio : wall_poisson_ratio, restitution, restitution_model);
    return c;
  }
  /// Normal force on i at contact cp (no tangential force).
  LESDEM_ALWAYS_INLINE ContactForce force(const ContactPoint& cp, NoHistory&) const {
    double sq, gn;
    return {normal.force(cp, sq, gn), Vec3::Zero()};
  }
  /// E* of a grain-grain (wall = false) or grain-wall pair, Pa.
  double effective_youngs(bool wall = false) const { return normal.e_eff[wall ? 1 : 0]; }
  /// The Rayleigh time of the grain, s: the time step must be a fraction of it.
  double critical_time(const GrainPair& g) const {
    return rayleigh_time(g.radius, g.density, youngs_modulus, poisson_ratio);
  }
};
static_assert(ContactLaw<HertzFrictionless>);

}  // namespace lesdem::dem::contact
