// SPDX-License-Identifier: MIT
// System<Contact, Rolling, Rotation>: a complete DEM scene. Owns the grains (SoA), the
// Verlet list and per-contact histories, the walls and the outflow face, and advances
// everything with velocity Verlet. The outside world (a fluid) acts through an
// ExternalForcing hook that is compiled out when absent.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <type_traits>
#include <cstring>
#include <vector>

#include <Eigen/Geometry>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/external.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/neighbor_list.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/dem/rolling/none.hpp"
#include "lesdem/dem/rolling/rolling_resistance.hpp"
#include "lesdem/dem/rotation.hpp"

namespace lesdem::dem {

namespace detail {
template <bool Rotation>
struct grain_store {
  using type = Particles<field::Position, field::Velocity, field::Force, field::Omega, field::Torque,
                         field::Radius, field::Mass, field::Inertia, field::Material, field::GlobalId>;
};
template <>
struct grain_store<false> {
  using type = Particles<field::Position, field::Velocity, field::Force, field::Radius, field::Mass,
                         field::Material, field::GlobalId>;
};
}  // namespace detail

/// Run-time configuration of a System (validated by its constructor).
struct SystemConfig {
  Domain domain{};                      ///< box and periodic axes
  std::vector<PlaneWall> walls{};       ///< plane walls, same contact law as grain-grain
  Outflow outflow{};                    ///< open face that removes grains (off by default)
  Vec3 gravity{0.0, -9.81, 0.0};        ///< m/s^2 (use g (1 - rho_f/rho_p) for buoyant weight)
  double skin = 0.0;                    ///< Verlet skin, m (>= 0); 0 = 0.2 x largest diameter
  long long resort_interval = 1000;     ///< steps between Morton re-sorts (>= 0; 0 = never)
  double dt_safety = 0.25;              ///< largest dt / critical time of the law, in (0, 1]
  bool allow_unsafe_dt = false;         ///< accept dt above dt_safety x critical time
  /// Scenes with fewer grains run their loops on one thread (starting an OpenMP team costs
  /// more than it saves). Results stay deterministic for a given thread count either way.
  std::size_t parallel_threshold = 4096;
};

/// A DEM scene.
/// \tparam Contact  a ContactLaw (contact/hertz_mindlin.hpp, contact/linear_spring_dashpot.hpp)
/// \tparam Rolling  a RollingResistance (rolling::None default, rolling::ConstantTorque)
/// \tparam Rotation rotation::Free (default: grains have angular velocity) or rotation::None
/// Storage indices change when grains are removed or re-sorted (end of a step): then
/// reordered() is true and permutation()[k] is the index grain k had before the step.
template <class Contact, class Rolling = rolling::None, class Rotation = rotation::Free>
class System {
  static_assert(ContactLaw<Contact>, "lesdem::dem::System<Contact, ...>: Contact must model ContactLaw (see dem/contact/contact_law.hpp)");
  static_assert(RollingResistance<Rolling>, "lesdem::dem::System<..., Rolling, ...>: Rolling must model RollingResistance (see dem/rolling/rolling_resistance.hpp)");
  static_assert(RotationPolicy<Rotation>, "lesdem::dem::System<..., Rotation>: Rotation must be rotation::Free or rotation::None");
  static_assert(!Rolling::enabled || Rotation::enabled, "lesdem::dem::System: rolling resistance needs rotation::Free");

 public:
  using contact_type = Contact;    ///< the contact law
  using rolling_type = Rolling;    ///< the rolling-resistance policy
  using rotation_type = Rotation;  ///< rotation::Free or rotation::None
  using history_type = typename Contact::history_type;  ///< per-contact memory of the law
  /// True when grains carry angular velocity and torque.
  static constexpr bool has_rotation = Rotation::enabled;
  /// True when the law keeps a per-contact history (an empty history type is not stored).
  static constexpr bool has_history = !std::is_empty_v<history_type>;
  /// The grains' SoA storage (omega, torque and inertia only with rotation).
  using particles_type = typename detail::grain_store<has_rotation>::type;

  /// A scene with no grains yet. Throws lesdem::Error on an invalid law, rolling policy or
  /// configuration (each parameter named with its accepted range).
  /// \param law contact law (validated here)  \param cfg domain, walls, outflow, gravity, ...
  /// \param rolling rolling-resistance policy (validated here)
  explicit System(Contact law = {}, SystemConfig cfg = {}, Rolling rolling = {})
      : law_(law.validated()), rolling_(rolling.validated()), cfg_(std::move(cfg)) {
    cfg_.domain.validate();
    for (auto& w : cfg_.walls) w = w.validated();
    if (cfg_.outflow.enabled) {
      require_in_range("dem.outflow.axis", cfg_.outflow.axis, 0, 2);
      if (cfg_.domain.periodic[static_cast<std::size_t>(cfg_.outflow.axis)])
        throw Error("dem.outflow.axis", std::to_string(cfg_.outflow.axis), "an axis that is not periodic");
    }
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(cfg_.gravity[d])) throw Error("dem.gravity", lesdem::detail::to_text(cfg_.gravity[d]), "finite");
    require_non_negative("dem.skin", cfg_.skin);
    require_at_least("dem.resort_interval", cfg_.resort_interval, 0);
    require_in_range("dem.dt_safety", cfg_.dt_safety, 0.0, 1.0, {false, true});
  }

