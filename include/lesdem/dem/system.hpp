// SPDX-License-Identifier: MIT
// System<Contact, Rolling, Rotation>: a complete DEM scene. Owns the grains (SoA), the
// Verlet list and per-contact histories, the walls and the outflow face, and advances
// everything with velocity Verlet. The outside world (a fluid) acts through an
// ExternalForcing hook that is compiled out when absent. The passes it is made of live in
// their own headers: the contact pass (contact_pass.hpp), walls (wall_contacts.hpp), the
// history carry across rebuilds (history_carry.hpp), removals and re-sorts (reorder.hpp),
// the kick and drift (velocity_verlet.hpp), all on one pair geometry
// (detail/pair_geometry.hpp).
//
// Over MPI (a parallel::Mpi Comm with more than one rank) the periodic span is split into z
// slabs, the fluid's (slab_exchange.hpp): each rank owns the grains whose centres lie in its
// slab and stores copies of its neighbours' grains within a cut-off and a skin of its faces
// after them (ghosts). Its list holds every pair with a grain it owns; a pair with a ghost is
// evaluated on both ranks, each keeping the force on its own grain (no forces sent back).
// Rebuilds are global decisions; at each the grains migrate with their wall histories and
// their contacts' histories (slab_histories.hpp), and the ghosts are chosen anew; between
// rebuilds every step refreshes the ghosts' positions and velocities.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/contact_pass.hpp"
#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/detail/grain_store.hpp"
#include "lesdem/dem/detail/pair_geometry.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/external.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/history_carry.hpp"
#include "lesdem/dem/neighbor_list.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/dem/periodic_wrap.hpp"
#include "lesdem/dem/reorder.hpp"
#include "lesdem/dem/rolling/none.hpp"
#include "lesdem/dem/rolling/rolling_resistance.hpp"
#include "lesdem/dem/rotation.hpp"
#include "lesdem/dem/slab_exchange.hpp"
#include "lesdem/dem/slab_histories.hpp"
#include "lesdem/dem/sleeping.hpp"
#include "lesdem/dem/system_config.hpp"
#include "lesdem/dem/velocity_verlet.hpp"
#include "lesdem/dem/wall_contacts.hpp"
#include "lesdem/parallel/serial.hpp"

namespace lesdem::dem {

/// A DEM scene.
/// \tparam Contact  a ContactLaw (contact/hertz_mindlin.hpp, contact/linear_spring_dashpot.hpp)
/// \tparam Rolling  a RollingResistance (rolling::None default, rolling::ConstantTorque)
/// \tparam Rotation rotation::Free (default: grains have angular velocity) or rotation::None
/// \tparam Comm     parallel::Serial (default: one process) or parallel::Mpi (z slabs, see above)
/// Storage indices change when grains are removed or re-sorted (end of a step) and, over
/// several ranks, at every neighbour rebuild (migration): then reordered() is true and
/// permutation()[k] is the index grain k had before the step (OldIndex::none: it arrived from
/// another rank).
template <class Contact, class Rolling = rolling::None, class Rotation = rotation::Free, class Comm = parallel::Serial>
class System {
  static_assert(ContactLaw<Contact>, "lesdem::dem::System<Contact, ...>: Contact must model ContactLaw (see dem/contact/contact_law.hpp)");
  static_assert(RollingResistance<Rolling>, "lesdem::dem::System<..., Rolling, ...>: Rolling must model RollingResistance (see dem/rolling/rolling_resistance.hpp)");
  static_assert(RotationPolicy<Rotation>, "lesdem::dem::System<..., Rotation>: Rotation must be rotation::Free or rotation::None");
  static_assert(!Rolling::enabled || Rotation::enabled, "lesdem::dem::System: rolling resistance needs rotation::Free");
  static_assert(parallel::Communicator<Comm>, "lesdem::dem::System<..., Comm>: Comm must model parallel::Communicator (parallel::Serial or parallel::Mpi)");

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
  using comm_type = Comm;  ///< the communicator policy
  /// What add_grain returns for a grain another rank owns.
  static constexpr std::size_t not_stored = std::numeric_limits<std::size_t>::max();

