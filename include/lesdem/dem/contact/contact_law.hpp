// SPDX-License-Identifier: MIT
// The contract every normal + tangential contact model meets (concept ContactLaw). Laws
// see one contact at a time, already reduced to a ContactPoint by the shared pair-geometry
// helper (detail/pair_geometry.hpp), so a law file contains only the law.
#pragma once
#include <concepts>
#include <type_traits>

#include "lesdem/core/vec3.hpp"

namespace lesdem::dem {

struct contact_law_tag {};

/// One contact, as a law sees it. Sign conventions (LIGGGHTS'): `normal` points from j (or
/// the wall) to i; `vn` = (v_i - v_j) . normal is NEGATIVE on approach; `vt` is the
/// tangential velocity of i's contact point relative to j's.
struct ContactPoint {
  Vec3 normal;            ///< unit normal, from j (wall) towards i
  Vec3 vt;                ///< tangential relative velocity at the contact point, m/s
  double overlap = 0.0;   ///< delta_n > 0, m
  double vn = 0.0;        ///< normal relative velocity, m/s (< 0 approaching)
  double r_eff = 0.0;     ///< R* = (1/R_i + 1/R_j)^-1; R_i for a wall, m
  double m_eff = 0.0;     ///< m* = (1/m_i + 1/m_j)^-1; m_i for a wall, kg
  double dt = 0.0;        ///< time step, s (tangential history increment)
  bool wall = false;      ///< grain-wall contact (the law uses its wall material)
};

/// A coefficient a grain-wall contact may have apart from grain-grain ones (the wall's
/// material): `wall` on a wall contact when it is set (>= 0), else `grain` (one material,
/// the default). Contact laws' wall_friction and rolling resistance's wall_coefficient.
inline double grain_or_wall(const ContactPoint& cp, double grain, double wall) { return cp.wall && wall >= 0.0 ? wall : grain; }

/// What a law returns: the scalar normal force on i along `normal` (N, > 0 repulsive) and
/// the tangential force on i (N). The system applies -(...) to j and forms the torques.
struct ContactForce {
  double fn = 0.0;          ///< normal force on i along the normal, N (> 0 repulsive)
  Vec3 ft = Vec3::Zero();   ///< tangential force on i, N
};

/// Properties of one grain (or of the smallest grain of a scene) for time-step estimates.
struct GrainPair {
  double radius = 0.25e-3;   ///< m
  double density = 2500.0;   ///< kg/m^3
  double impact_speed = 1.0; ///< m/s, for the velocity-dependent Hertz contact time
};

/// History of a law without memory: an empty type, stored nowhere.
struct NoHistory {
  void reset() {}                            ///< nothing to forget
  NoHistory flipped() const { return {}; }   ///< nothing to flip
  bool active() const { return false; }      ///< never worth carrying
};

/// Per-contact state: reset when a contact opens, flipped when the pair's (i, j) order
/// swaps across a neighbour-list rebuild, and carried over only when active().
template <class H>
concept ContactHistory = std::is_trivially_copyable_v<H> && std::default_initializable<H> &&
    requires(H h, const H ch) {
      h.reset();                                          // contact opened: forget
      { ch.flipped() } -> std::same_as<H>;                // the same state seen from j
      { ch.active() } -> std::convertible_to<bool>;       // worth carrying across rebuilds
    };

/// A contact law: opted in by `using category = contact_law_tag`, a value type usable in
/// hot loops, with its own history_type, a force for one contact and a critical time.
template <class C>
concept ContactLaw =
    std::same_as<typename C::category, contact_law_tag> &&          // nominal opt-in
    std::is_trivially_copyable_v<C> &&                              // hot-loop value type
    ContactHistory<typename C::history_type> &&                     // per-contact memory
    requires(const C law, const ContactPoint& cp, typename C::history_type& h, const GrainPair& g) {
      { law.force(cp, h) } -> std::same_as<ContactForce>;            // normal + tangential
      { law.critical_time(g) } -> std::convertible_to<double>;       // dt must be a fraction of it
      { law.validated() } -> std::same_as<C>;                        // throws lesdem::Error
    };

}  // namespace lesdem::dem