  particles_type& particles() { return p_; }              ///< the grains (storage order)
  const particles_type& particles() const { return p_; }  ///< the grains (storage order)
  std::size_t size() const { return p_.size(); }          ///< number of grains
  double time() const { return time_; }                   ///< simulated time, s
  long long steps() const { return steps_; }              ///< steps taken
  const Contact& law() const { return law_; }             ///< the validated contact law
  /// Replaces the contact law's parameters between steps (a pour with one floor friction, the
  /// flow with another, as LIGGGHTS redefines a pair's coefficients mid-run); validated
  /// (throws lesdem::Error, the law unchanged). Contact histories are kept: they are
  /// displacements, capped anew by the next step's Coulomb limit. The stable time step follows.
  void set_law(const Contact& law) {
    law_ = law.validated();
    crit_valid_ = false;
  }
  const SystemConfig& config() const { return cfg_; }     ///< the validated configuration
  const NeighborList& neighbor_list() const { return list_; }  ///< the Verlet list of the last build
  const OutflowRecord& outflow() const { return outflow_; }    ///< grains removed by the outflow face
  const Vec3& gravity() const { return cfg_.gravity; }  ///< m/s^2
  void set_gravity(const Vec3& g) { cfg_.gravity = g; }  ///< sets gravity, m/s^2 (e.g. buoyant weight)
  /// Verlet skin in use, m (fixed at the first neighbour build).
  double skin() const { return skin_; }
  long long rebuild_count() const { return rebuilds_; }  ///< neighbour-list builds so far
  /// Grain-grain contacts (overlapping pairs) at the last force evaluation.
  std::size_t contact_count() const { return contacts_; }
  /// True when the last step removed or re-sorted grains; then permutation()[k] = old index of k.
  bool reordered() const { return reordered_; }
  const std::vector<std::size_t>& permutation() const { return perm_; }  ///< see reordered()
  /// Bytes held by per-contact histories (0 for a law with an empty history_type).
  std::size_t history_bytes() const { return (hist_.capacity() + wall_hist_.capacity()) * sizeof(history_type) * has_history; }