  /// A scene with no grains yet. Throws lesdem::Error on an invalid law, rolling policy or
  /// configuration (each parameter named with its accepted range).
  /// \param law contact law (validated here)  \param cfg domain, walls, outflow, gravity, ...
  /// \param rolling rolling-resistance policy (validated here)
  /// \param comm the ranks (more than one: the span is split in z slabs; z must be periodic
  ///   from 0, and sleeping is not available)
  /// \param slab_planes planes the span is split by, as the fluid's are (z_slab.hpp); 0: one
  ///   per rank, equal slabs
  explicit System(Contact law = {}, SystemConfig cfg = {}, Rolling rolling = {}, Comm comm = {}, int slab_planes = 0)
      : law_(law.validated()), rolling_(rolling.validated()), cfg_(std::move(cfg)), comm_(comm) {
    cfg_.domain.validate();
    for (auto& w : cfg_.walls) w = w.validated();
    if (cfg_.outflow.enabled) {
      require_in_range("dem.outflow.axis", cfg_.outflow.axis, 0, 2);
      if (cfg_.domain.periodic[static_cast<std::size_t>(cfg_.outflow.axis)])
        throw Error("dem.outflow.axis", std::to_string(cfg_.outflow.axis), "an axis that is not periodic");
      require_finite("dem.outflow.position", cfg_.outflow.position);
    }
    require_finite_gravity(cfg_.gravity);
    require_non_negative("dem.skin", cfg_.skin);
    require_at_least("dem.resort_interval", cfg_.resort_interval, 0);
    require_in_range("dem.dt_safety", cfg_.dt_safety, 0.0, 1.0, {false, true});
    cfg_.sleep = cfg_.sleep.validated();
    sleep_.configure(cfg_.sleep, 0);
    if (comm_.size() > 1) configure_slabs(slab_planes);
  }

  particles_type& particles() { return p_; }              ///< the grains (storage order)
  const particles_type& particles() const { return p_; }  ///< the grains (storage order)
  /// Grains stored (over several ranks: owned by this rank; the ghosts are stored after them
  /// in particles(), at [size(), particles().size())).
  std::size_t size() const { return owned(); }
  const comm_type& comm() const { return comm_; }  ///< the ranks
  /// The z slab whose grains this rank owns (the whole span on one rank).
  const GrainSlab& slab() const { return slab_; }
  /// Ghost grains stored after the owned ones (0 on one rank).
  std::size_t ghost_count() const { return p_.size() - owned(); }
  /// Over z slabs: with `on`, neighbour rebuilds keep every rank's grains where they are
  /// (no migration; the ghost width grows by the farthest a grain has gone past its slab)
  /// until migrate_now(), so that storage indices change only at the end of a step, as on
  /// one rank: a coupling interval's per-grain state stays valid. Collective. No effect on one rank.
  void defer_migration(bool on) { defer_migration_ = on; }
  /// Over z slabs: migrates now (a rebuild) if any grain of any rank lies outside its slab;
  /// then reordered() and permutation() tell the new order. Collective; nothing on one rank.
  void migrate_now() {
    if (!split_) return;
    std::int64_t outside = 0;
    const double* x = p_.template data<field::Position>();
    for (std::size_t i = 0; i < n_own_ && !outside; ++i) outside = !slab_.owns(x[3 * i + 2]);
    if (comm_.max(outside) == 0) return;
    reordered_ = false;
    const bool held = defer_migration_;
    defer_migration_ = false;
    rebuild(nullptr);
    defer_migration_ = held;
  }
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
  /// Turns sleeping grains on or off between steps (validated: throws lesdem::Error, nothing
  /// changed); turning it off wakes every grain.
  void set_sleeping(const Sleeping& s) {
    if (distributed_ && s.enabled) throw Error("dem.sleep.enabled", "true", "false over several ranks (sleeping grains are not distributed)");
    cfg_.sleep = s.validated();
    sleep_.configure(cfg_.sleep, p_.size());
  }
  /// Grains asleep now (0 when sleeping is off).
  std::size_t sleeping_count() const { return sleep_.enabled() ? sleep_.sleeping() : 0; }
  /// What the last sleep check counted (sleeping.hpp), for choosing thresholds.
  const SleepCheckStats& sleep_check_stats() const { return sleep_.last_check(); }
  /// 1 per sleeping grain (storage order), or null when sleeping is off.
  const std::uint8_t* asleep() const { return sleep_.asleep(); }
  /// Sets gravity, m/s^2 (e.g. buoyant weight); throws lesdem::Error for a NaN or infinite component.
  void set_gravity(const Vec3& g) {
    require_finite_gravity(g);
    cfg_.gravity = g;
  }
  /// Verlet skin in use, m (fixed at the first neighbour build).
  double skin() const { return skin_; }
  long long rebuild_count() const { return rebuilds_; }  ///< neighbour-list builds so far
  /// Wall time spent in neighbour rebuilds (moves, re-sorts, removals), s; not part of a
  /// checkpoint (it restarts at 0 in a resumed run).
  double rebuild_seconds() const { return rebuild_seconds_; }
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
    for (int d = 0; d < 3; ++d) require_finite("dem.grain.omega", omega[d]);
    if (const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; !(m > 0.0) || !std::isfinite(m))
      throw Error("dem.grain.radius", lesdem::detail::to_text(radius),
                  "a radius whose mass 4/3 pi density r^3 (density " + lesdem::detail::to_text(density) + ") is > 0 and finite");
    if (distributed_) {
      // Every rank adds every grain of the scene in the same order, so that the global ids are
      // the serial ones; the rank whose slab holds the centre keeps it.
      list_valid_ = false, crit_valid_ = false;
      if (!slab_.holds() || !slab_.owns(wrapped_z(x[2], slab_.lz))) {
        p_.skip_global_id();
        return not_stored;
      }
      drop_ghosts();
    }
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
    if (distributed_) n_own_ = p_.size();
    if constexpr (has_history) wall_hist_.resize(p_.size() * cfg_.walls.size());
    x_ref_.resize(3 * p_.size());
    sleep_.resize(p_.size());
    list_valid_ = false;
    crit_valid_ = false;
    return i;
  }