  /// Adds a sphere; returns its storage index (valid until the next step that reorders).
  /// \param x centre, m  \param radius m (> 0)  \param density kg/m^3 (> 0)
  /// \param v velocity, m/s  \param omega angular velocity, rad/s (ignored without rotation)
  /// \param material material index (kept with the grain; the law is the same for all)
  std::size_t add_grain(const Vec3& x, double radius, double density, const Vec3& v = Vec3::Zero(),
                        const Vec3& omega = Vec3::Zero(), std::uint16_t material = 0) {
    require_positive("dem.grain.radius", radius);
    require_positive("dem.grain.density", density);
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(x[d]) || !std::isfinite(v[d])) throw Error("dem.grain.position/velocity", lesdem::detail::to_text(x[d]), "finite");
    const std::size_t i = p_.add();
    p_.template get<field::Position>(i) = x;
    p_.template get<field::Velocity>(i) = v;
    p_.template get<field::Radius>(i) = radius;
    const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    p_.template get<field::Mass>(i) = m;
    p_.template get<field::Material>(i) = material;
    if constexpr (has_rotation) {
      p_.template get<field::Omega>(i) = omega;
      p_.template get<field::Inertia>(i) = 0.4 * m * radius * radius;
    }
    if constexpr (has_history) wall_hist_.resize(p_.size() * cfg_.walls.size());
    x_ref_.resize(3 * p_.size());
    list_valid_ = false;
    crit_valid_ = false;
    return i;
  }

  /// Largest safe time step: dt_safety x the smallest critical time of the law over grains, s.
  double stable_dt() const {
    if (!crit_valid_) {
      double c = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < p_.size(); ++i) {
        const double r = p_.template get<field::Radius>(i), m = p_.template get<field::Mass>(i);
        c = std::min(c, static_cast<double>(law_.critical_time({r, m / (4.0 / 3.0 * std::numbers::pi * r * r * r), 1.0})));
      }
      crit_ = c;
      crit_valid_ = true;
    }
    return cfg_.dt_safety * crit_;
  }

  /// Throws lesdem::Error unless 0 < dt <= stable_dt() (or allow_unsafe_dt).
  void check_dt(double dt) const {
    require_positive("dem.dt", dt);
    if (!cfg_.allow_unsafe_dt && dt > stable_dt())
      throw Error("dem.dt", lesdem::detail::to_text(dt),
                  "<= " + lesdem::detail::to_text(stable_dt()) + " s (dt_safety x critical time of the contact law; set allow_unsafe_dt to override)");
  }

  /// One velocity-Verlet step of dt seconds with no external forcing.
  void step(double dt) {
    NoExternal none;
    step(dt, none);
  }

  /// One velocity-Verlet step of dt seconds with external forcing ext (an ExternalForcing).
  template <class External>
  void step(double dt, External& ext) {
    static_assert(ExternalForcing<External>, "lesdem::dem::System::step(dt, ext): ext must model ExternalForcing (see dem/external.hpp)");
    check_dt(dt);
    reordered_ = false;
    dt_ = dt;
    if (p_.empty()) {
      time_ += dt, ++steps_;
      return;
    }
    if (!forces_valid_) {  // first step: forces at the initial state
      if (!list_valid_) rebuild(nullptr);
      compute_forces();
      add_external_forces(ext);
      forces_valid_ = true;
    }
    kick(0.5 * dt, ext);
    const double disp2 = drift(dt);
    if (!list_valid_ || 4.0 * disp2 > skin_ * skin_) rebuild(nullptr);
    compute_forces();
    add_external_forces(ext);
    kick(0.5 * dt, ext);
    time_ += dt;
    ++steps_;
    end_of_step();
  }

  /// Saves the whole dynamic state (grains, neighbour list, contact and wall histories,
  /// Verlet reference positions, re-sort schedule, counters, outflow record) so that a run
  /// restored into a System built with the same law, config and rolling policy continues
  /// bit-identically for the same thread count. Writer: io::CheckpointWriter.
  template <class Writer>
  void save(Writer& w, const std::string& prefix = "dem.") const {
    p_.save(w, prefix + "grains.");
    list_.save(w, prefix + "list.");
    if constexpr (has_history) {
      auto bytes = [](const std::vector<history_type>& h) {
        std::vector<std::uint8_t> b(h.size() * sizeof(history_type));
        if (!b.empty()) std::memcpy(b.data(), h.data(), b.size());
        return b;
      };
      w.put(prefix + "history", bytes(hist_));
      w.put(prefix + "wall_history", bytes(wall_hist_));
    }
    std::vector<std::int64_t> cand;
    for (const auto& c : wall_cand_) {
      cand.push_back(static_cast<std::int64_t>(c.size()));
      cand.insert(cand.end(), c.begin(), c.end());
    }
    w.put(prefix + "wall_candidates", cand);
    w.put(prefix + "x_ref", x_ref_);
    w.put(prefix + "reals", std::vector<double>{time_, dt_, skin_});
    w.put(prefix + "counters", std::vector<std::int64_t>{steps_, rebuilds_, last_sort_, static_cast<std::int64_t>(contacts_),
                                                         list_valid_, forces_valid_});
    w.put(prefix + "outflow.ids", outflow_.ids);
    w.put(prefix + "outflow.masses", outflow_.masses);
    w.put(prefix + "outflow.times", outflow_.times);
  }
  /// Restores a state written by save() (throws lesdem::Error on a missing or damaged record).
  template <class Reader>
  void load(const Reader& r, const std::string& prefix = "dem.") {
    p_.load(r, prefix + "grains.");
    list_.load(r, prefix + "list.");
    if constexpr (has_history) {  // an empty history type has nothing stored
      auto from_bytes = [&](const std::string& name, std::vector<history_type>& h) {
        const auto b = r.template get_vector<std::uint8_t>(name);
        if (b.size() % sizeof(history_type) != 0)
          throw Error("checkpoint record " + name + " length", std::to_string(b.size()), "a multiple of the history size");
        h.resize(b.size() / sizeof(history_type));
        if (!b.empty()) std::memcpy(static_cast<void*>(h.data()), b.data(), b.size());
      };
      from_bytes(prefix + "history", hist_);
      from_bytes(prefix + "wall_history", wall_hist_);
    }
    const auto cand = r.template get_vector<std::int64_t>(prefix + "wall_candidates");
    wall_cand_.assign(cfg_.walls.size(), {});
    for (std::size_t q = 0, w = 0; q < cand.size() && w < wall_cand_.size(); ++w) {
      const auto len = static_cast<std::size_t>(cand[q++]);
      wall_cand_[w].assign(cand.begin() + static_cast<std::ptrdiff_t>(q), cand.begin() + static_cast<std::ptrdiff_t>(q + len));
      q += len;
    }
    x_ref_ = r.template get_vector<double>(prefix + "x_ref");
    const auto re = r.template get_vector<double>(prefix + "reals");
    const auto c = r.template get_vector<std::int64_t>(prefix + "counters");
    if (re.size() != 3 || c.size() != 6) throw Error("checkpoint record " + prefix + "reals/counters", "wrong length", "3 / 6 values");
    time_ = re[0], dt_ = re[1], skin_ = re[2];
    steps_ = c[0], rebuilds_ = c[1], last_sort_ = c[2], contacts_ = static_cast<std::size_t>(c[3]);
    list_valid_ = c[4] != 0, forces_valid_ = c[5] != 0;
    outflow_.ids = r.template get_vector<std::uint64_t>(prefix + "outflow.ids");
    outflow_.masses = r.template get_vector<double>(prefix + "outflow.masses");
    outflow_.times = r.template get_vector<double>(prefix + "outflow.times");
    crit_valid_ = false;
    reordered_ = false;
  }

  /// Evaluates all contact forces and torques at the current state (no external forces).
  /// Used by step(); public for benchmarks and diagnostics.
  void compute_forces() {
    if (!list_valid_) rebuild(nullptr);
    const std::size_t n = p_.size();
    double* F = p_.template data<field::Force>();
    double* T = nullptr;
    if constexpr (has_rotation) T = p_.template data<field::Torque>();
    const int nt = threads();
    std::fill(F, F + 3 * n, 0.0);
    if constexpr (has_rotation) std::fill(T, T + 3 * n, 0.0);
    if (nt == 1) {
      std::size_t nc = 0;
      pair_rows(0, n, F, T, nc);
      contacts_ = nc;
    } else {
      // Half list: thread 0 writes straight into F/T, thread t > 0 into its own buffer over
      // [b_t, jmax_t]; buffers are then added in thread order: deterministic for nt.
      fbuf_.resize(static_cast<std::size_t>(nt));
      tbuf_.resize(static_cast<std::size_t>(nt));
      range_.assign(static_cast<std::size_t>(nt), {0, 0});
      std::vector<std::size_t> nc(static_cast<std::size_t>(nt), 0);
      lesdem::parallel_blocks("lesdem::dem::contact", 0, static_cast<std::ptrdiff_t>(n), [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
        const auto ts = static_cast<std::size_t>(t);
        if (t == 0) {
          pair_rows(static_cast<std::size_t>(b), static_cast<std::size_t>(e), F, T, nc[0]);
          return;
        }
        std::size_t hi = static_cast<std::size_t>(e);
        const std::uint32_t* off = list_.offsets();
        const std::uint32_t* nb = list_.neighbors();
        for (std::uint32_t k = off[b]; k < off[e]; ++k) hi = std::max<std::size_t>(hi, nb[k] + 1);
        range_[ts] = {static_cast<std::size_t>(b), hi};
        auto& fb = fbuf_[ts];
        if (fb.size() < 3 * n) fb.resize(3 * n);
        std::fill(fb.begin() + 3 * b, fb.begin() + static_cast<std::ptrdiff_t>(3 * hi), 0.0);
        double* tb = nullptr;
        if constexpr (has_rotation) {
          auto& tv = tbuf_[ts];
          if (tv.size() < 3 * n) tv.resize(3 * n);
          std::fill(tv.begin() + 3 * b, tv.begin() + static_cast<std::ptrdiff_t>(3 * hi), 0.0);
          tb = tv.data();
        }
        pair_rows(static_cast<std::size_t>(b), static_cast<std::size_t>(e), fb.data(), tb, nc[ts]);
      });
      pfor("lesdem::dem::contact_reduce", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t pi) {
        const auto p = static_cast<std::size_t>(pi);
        for (int t = 1; t < nt; ++t) {
          const auto& rg = range_[static_cast<std::size_t>(t)];
          if (p < rg.first || p >= rg.second) continue;
          const double* fb = fbuf_[static_cast<std::size_t>(t)].data();
          for (int d = 0; d < 3; ++d) F[3 * p + d] += fb[3 * p + d];
          if constexpr (has_rotation) {
            const double* tb = tbuf_[static_cast<std::size_t>(t)].data();
            for (int d = 0; d < 3; ++d) T[3 * p + d] += tb[3 * p + d];
          }
        }
      });
      std::size_t tot = 0;
      for (auto c : nc) tot += c;
      contacts_ = tot;
    }
    for (std::size_t w = 0; w < cfg_.walls.size(); ++w) wall_contacts(w, F, T);
  }

  /// Rebuilds the neighbour list now (also done automatically when needed).
  void rebuild_neighbors() { rebuild(nullptr); }

  /// Translational + rotational kinetic energy, J.
  double kinetic_energy() const {
    const double* v = p_.template data<field::Velocity>();
    const double* m = p_.template data<field::Mass>();
    return preduce("lesdem::dem::kinetic_energy", 0, static_cast<std::ptrdiff_t>(p_.size()), 0.0, [&](std::ptrdiff_t i) {
      double e = 0.5 * m[i] * (v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
      if constexpr (has_rotation) {
        const double* w = p_.template data<field::Omega>();
        const double* I = p_.template data<field::Inertia>();
        e += 0.5 * I[i] * (w[3 * i] * w[3 * i] + w[3 * i + 1] * w[3 * i + 1] + w[3 * i + 2] * w[3 * i + 2]);
      }
      return e;
    });
  }
  /// Largest grain speed, m/s.
  double max_speed() const {
    const double* v = p_.template data<field::Velocity>();
    return std::sqrt(pmax("lesdem::dem::max_speed", 0, static_cast<std::ptrdiff_t>(p_.size()), 0.0, [&](std::ptrdiff_t i) {
      return v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2];
    }));
  }

  /// Largest overlap / diameter over grain pairs (of the current neighbour list) and
  /// grain-wall contacts: the watchdog's stiffness monitor. O(pairs), not in any hot loop.
  double max_overlap_ratio() const {
    if (!list_valid_) return 0.0;
    const double* x = p_.template data<field::Position>();
    const double* rad = p_.template data<field::Radius>();
    const std::uint32_t* off = list_.offsets();
    const std::uint32_t* nb = list_.neighbors();
    const std::uint8_t* img = list_.images();
    const auto& sh = list_.shifts();
    return pmax("lesdem::dem::max_overlap", 0, static_cast<std::ptrdiff_t>(p_.size()), 0.0, [&](std::ptrdiff_t ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      double worst = 0.0;
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nb[k];
        const double ov = rad[i] + rad[j] - (xi - Eigen::Map<const Vec3>(x + 3 * j) + sh[img[k]]).norm();
        worst = std::max(worst, ov / (rad[i] + rad[j]));
      }
      for (const auto& w : cfg_.walls) {
        const double ov = rad[i] - (xi - w.point).dot(w.normal);
        worst = std::max(worst, ov / (2.0 * rad[i]));
      }
      return worst;
    });
  }

 private:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  int threads() const { return p_.size() < cfg_.parallel_threshold ? 1 : std::max(1, max_threads()); }
  template <class K>
  void pfor(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, K&& k) const {
    if (threads() == 1) {
      for (std::ptrdiff_t i = b; i < e; ++i) k(i);
    } else {
      lesdem::parallel_for(label, b, e, std::forward<K>(k));
    }
  }
  template <class T, class K>
  T preduce(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, T init, K&& k) const {
    if (threads() == 1) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc += k(i);
      return acc;
    }
    return lesdem::parallel_reduce<T>(label, b, e, init, std::forward<K>(k));
  }
  template <class T, class K>
  T pmax(std::string_view label, std::ptrdiff_t b, std::ptrdiff_t e, T init, K&& k) const {
    if (threads() == 1) {
      T acc = init;
      for (std::ptrdiff_t i = b; i < e; ++i) acc = std::max(acc, k(i));
      return acc;
    }
    return lesdem::parallel_max<T>(label, b, e, init, std::forward<K>(k));
  }

  template <class External>
  void add_external_forces(External& ext) {
    if constexpr (External::has_force) {
      double* F = p_.template data<field::Force>();
      pfor("lesdem::dem::external_force", 0, static_cast<std::ptrdiff_t>(p_.size()), [&](std::ptrdiff_t i) {
        const Vec3 f = ext.force(static_cast<std::size_t>(i));
        for (int d = 0; d < 3; ++d) F[3 * i + d] += f[d];
      });
    } else {
      (void)ext;
    }
  }

  /// Half kick of h seconds: v += h a (drag implicit), w += h T / I.
  template <class External>
  void kick(double h, External& ext) {
    double* v = p_.template data<field::Velocity>();
    const double* F = p_.template data<field::Force>();
    const double* m = p_.template data<field::Mass>();
    const Vec3 g = cfg_.gravity;
    pfor("lesdem::dem::kick", 0, static_cast<std::ptrdiff_t>(p_.size()), [&](std::ptrdiff_t ii) {
      const auto i = static_cast<std::size_t>(ii);
      // Scalar components, no Vec3 temporaries: GCC spills those to the stack in pieces and
      // reloads them across the pieces (a failed store forward stalls every grain).
      double me = m[i], inv_m = 1.0 / me, gs = 1.0;
      if constexpr (External::has_added_mass) {
        me = ext.effective_mass(i);
        inv_m = 1.0 / me, gs = m[i] * inv_m;
      }
      double* vi = v + 3 * i;
      double a[3];
      for (int d = 0; d < 3; ++d) a[d] = F[3 * i + d] * inv_m + gs * g[d];
      if constexpr (External::has_drag) {
        const double k = ext.drag_rate(i);
        const Vec3 u = ext.drag_velocity(i);
        const double c = 1.0 / (1.0 + h * k), to_impulse = h * k * me;
        Vec3 j;
        for (int d = 0; d < 3; ++d) {
          const double vn = (vi[d] + h * (a[d] + k * u[d])) * c;
          j[d] = to_impulse * (u[d] - vn);
          vi[d] = vn;
        }
        ext.add_drag_impulse(i, j);
      } else {
        for (int d = 0; d < 3; ++d) vi[d] += h * a[d];
      }
      if constexpr (has_rotation) {
        double* w = p_.template data<field::Omega>();
        const double* T = p_.template data<field::Torque>();
        const double* I = p_.template data<field::Inertia>();
        const double s = h / I[i];
        for (int d = 0; d < 3; ++d) w[3 * i + d] += s * T[3 * i + d];
      }
    });
  }

  /// x += dt v; returns the largest squared displacement since the last neighbour build.
  double drift(double dt) {
    double* x = p_.template data<field::Position>();
    const double* v = p_.template data<field::Velocity>();
    const double* x0 = x_ref_.data();
    return pmax("lesdem::dem::drift", 0, static_cast<std::ptrdiff_t>(p_.size()), 0.0, [&](std::ptrdiff_t i) {
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        x[3 * i + d] += dt * v[3 * i + d];
        const double u = x[3 * i + d] - x0[3 * i + d];
        d2 += u * u;
      }
      return d2;
    });
  }

  /// Touching pairs found by a scan of the list, then evaluated by one vectorised loop and
  /// added to the grains by a scalar one. In a dense bed about half the entries touch, at
  /// random: the scan is branch-free (every entry is written to the next slot, which only
  /// advances when it touches) because a mispredicted branch per entry cost more than the law.
  struct PairBatch {
    static constexpr int capacity = 64;
    alignas(64) std::uint32_t i[capacity], j[capacity], k[capacity];
    alignas(64) double d[3][capacity], r2[capacity];
    alignas(64) double f[3][capacity], ti[3][capacity], tj[3][capacity];
    history_type h[capacity];  // copied in and out by the scalar passes, so that the
                                   // vectorised loop sees plain strided members
  };

  /// Contact forces of list rows [b, e) added to F (and torques to T); nc += touching pairs.
  void pair_rows(std::size_t b, std::size_t e, double* F, double* T, std::size_t& nc) {
    const double* x = p_.template data<field::Position>();
    const double* rad = p_.template data<field::Radius>();
    const std::uint32_t* off = list_.offsets();
    const std::uint32_t* nb = list_.neighbors();
    const std::uint8_t* img = list_.images();
    const auto& sh = list_.shifts();
    [[maybe_unused]] history_type* hist = nullptr;
    if constexpr (has_history) hist = hist_.data();
    PairBatch batch;
    int q = 0;
    std::size_t count = 0;
    for (std::size_t i = b; i < e; ++i) {
      const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2], ri = rad[i];
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nb[k];
        const Vec3& s = sh[img[k]];
        const double d0 = xi0 - x[3 * j] + s[0], d1 = xi1 - x[3 * j + 1] + s[1], d2 = xi2 - x[3 * j + 2] + s[2];
        const double r2 = d0 * d0 + d1 * d1 + d2 * d2, rs = ri + rad[j];
        batch.i[q] = static_cast<std::uint32_t>(i), batch.j[q] = static_cast<std::uint32_t>(j), batch.k[q] = k;
        batch.d[0][q] = d0, batch.d[1][q] = d1, batch.d[2][q] = d2, batch.r2[q] = r2;
        if constexpr (has_history) {  // a pair that does not touch forgets; one that does
          batch.h[q] = hist[k];       // gets its history back from the batch
          hist[k].reset();
        }
        q += r2 < rs * rs;
        if (q == PairBatch::capacity) {
          evaluate_batch(batch, q);
          scatter_batch(batch, q, F, T);
          count += static_cast<std::size_t>(q);
          q = 0;
        }
      }
    }
    if (q > 0) {
      evaluate_batch(batch, q);
      scatter_batch(batch, q, F, T);
      count += static_cast<std::size_t>(q);
    }
    nc += count;
  }

  /// The law on the batch's m touching pairs: force on i (j gets minus it) and both torques.
  void evaluate_batch(PairBatch& bt, int m) {
    const double* v = p_.template data<field::Velocity>();
    const double* rad = p_.template data<field::Radius>();
    const double* mass = p_.template data<field::Mass>();
    [[maybe_unused]] const double* w = nullptr;
    [[maybe_unused]] const double* inertia = nullptr;
    if constexpr (has_rotation) {
      w = p_.template data<field::Omega>();
      inertia = p_.template data<field::Inertia>();
    }
    const Contact law = law_;
    [[maybe_unused]] const Rolling rolling = rolling_;
    const double dt = dt_;
    LESDEM_SIMD
    for (int q = 0; q < m; ++q) {
      const std::size_t i = bt.i[q], j = bt.j[q];
      const double dist = std::sqrt(bt.r2[q]), inv = 1.0 / dist;
      const double ri = rad[i], rj = rad[j], rs = ri + rj, mi = mass[i], mj = mass[j];
      // Vectors are filled coefficient by coefficient: a whole Eigen object copy in this
      // loop stops GCC from vectorising it.
      ContactPoint cp;
      for (int c = 0; c < 3; ++c) cp.normal[c] = bt.d[c][q] * inv;
      cp.overlap = rs - dist;
      cp.r_eff = ri * rj / rs;
      cp.m_eff = mi * mj / (mi + mj);
      cp.dt = dt;
      const Vec3& n = cp.normal;
      Vec3 vr;
      for (int c = 0; c < 3; ++c) vr[c] = v[3 * i + c] - v[3 * j + c];
      cp.vn = vr.dot(n);
      [[maybe_unused]] double ai = 0.0, aj = 0.0;
      [[maybe_unused]] Vec3 wi, wj;
      if constexpr (has_rotation) {
        ai = ri - 0.5 * cp.overlap, aj = rj - 0.5 * cp.overlap;
        for (int c = 0; c < 3; ++c) wi[c] = w[3 * i + c], wj[c] = w[3 * j + c];
        vr -= (ai * wi + aj * wj).cross(n);
      }
      cp.vt = vr - vr.dot(n) * n;
      const ContactForce cf = law.force(cp, bt.h[q]);
      for (int c = 0; c < 3; ++c) bt.f[c][q] = cf.fn * n[c] + cf.ft[c];
      if constexpr (has_rotation) {
        const Vec3 nxft = n.cross(cf.ft);
        Vec3 tqi = -ai * nxft, tqj = -aj * nxft;
        if constexpr (Rolling::enabled) {
          const Vec3 tr = rolling.torque(cp, cf.fn, wi - wj, 1.0 / inertia[i] + 1.0 / inertia[j]);
          tqi += tr, tqj -= tr;
        }
        for (int c = 0; c < 3; ++c) bt.ti[c][q] = tqi[c], bt.tj[c][q] = tqj[c];
      }
    }
  }

  /// Adds the batch's forces and torques to both grains of each pair, in list order, and
  /// puts the updated histories back.
  void scatter_batch(const PairBatch& bt, int m, double* F, double* T) {
    for (int q = 0; q < m; ++q) {
      const std::size_t i = bt.i[q], j = bt.j[q];
      if constexpr (has_history) hist_[bt.k[q]] = bt.h[q];
      for (int c = 0; c < 3; ++c) F[3 * i + c] += bt.f[c][q], F[3 * j + c] -= bt.f[c][q];
      if constexpr (has_rotation)
        for (int c = 0; c < 3; ++c) T[3 * i + c] += bt.ti[c][q], T[3 * j + c] += bt.tj[c][q];
    }
  }

  void wall_contacts(std::size_t wi_, double* F, double* T) {
    const PlaneWall wall = cfg_.walls[wi_];
    const std::size_t nw = cfg_.walls.size();
    const auto& cand = wall_cand_[wi_];
    const double* x = p_.template data<field::Position>();
    const double* v = p_.template data<field::Velocity>();
    const double* rad = p_.template data<field::Radius>();
    const double* mass = p_.template data<field::Mass>();
    const Contact law = law_;
    const double dt = dt_;
    pfor("lesdem::dem::wall_contact", 0, static_cast<std::ptrdiff_t>(cand.size()), [&](std::ptrdiff_t c) {
      const std::size_t i = cand[static_cast<std::size_t>(c)];
      const Vec3 xi(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      const double dist = (xi - wall.point).dot(wall.normal), ri = rad[i];
      history_type local{};
      history_type& h = [&]() -> history_type& {
        if constexpr (has_history) return wall_hist_[i * nw + wi_]; else return local;
      }();
      if (dist >= ri) {
        h.reset();
        return;
      }
      ContactPoint cp;
      cp.normal = wall.normal;
      cp.overlap = ri - dist;
      cp.r_eff = ri;
      cp.m_eff = mass[i];
      cp.dt = dt;
      cp.wall = true;
      const Vec3& n = cp.normal;
      Vec3 vr = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]) - wall.velocity;
      cp.vn = vr.dot(n);
      [[maybe_unused]] double a = 0.0;
      [[maybe_unused]] Vec3 wi;
      if constexpr (has_rotation) {
        const double* w = p_.template data<field::Omega>();
        wi = Eigen::Map<const Vec3>(w + 3 * i);
        a = ri - 0.5 * cp.overlap;
        vr -= a * wi.cross(n);
      }
      cp.vt = vr - vr.dot(n) * n;
      const ContactForce cf = law.force(cp, h);
      Eigen::Map<Vec3>(F + 3 * i) += cf.fn * n + cf.ft;
      if constexpr (has_rotation) {
        Vec3 tq = -a * n.cross(cf.ft);
        if constexpr (Rolling::enabled) tq += rolling_.torque(cp, cf.fn, wi, 1.0 / p_.template data<field::Inertia>()[i]);
        Eigen::Map<Vec3>(T + 3 * i) += tq;
      }
    });
  }

  /// Rebuilds list, wall candidates and carries histories. new_to_old maps current indices to
  /// the indices the old list used (nullptr: same indices, grains past the old size are new).
  void rebuild(const std::vector<std::size_t>* new_to_old) {
    const std::size_t n = p_.size();
    double* x = p_.template data<field::Position>();
    const double* rad = p_.template data<field::Radius>();
    if (skin_ <= 0.0) {
      double rmax = 0.0;
      for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, rad[i]);
      skin_ = cfg_.skin > 0.0 ? cfg_.skin : 0.4 * rmax;
    }
    const Domain& dom = cfg_.domain;
    for (int d = 0; d < 3; ++d) {
      if (!dom.periodic[static_cast<std::size_t>(d)]) continue;
      const double lo = dom.lo[d], len = dom.hi[d] - dom.lo[d];
      for (std::size_t i = 0; i < n; ++i) {
        double& xd = x[3 * i + d];
        if (xd < lo || xd >= lo + len) {
          xd -= len * std::floor((xd - lo) / len);
          if (xd >= lo + len) xd = lo;
        }
      }
    }
    const std::size_t old_n = list_.size();
    std::vector<std::uint32_t> old_off, old_nbr;
    std::vector<history_type> old_hist;
    if constexpr (has_history) {
      if (old_n > 0) {
        old_off.assign(list_.offsets(), list_.offsets() + old_n + 1);
        old_nbr.assign(list_.neighbors(), list_.neighbors() + list_.num_pairs());
        old_hist.swap(hist_);
      }
    }
    list_.build(x, rad, n, dom, skin_, threads() > 1);
    if constexpr (has_history) {
      hist_.assign(list_.num_pairs(), history_type{});
      if (!old_off.empty()) {
        const std::uint32_t* off = list_.offsets();
        const std::uint32_t* nb = list_.neighbors();
        const std::uint8_t* img = list_.images();
        const auto& sh = list_.shifts();
        auto old_index = [&](std::size_t i) -> std::size_t {
          if (new_to_old) return (*new_to_old)[i];
          return i < old_n ? i : npos;
        };
        pfor("lesdem::dem::history_carry", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t ii) {
          const auto i = static_cast<std::size_t>(ii);
          const std::size_t oi = old_index(i);
          if (oi == npos) return;
          for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            const Vec3 d = Eigen::Map<const Vec3>(x + 3 * i) - Eigen::Map<const Vec3>(x + 3 * j) + sh[img[k]];
            const double rs = rad[i] + rad[j];
            if (d.squaredNorm() >= rs * rs) continue;  // not touching: no history to carry
            const std::size_t oj = old_index(j);
            if (oj == npos) continue;
            bool found = false;
            for (std::uint32_t q = old_off[oi]; q < old_off[oi + 1]; ++q)
              if (old_nbr[q] == oj) { hist_[k] = old_hist[q]; found = true; break; }
            if (!found)
              for (std::uint32_t q = old_off[oj]; q < old_off[oj + 1]; ++q)
                if (old_nbr[q] == oi) { hist_[k] = old_hist[q].flipped(); break; }
          }
        });
      }
    }
    // Wall candidates: grains within r + skin of a wall cannot reach it before the next build.
    wall_cand_.assign(cfg_.walls.size(), {});
    for (std::size_t w = 0; w < cfg_.walls.size(); ++w) {
      const PlaneWall& wall = cfg_.walls[w];
      for (std::size_t i = 0; i < n; ++i) {
        const double dist = (Eigen::Map<const Vec3>(x + 3 * i) - wall.point).dot(wall.normal);
        if (dist < rad[i] + skin_) wall_cand_[w].push_back(static_cast<std::uint32_t>(i));
        else if constexpr (has_history) wall_hist_[i * cfg_.walls.size() + w].reset();
      }
    }
    x_ref_.assign(x, x + 3 * n);
    list_valid_ = true;
    ++rebuilds_;
  }

  /// Outflow removal and periodic Morton re-sort (the only places indices change).
  void end_of_step() {
    const std::size_t n = p_.size();
    const double* x = p_.template data<field::Position>();
    bool remove = false;
    const int ax = cfg_.outflow.axis;
    const double face = cfg_.outflow.position;
    if (cfg_.outflow.enabled)
      remove = preduce("lesdem::dem::outflow_count", 0, static_cast<std::ptrdiff_t>(n), 0LL,
                               [&](std::ptrdiff_t i) { return x[3 * i + ax] > face ? 1LL : 0LL; }) > 0;
    const bool sort = cfg_.resort_interval > 0 && steps_ - last_sort_ >= cfg_.resort_interval;
    if (!remove && !sort) return;
    std::vector<std::size_t> new_to_old;
    new_to_old.reserve(n);
    const std::uint64_t* gid = p_.template data<field::GlobalId>();
    const double* m = p_.template data<field::Mass>();
    for (std::size_t i = 0; i < n; ++i) {
      if (remove && x[3 * i + ax] > face) {
        outflow_.ids.push_back(gid[i]);
        outflow_.masses.push_back(m[i]);
        outflow_.times.push_back(time_);
      } else {
        new_to_old.push_back(i);
      }
    }
    if (sort) {
      std::vector<std::pair<std::uint64_t, std::uint64_t>> key(n);
      for (std::size_t i : new_to_old) key[i] = {list_.morton_key(x + 3 * i), gid[i]};
      std::sort(new_to_old.begin(), new_to_old.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
      last_sort_ = steps_;
    }
    p_.permute(new_to_old);
    if constexpr (has_history) {
      const std::size_t nw = cfg_.walls.size();
      std::vector<history_type> wh(new_to_old.size() * nw);
      for (std::size_t k = 0; k < new_to_old.size(); ++k)
        for (std::size_t w = 0; w < nw; ++w) wh[k * nw + w] = wall_hist_[new_to_old[k] * nw + w];
      wall_hist_.swap(wh);
    }
    x_ref_.resize(3 * p_.size());
    rebuild(&new_to_old);
    perm_ = std::move(new_to_old);
    reordered_ = true;
    crit_valid_ = crit_valid_ && !remove;
  }

  Contact law_;
  [[no_unique_address]] Rolling rolling_;
  SystemConfig cfg_;
  particles_type p_;
  NeighborList list_;
  std::vector<history_type> hist_, wall_hist_;
  std::vector<std::vector<std::uint32_t>> wall_cand_;
  std::vector<double> x_ref_;
  std::vector<std::vector<double>> fbuf_, tbuf_;
  std::vector<std::pair<std::size_t, std::size_t>> range_;
  OutflowRecord outflow_;
  std::vector<std::size_t> perm_;
  double time_ = 0.0, dt_ = 0.0, skin_ = 0.0;
  mutable double crit_ = 0.0;
  mutable bool crit_valid_ = false;
  long long steps_ = 0, rebuilds_ = 0, last_sort_ = 0;
  std::size_t contacts_ = 0;
  bool list_valid_ = false, forces_valid_ = false, reordered_ = false;
};

}  // namespace lesdem::dem