  /// Largest safe time step: dt_safety x the smallest critical time of the law over grains, s.
  /// Collective over several ranks when grains or the law changed since the last call.
  double stable_dt() const {
    if (!crit_valid_) {
      double c = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < p_.size(); ++i) {
        const double r = p_.template get<field::Radius>(i), m = p_.template get<field::Mass>(i);
        c = std::min(c, static_cast<double>(law_.critical_time({r, m / (4.0 / 3.0 * std::numbers::pi * r * r * r), 1.0})));
      }
      if (distributed_) c = -comm_.max(-c);  // the smallest over ranks (every rank steps alike)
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
    if (p_.empty() && !distributed_) {
      time_ += dt, ++steps_;
      return;
    }
    if (!forces_valid_) {  // first step: forces at the initial state
      if (!list_valid_) rebuild(nullptr);
      compute_forces();
      add_external_forces(ext);
      forces_valid_ = true;
    }
    const std::uint8_t* frozen = sleep_.asleep();  // null unless sleeping is on
    const bool check = sleep_.due(steps_ + 1);     // a sleep check after this step
    const DriftExtent moved = kick_and_drift<has_rotation>(0.5 * dt, dt, kick_columns(), p_.template data<field::Position>(), x_ref_.data(),
                                                          cfg_.gravity, ext, cfg_.outflow.enabled ? cfg_.outflow.axis : -1, loops(), frozen);
    const double disp2 = distributed_ ? comm_.max(moved.disp2) : moved.disp2;  // a rebuild is every rank's
    if (!list_valid_ || 4.0 * disp2 > skin_ * skin_) rebuild(nullptr);
    else if (split_) update_ghosts(p_, n_own_, ghost_plan_, slab_, comm_);
    compute_forces(check);  // a check's step evaluates every pair: the sleepers' net forces
    force_and_half_kick<has_rotation>(0.5 * dt, kick_columns(), cfg_.gravity, ext, loops(), frozen, check ? sleep_.load() : nullptr);
    time_ += dt;
    ++steps_;
    if (check) check_sleep();
    bool remove = cfg_.outflow.enabled && moved.lead > cfg_.outflow.position;
    if (distributed_) remove = parallel::any_rank(comm_, remove);  // its rebuild is every rank's
    end_of_step(remove);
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
    sleep_.save(w, prefix);
    if (split_) {
      std::vector<std::int64_t> sl{comm_.size(), comm_.rank(), slab_.nz_total, static_cast<std::int64_t>(n_own_),
                                   static_cast<std::int64_t>(list_owned_), static_cast<std::int64_t>(ghost_plan_.from_prev),
                                   static_cast<std::int64_t>(ghost_plan_.from_next)};
      w.put(prefix + "slab", sl);
      w.put(prefix + "slab.ghosts_down", std::vector<std::int64_t>(ghost_plan_.down.begin(), ghost_plan_.down.end()));
      w.put(prefix + "slab.ghosts_up", std::vector<std::int64_t>(ghost_plan_.up.begin(), ghost_plan_.up.end()));
      w.put(prefix + "slab.shifts", std::vector<double>{ghost_plan_.shift_down, ghost_plan_.shift_up});
      w.put(prefix + "slab.list_ids", list_gids_);
    }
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
    sleep_.load(r, prefix, p_.size());
    if (split_) {
      const auto sl = r.template get_vector<std::int64_t>(prefix + "slab");
      if (sl.size() != 7) throw Error("checkpoint record " + prefix + "slab", std::to_string(sl.size()) + " values", "7");
      if (sl[0] != comm_.size() || sl[1] != comm_.rank() || sl[2] != slab_.nz_total)
        throw Error("checkpoint " + prefix + "slab (ranks, rank, planes)",
                    std::to_string(sl[0]) + ", " + std::to_string(sl[1]) + ", " + std::to_string(sl[2]),
                    std::to_string(comm_.size()) + ", " + std::to_string(comm_.rank()) + ", " + std::to_string(slab_.nz_total) +
                        " (a distributed state resumes at the rank count and slabs it was written with)");
      n_own_ = static_cast<std::size_t>(sl[3]), list_owned_ = static_cast<std::size_t>(sl[4]);
      ghost_plan_.from_prev = static_cast<std::size_t>(sl[5]), ghost_plan_.from_next = static_cast<std::size_t>(sl[6]);
      const auto down = r.template get_vector<std::int64_t>(prefix + "slab.ghosts_down");
      const auto up = r.template get_vector<std::int64_t>(prefix + "slab.ghosts_up");
      const auto sh = r.template get_vector<double>(prefix + "slab.shifts");
      if (sh.size() != 2) throw Error("checkpoint record " + prefix + "slab.shifts", std::to_string(sh.size()) + " values", "2");
      ghost_plan_.down.assign(down.begin(), down.end()), ghost_plan_.up.assign(up.begin(), up.end());
      ghost_plan_.shift_down = sh[0], ghost_plan_.shift_up = sh[1];
      list_gids_ = r.template get_vector<std::uint64_t>(prefix + "slab.list_ids");
      if (n_own_ + ghost_plan_.ghosts() != p_.size())
        throw Error("checkpoint " + prefix + "slab grains", std::to_string(p_.size()), std::to_string(n_own_ + ghost_plan_.ghosts()) + " (owned and ghosts)");
    } else if (distributed_ && r.contains(prefix + "slab")) {
      throw Error("checkpoint " + prefix + "slab", "a state split over ranks", "one holder's state (the rank count it was written with)");
    }
    crit_valid_ = false;
    reordered_ = false;
  }

  /// Evaluates all contact forces and torques at the current state (no external forces),
  /// sleepers' pairs included. Public for benchmarks and diagnostics.
  void compute_forces() { compute_forces(true); }

  /// Rebuilds the neighbour list now (also done automatically when needed).
  void rebuild_neighbors() { rebuild(nullptr); }

  /// Translational + rotational kinetic energy, J (of every rank's grains: collective over
  /// several ranks).
  double kinetic_energy() const {
    const double* v = p_.template data<field::Velocity>();
    const double* m = p_.template data<field::Mass>();
    const double e = loops().sum("lesdem::dem::kinetic_energy", 0, static_cast<std::ptrdiff_t>(owned()), 0.0, [&](std::ptrdiff_t i) {
      double e = 0.5 * m[i] * (v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
      if constexpr (has_rotation) {
        const double* w = p_.template data<field::Omega>();
        const double* I = p_.template data<field::Inertia>();
        e += 0.5 * I[i] * (w[3 * i] * w[3 * i] + w[3 * i + 1] * w[3 * i + 1] + w[3 * i + 2] * w[3 * i + 2]);
      }
      return e;
    });
    return distributed_ ? comm_.sum(e) : e;
  }
  /// Largest grain speed, m/s (collective over several ranks, like kinetic_energy).
  double max_speed() const {
    const double* v = p_.template data<field::Velocity>();
    const double v2 = loops().max("lesdem::dem::max_speed", 0, static_cast<std::ptrdiff_t>(owned()), 0.0, [&](std::ptrdiff_t i) {
      return v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2];
    });
    return std::sqrt(distributed_ ? comm_.max(v2) : v2);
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
    return loops().max("lesdem::dem::max_overlap", 0, static_cast<std::ptrdiff_t>(owned()), 0.0, [&](std::ptrdiff_t ii) {
      const auto i = static_cast<std::size_t>(ii);
      double worst = 0.0;
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nb[k];
        const double ov = rad[i] + rad[j] - std::sqrt(detail::separation(x, i, j, sh[img[k]]).r2);
        worst = std::max(worst, ov / (rad[i] + rad[j]));
      }
      for (const auto& w : cfg_.walls) {
        const double ov = rad[i] - wall_distance(w, x + 3 * i);
        worst = std::max(worst, ov / (2.0 * rad[i]));
      }
      return worst;
    });
  }

 private:
  static void require_finite_gravity(const Vec3& g) {
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(g[d])) throw Error("dem.gravity", lesdem::detail::to_text(g[d]), "finite");
  }
  int threads() const { return p_.size() < cfg_.parallel_threshold ? 1 : std::max(1, max_threads()); }
  std::size_t owned() const { return split_ ? n_own_ : p_.size(); }  // grains this rank advances
  detail::GrainLoops loops() const { return {threads()}; }
  GrainColumns columns() const {
    GrainColumns g;
    g.x = p_.template data<field::Position>();
    g.v = p_.template data<field::Velocity>();
    g.radius = p_.template data<field::Radius>();
    g.mass = p_.template data<field::Mass>();
    if constexpr (has_rotation) {
      g.omega = p_.template data<field::Omega>();
      g.inertia = p_.template data<field::Inertia>();
    }
    g.n = p_.size();
    return g;
  }

  template <class External>
  void add_external_forces(External& ext) {
    dem::add_external_forces(ext, p_.template data<field::Force>(), owned(), loops());
  }

  KickColumns kick_columns() {
    KickColumns c;
    c.v = p_.template data<field::Velocity>();
    c.force = p_.template data<field::Force>();
    c.mass = p_.template data<field::Mass>();
    if constexpr (has_rotation) {
      c.omega = p_.template data<field::Omega>();
      c.torque = p_.template data<field::Torque>();
      c.inertia = p_.template data<field::Inertia>();
    }
    c.n = owned();
    return c;
  }
  GrainColumns owned_columns() const {
    GrainColumns g = columns();
    g.n = owned();
    return g;
  }

  /// The contact and wall forces; all_pairs: also the pairs of two sleepers (a sleep
  /// check's step: their net forces; such a pair's history is unchanged, both grains at rest).
  void compute_forces(bool all_pairs) {
    if (!list_valid_) rebuild(nullptr);
    double* F = p_.template data<field::Force>();
    double* T = nullptr;
    if constexpr (has_rotation) T = p_.template data<field::Torque>();
    [[maybe_unused]] history_type* hist = nullptr;
    if constexpr (has_history) hist = hist_.data();
    const GrainColumns g = columns();
    if (sleep_.enabled() && !all_pairs)  // pairs of two sleepers are not evaluated
      contacts_ = contacts_pass_.run(g, sleep_.pairs(list_), list_.shifts(), hist, law_, rolling_, dt_, threads(), F, T);
    else
      contacts_ = contacts_pass_.run(g, list_, hist, law_, rolling_, dt_, threads(), F, T);
    [[maybe_unused]] history_type* wall_hist = nullptr;
    if constexpr (has_history) wall_hist = wall_hist_.data();
    const GrainColumns mine = owned_columns();  // a ghost's wall contact is its owner's
    for (std::size_t w = 0; w < cfg_.walls.size(); ++w)
      add_wall_contacts<has_rotation>(cfg_.walls, w, wall_cand_[w], mine, law_, rolling_, dt_, wall_hist, loops(), F, T);
  }

  /// Sleep and wake decisions (sleeping.hpp) at the current state.
  void check_sleep() {
    SleepCheckInputs in;
    in.x = p_.template data<field::Position>();
    in.v = p_.template data<field::Velocity>();
    if constexpr (has_rotation) in.omega = p_.template data<field::Omega>();
    in.radius = p_.template data<field::Radius>();
    in.mass = p_.template data<field::Mass>();
    in.n = p_.size();
    in.gravity = cfg_.gravity.norm();
    in.dt = dt_;
    sleep_.check(in, list_);
  }

  /// Rebuilds list, wall candidates and carries histories. new_to_old maps current indices to
  /// the indices the old list used (nullptr: same indices, grains past the old size are new).
  void rebuild(const std::vector<std::size_t>* new_to_old) {
    if (split_) return rebuild_slab(new_to_old);
    const double t0 = wall_seconds();
    const std::size_t n = p_.size();
    double* x = p_.template data<field::Position>();
    if (skin_ <= 0.0) skin_ = cfg_.skin > 0.0 ? cfg_.skin : 0.4 * largest_radius();
    wrap_periodic(cfg_.domain, x, n, loops());
    const std::size_t old_n = list_.size();
    // The old list kept as a member: its buffers (and, through the swap, hist_'s) are
    // reused from one rebuild to the next instead of allocated and faulted in anew.
    OldContacts<history_type>& old = old_contacts_;
    old.offsets.clear(), old.neighbors.clear(), old.history.clear();
    if constexpr (has_history) {
      if (old_n > 0) {
        old.offsets.assign(list_.offsets(), list_.offsets() + old_n + 1);
        old.neighbors.assign(list_.neighbors(), list_.neighbors() + list_.num_pairs());
        old.history.swap(hist_);
      }
    }
    list_.build(x, p_.template data<field::Radius>(), n, cfg_.domain, skin_, threads() > 1);
    const GrainColumns g = columns();
    if constexpr (has_history) {
      hist_.assign(list_.num_pairs(), history_type{});
      if (!old.empty()) carry_histories(list_, g, old, OldIndex{new_to_old, old_n}, loops(), hist_.data());
    }
    [[maybe_unused]] history_type* wall_hist = nullptr;
    if constexpr (has_history) wall_hist = wall_hist_.data();
    find_wall_candidates(cfg_.walls, g, skin_, wall_cand_, wall_hist, loops());
    x_ref_.assign(x, x + 3 * n);
    sleep_.invalidate_pairs();
    list_valid_ = true;
    ++rebuilds_;
    rebuild_seconds_ += wall_seconds() - t0;
  }

  /// The largest radius stored (over every rank's grains when distributed).
  double largest_radius() const {
    const double* rad = p_.template data<field::Radius>();
    double rmax = 0.0;
    for (std::size_t i = 0; i < owned(); ++i) rmax = std::max(rmax, rad[i]);
    return distributed_ ? comm_.max(rmax) : rmax;
  }

  /// Splits the span among the ranks (the constructor, over more than one rank).
  void configure_slabs(int planes) {
    distributed_ = true;
    const Domain& d = cfg_.domain;
    if (!d.periodic[2]) throw Error("dem.domain.periodic[2]", "false", "true over several ranks (the grains are split in z slabs of the periodic span)");
    if (d.lo.z() != 0.0) throw Error("dem.domain.lo[2]", lesdem::detail::to_text(d.lo.z()), "0 over several ranks (the slabs split [0, lz))");
    if (cfg_.sleep.enabled) throw Error("dem.sleep.enabled", "true", "false over several ranks (sleeping grains are not distributed)");
    if (planes == 0) planes = comm_.size();
    require_at_least("dem slab_planes", planes, 1);
    slab_ = grain_slab(planes, d.hi.z(), comm_);
    split_ = slab_.holders > 1;
    slab_domain_ = d;
    slab_domain_.periodic[2] = !split_;  // ghosts sit beyond the faces, shifted: no image in z
  }

  /// Drops the ghosts (before grains are added or the slabs' grains exchanged).
  void drop_ghosts() {
    if (!split_) return;
    p_.truncate(n_own_);
    ghost_plan_.forget();
  }

  /// A rebuild over z slabs: the grains migrate (with their wall histories and the histories
  /// of their contacts), the ghosts are chosen anew, the list is built over the owned rows,
  /// and every contact gets its history: from this rank's old list where one of its grains was
  /// owned here, else from the histories that arrived with its grain. Collective.
  void rebuild_slab(const std::vector<std::size_t>* new_to_old) {
    const double t0 = wall_seconds();
    const std::size_t nw = cfg_.walls.size();
    // Where the grains stood before the step: the order at this call, or before end_of_step's
    // permutation (new_to_old), by global id.
    SlabScratch& sc = slab_scratch_;
    auto& before = sc.before;
    before.clear();
    before.reserve(n_own_);
    for (std::size_t i = 0; i < n_own_; ++i) before.emplace(p_.template get<field::GlobalId>(i), new_to_old ? (*new_to_old)[i] : i);
    drop_ghosts();
    const double rmax = largest_radius();
    if (skin_ <= 0.0) skin_ = cfg_.skin > 0.0 ? cfg_.skin : 0.4 * rmax;
    double* x = p_.template data<field::Position>();
    wrap_periodic(slab_domain_, x, n_own_, loops());  // x and y; z is the migration's
    // Deferred: the grains stay (z unwrapped, continuous past the span's ends), and the
    // ghosts reach as far past the faces as the farthest grain has gone.
    double excursion = 0.0;
    if (defer_migration_) {
      for (std::size_t i = 0; i < n_own_; ++i)
        excursion = std::max({excursion, slab_.z_lo - x[3 * i + 2], x[3 * i + 2] - slab_.z_hi});
      excursion = comm_.max(excursion);
    } else {
      for (std::size_t i = 0; i < n_own_; ++i) x[3 * i + 2] = wrapped_z(x[3 * i + 2], slab_.lz);
    }
    // The leaving grains' contact histories, to the slab each enters.
    std::vector<double>&hist_down = sc.hist_down, &hist_up = sc.hist_up;
    hist_down.clear(), hist_up.clear();
    if constexpr (has_history) if (!defer_migration_) {
      auto& leaving = sc.leaving;
      leaving.clear();
      for (std::size_t i = 0; i < n_own_; ++i)
        if (const int side = side_of(slab_, x[3 * i + 2]); side != 0) leaving.emplace(p_.template get<field::GlobalId>(i), side);
      if (!leaving.empty() && list_.size() == list_gids_.size())
        pack_leaving_histories(list_, hist_.data(), list_gids_, leaving, hist_down, hist_up);
    }
    // Wall histories travel with their grains, as doubles.
    std::vector<double>& wall_rows = sc.wall_rows;
    wall_rows.clear();
    constexpr std::size_t hd = has_history ? sizeof(history_type) / sizeof(double) : 0;
    if constexpr (has_history) {
      detail::check_history_layout<history_type>();
      wall_rows.resize(wall_hist_.size() * hd);
      if (!wall_rows.empty()) std::memcpy(wall_rows.data(), static_cast<const void*>(wall_hist_.data()), wall_rows.size() * sizeof(double));
    }
    if (!defer_migration_) migrate(p_, slab_, comm_, GrainRows{has_history ? &wall_rows : nullptr, nw * hd}, sc.migration);
    n_own_ = p_.size();
    if constexpr (has_history) {
      wall_hist_.resize(n_own_ * nw);
      if (!wall_rows.empty()) std::memcpy(static_cast<void*>(wall_hist_.data()), wall_rows.data(), wall_rows.size() * sizeof(double));
    }
    [[maybe_unused]] ArrivedHistories<history_type>& arrived = sc.arrived;
    arrived.clear();
    if constexpr (has_history) if (!defer_migration_) {
      detail::swap_with_neighbours(slab_, comm_, hist_down, hist_up, sc.hist_prev, sc.hist_next, 400);
      arrived.add(sc.hist_prev);
      arrived.add(sc.hist_next);
      arrived.ready();
    }
    exchange_ghosts(p_, slab_, 2.0 * rmax + skin_ + excursion, comm_, ghost_scratch_, ghost_plan_);
    p_.append(ghost_scratch_);
    const std::size_t n = p_.size();
    x = p_.template data<field::Position>();
    // The old list's grains by global id: a grain's index there, or none.
    const std::size_t old_owned = list_owned_;
    OldContacts<history_type>& old = old_contacts_;
    old.offsets.clear(), old.neighbors.clear(), old.history.clear();
    std::vector<std::size_t>& to_old = sc.to_old;
    to_old.assign(n, OldIndex::none);
    if constexpr (has_history) {
      if (list_.size() > 0 && list_.size() == list_gids_.size()) {
        old.offsets.assign(list_.offsets(), list_.offsets() + list_.size() + 1);
        old.neighbors.assign(list_.neighbors(), list_.neighbors() + list_.num_pairs());
        old.history.swap(hist_);
        auto& old_index = sc.old_index;
        old_index.clear();
        old_index.reserve(list_gids_.size());
        for (std::size_t i = 0; i < list_gids_.size(); ++i) old_index.emplace(list_gids_[i], i);
        for (std::size_t i = 0; i < n; ++i)
          if (const auto it = old_index.find(p_.template get<field::GlobalId>(i)); it != old_index.end()) to_old[i] = it->second;
      }
    }
    list_.build(x, p_.template data<field::Radius>(), n, slab_domain_, skin_, threads() > 1, n_own_);
    const GrainColumns g = columns();
    if constexpr (has_history) {
      hist_.assign(list_.num_pairs(), history_type{});
      if (!old.empty()) carry_histories(list_, g, old, OldIndex{&to_old, 0}, loops(), hist_.data());
      if (!arrived.empty()) {  // pairs of which this rank owned neither grain at the last rebuild
        const std::uint32_t* off = list_.offsets();
        const std::uint32_t* nb = list_.neighbors();
        const std::uint8_t* img = list_.images();
        const std::uint64_t* gid = p_.template data<field::GlobalId>();
        auto was_mine = [&](std::size_t i) { return to_old[i] != OldIndex::none && to_old[i] < old_owned; };
        for (std::size_t i = 0; i < n_own_; ++i) {
          if (was_mine(i)) continue;
          for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            if (was_mine(j)) continue;
            const detail::Separation sep = detail::separation(x, i, j, list_.shifts()[img[k]]);
            if (detail::touching(sep.r2, g.radius[i] + g.radius[j])) arrived.find(gid[i], gid[j], hist_[k]);
          }
        }
      }
    }
    [[maybe_unused]] history_type* wall_hist = nullptr;
    if constexpr (has_history) wall_hist = wall_hist_.data();
    find_wall_candidates(cfg_.walls, owned_columns(), skin_, wall_cand_, wall_hist, loops());
    x_ref_.assign(x, x + 3 * n_own_);
    list_gids_.assign(p_.template data<field::GlobalId>(), p_.template data<field::GlobalId>() + n);
    list_owned_ = n_own_;
    // The storage order changed (a migration or end_of_step's removal and re-sort): each
    // grain's index before the step (composed with an earlier rebuild of the same step), or
    // none for a grain that arrived. A deferred rebuild keeps the order.
    if (!defer_migration_ || new_to_old) {
      std::vector<std::size_t>& perm = sc.perm;
      perm.assign(n_own_, OldIndex::none);
      for (std::size_t i = 0; i < n_own_; ++i)
        if (const auto it = before.find(p_.template get<field::GlobalId>(i)); it != before.end())
          perm[i] = reordered_ ? (it->second == OldIndex::none ? OldIndex::none : perm_[it->second]) : it->second;
      perm_.swap(perm);
      reordered_ = true;
    }
    list_valid_ = true;
    ++rebuilds_;
    rebuild_seconds_ += wall_seconds() - t0;
  }

  /// Outflow removal (`remove`: some grain is past the outflow face) and periodic Morton
  /// re-sort (the only places indices change).
  void end_of_step(bool remove) {
    const std::size_t n = owned();
    const double* x = p_.template data<field::Position>();
    const bool sort = cfg_.resort_interval > 0 && steps_ - last_sort_ >= cfg_.resort_interval;
    if (!remove && !sort) return;
    const std::uint64_t* gid = p_.template data<field::GlobalId>();
    std::vector<std::size_t> new_to_old =
        kept_grains(cfg_.outflow, remove, x, gid, p_.template data<field::Mass>(), n, time_, outflow_);
    if (sort) {
      morton_sort(new_to_old, list_, x, gid, n);
      last_sort_ = steps_;
    }
    p_.permute(new_to_old);  // the ghosts dropped too
    if (split_) n_own_ = p_.size(), ghost_plan_.forget();
    if constexpr (has_history) permute_wall_histories(wall_hist_, new_to_old, cfg_.walls.size());
    x_ref_.resize(3 * p_.size());
    sleep_.permute(new_to_old);
    rebuild(&new_to_old);
    if (!split_) perm_ = std::move(new_to_old);  // over slabs the rebuild composed it with the migration
    reordered_ = true;
    crit_valid_ = crit_valid_ && !remove;
  }

  Contact law_;
  [[no_unique_address]] Rolling rolling_;
  SystemConfig cfg_;
  particles_type p_;
  NeighborList list_;
  std::vector<history_type> hist_, wall_hist_;
  OldContacts<history_type> old_contacts_;  // rebuild scratch
  std::vector<std::vector<std::uint32_t>> wall_cand_;
  std::vector<double> x_ref_;
  ContactPass<Contact, Rolling, has_rotation> contacts_pass_;
  SleepState sleep_;
  OutflowRecord outflow_;
  std::vector<std::size_t> perm_;
  // Over several ranks: the slab, its grains' share of the store and the ghosts' plan.
  [[no_unique_address]] Comm comm_;
  GrainSlab slab_{};
  Domain slab_domain_{};                  // the domain without the z images (ghosts instead)
  bool distributed_ = false, split_ = false;  // more than one rank; more than one holds grains
  bool defer_migration_ = false;          // rebuilds keep the owned grains (until migrate_now)
  std::size_t n_own_ = 0;                 // grains owned (split): [0, n_own_) of p_, ghosts after
  GhostPlan ghost_plan_;
  particles_type ghost_scratch_;
  // The rebuild over slabs' working storage, kept from one rebuild to the next: the buffers
  // allocate nothing once grown, the hash maps keep their buckets (their nodes are still
  // allocated per entry: sorted vectors in their place made the rebuilds no faster).
  struct SlabScratch {
    std::unordered_map<std::uint64_t, std::size_t> before, old_index;  // global id -> index
    std::unordered_map<std::uint64_t, int> leaving;                    // global id -> side
    std::vector<double> hist_down, hist_up, hist_prev, hist_next, wall_rows;
    std::vector<std::size_t> to_old, perm;
    MigrationBuffers migration;
    ArrivedHistories<history_type> arrived;
  };
  SlabScratch slab_scratch_;
  std::vector<std::uint64_t> list_gids_;  // global id of every row of the list at its build (split)
  std::size_t list_owned_ = 0;            // owned rows at the list's build (split)
  double time_ = 0.0, dt_ = 0.0, skin_ = 0.0, rebuild_seconds_ = 0.0;
  mutable double crit_ = 0.0;
  mutable bool crit_valid_ = false;
  long long steps_ = 0, rebuilds_ = 0, last_sort_ = 0;
  std::size_t contacts_ = 0;
  bool list_valid_ = false, forces_valid_ = false, reordered_ = false;
};

}  // namespace lesdem::dem
