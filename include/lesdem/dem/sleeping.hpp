// SPDX-License-Identifier: MIT
// Sleeping grains: inside a dune, and in the carpet a dune leaves on the floor, most grains
// sit in a static packing, yet a DEM step costs the same for them as for a grain in
// saltation. With Sleeping::enabled a grain that has stayed quiet (slow, its net force
// steady, and every grain touching it quiet now) for quiet_time falls asleep: it is held where
// it is (v = w = 0, no kick, no drift), and a pair of two sleepers is not evaluated (its
// contact history is held, as its geometry is). A pair with one awake grain is evaluated as
// before, so awake grains rest on sleepers as on a packing; the fluid still feels a sleeper
// as a grain at rest (its drag impulse is applied). A sleeper wakes when a grain within its
// neighbour cut-off moves faster than wake_speed or its net force (every contact, the fluid's
// forces at rest, gravity) moves by more than force_change of its weight from the one it fell
// asleep with: a neighbour pushing on it, a support taken away, a change of flow. Decisions
// are taken every check_interval steps, on a step that evaluates every pair (the sleepers'
// net forces), so the list of evaluated pairs changes at most that often. Off by default;
// results with it off are bit-identical to a build without it.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/detail/pair_geometry.hpp"
#include "lesdem/dem/neighbor_list.hpp"
#include "lesdem/dem/pair_rows.hpp"
#include "lesdem/dem/reorder.hpp"

namespace lesdem::dem {

/// When grains may sleep (see the file comment); a value type in SystemConfig.
struct Sleeping {
  bool enabled = false;            ///< off: every grain is simulated every step
  /// m/s: |v| and |w| r below it count as quiet (> 0). 1 mm/s is the speed of LIGGGHTS'
  /// "settled" criterion for a bed of 0.5 mm glass beads (KE < 5e-14 J per grain).
  double sleep_speed = 1e-3;
  double wake_speed = 2e-3;        ///< m/s: a neighbour faster than this wakes a sleeper (>= sleep_speed)
  double force_change = 0.1;       ///< change of the net force, in units of the grain's weight m |g|, that breaks quiet / wakes (> 0)
  double quiet_time = 0.01;        ///< s a grain and those touching it stay quiet before it sleeps (> 0)
  long long check_interval = 100;  ///< steps between sleep and wake decisions (>= 1)

  /// This configuration, or lesdem::Error naming the first parameter out of range.
  Sleeping validated() const {
    if (!enabled) return *this;
    require_positive("dem.sleep.sleep_speed", sleep_speed);
    require_positive("dem.sleep.wake_speed", wake_speed);
    if (wake_speed < sleep_speed)
      throw Error("dem.sleep.wake_speed", lesdem::detail::to_text(wake_speed), ">= dem.sleep.sleep_speed (" + lesdem::detail::to_text(sleep_speed) + ")");
    require_positive("dem.sleep.force_change", force_change);
    require_positive("dem.sleep.quiet_time", quiet_time);
    require_at_least("dem.sleep.check_interval", check_interval, 1);
    return *this;
  }
};

/// Inputs of a sleep check: the grains' columns (omega null without rotation).
struct SleepCheckInputs {
  const double* x = nullptr;       ///< positions, 3 n
  double* v = nullptr;             ///< velocities, 3 n (zeroed for new sleepers)
  double* omega = nullptr;         ///< angular velocities, 3 n, or null
  const double* radius = nullptr;  ///< n
  const double* mass = nullptr;    ///< n
  std::size_t n = 0;               ///< grains
  double gravity = 0.0;            ///< |g|, m/s^2: the weight scale of force_change
  double dt = 0.0;                 ///< the step, s
};

/// What the last check saw, for choosing thresholds: awake grains that were slow, whose net force
/// was steady, both (quiet), quiet for quiet_time, and of those the ones a touching grain that
/// is not quiet kept awake; sleepers woken by a fast neighbour or by their net force; grains asleep
/// after it.
struct SleepCheckStats {
  std::size_t slow = 0;                ///< awake grains slower than sleep_speed
  std::size_t steady = 0;              ///< awake grains whose net force was steady
  std::size_t quiet = 0;               ///< awake grains both slow and steady
  std::size_t ready = 0;               ///< awake grains quiet for quiet_time
  std::size_t blocked = 0;             ///< of those, kept awake by a touching grain not quiet
  std::size_t woken_by_neighbour = 0;  ///< sleepers woken by a fast neighbour
  std::size_t woken_by_load = 0;       ///< sleepers woken by a change of their net force
  std::size_t asleep = 0;              ///< grains asleep after the check
};

/// Which grains sleep, their quiet counters and net forces, and the pairs still evaluated.
class SleepState {
 public:
  const SleepCheckStats& last_check() const { return stats_; }  ///< counts of the last check
  /// Sets the configuration (validated by the caller); all grains awake when it turns off.
  void configure(const Sleeping& s, std::size_t n) {
    cfg_ = s;
    if (!s.enabled) asleep_.assign(asleep_.size(), 0);
    resize(n);
    active_valid_ = false;
  }
  bool enabled() const { return cfg_.enabled; }             ///< sleeping is on
  /// Grows or shrinks the per-grain state to n grains (new grains awake).
  void resize(std::size_t n) {
    asleep_.resize(n, 0), quiet_.resize(n, 0);
    load_.resize(3 * n, 0.0), prev_.resize(3 * n, 0.0), ref_.resize(3 * n, 0.0);
  }
  /// 1 per sleeping grain, or null when sleeping is off (the passes then hold no grain).
  const std::uint8_t* asleep() const { return cfg_.enabled ? asleep_.data() : nullptr; }
  /// The net force of each grain at rest (contacts, explicit force, drag at rest, gravity),
  /// 3 n, written by the second half kick of a check's step; null when sleeping is off.
  double* load() { return cfg_.enabled ? load_.data() : nullptr; }
  /// Sleeping grains.
  std::size_t sleeping() const { return static_cast<std::size_t>(std::count(asleep_.begin(), asleep_.end(), std::uint8_t{1})); }
  /// True when a check is due after step number `steps` (counted from 1).
  bool due(long long steps) const { return cfg_.enabled && steps % cfg_.check_interval == 0; }
  void invalidate_pairs() { active_valid_ = false; }  ///< the neighbour list changed

  /// The pairs with at least one awake grain (rebuilt when sleep states or the list changed).
  PairRows pairs(const NeighborList& list) {
    if (!active_valid_) build_pairs(list);
    return {rows_.data(), off_.data(), nb_.data(), img_.data(), entry_.data(), rows_.size()};
  }

  /// One check (see the file comment): quiet counters, wakes, new sleepers.
  void check(const SleepCheckInputs& in, const NeighborList& list) {
    const std::size_t n = in.n;
    const double vs2 = cfg_.sleep_speed * cfg_.sleep_speed, vw2 = cfg_.wake_speed * cfg_.wake_speed;
    const auto need = static_cast<std::int32_t>(std::max(1.0, std::ceil(cfg_.quiet_time / (static_cast<double>(cfg_.check_interval) * in.dt))));
    wake_.assign(n, 0), block_.assign(n, 0);
    auto speed2 = [&](std::size_t i) {
      double s = in.v[3 * i] * in.v[3 * i] + in.v[3 * i + 1] * in.v[3 * i + 1] + in.v[3 * i + 2] * in.v[3 * i + 2];
      if (in.omega) {
        const double* w = in.omega + 3 * i;
        s = std::max(s, (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * in.radius[i] * in.radius[i]);
      }
      return s;
    };
    auto load_changed = [&](std::size_t i, const std::vector<double>& from) {
      double c2 = 0.0;
      for (int d = 0; d < 3; ++d) c2 += (load_[3 * i + d] - from[3 * i + d]) * (load_[3 * i + d] - from[3 * i + d]);
      const double lim = cfg_.force_change * in.mass[i] * in.gravity;
      return c2 > lim * lim;
    };
    SleepCheckStats st;
    for (std::size_t i = 0; i < n; ++i) {
      if (asleep_[i]) {
        wake_[i] = load_changed(i, ref_);
        st.woken_by_load += wake_[i];
      } else {
        const bool slow = speed2(i) < vs2, steady = !load_changed(i, prev_), quiet = slow && steady;
        st.slow += slow, st.steady += steady, st.quiet += quiet;
        quiet_[i] = quiet ? std::min(quiet_[i] + 1, need) : 0;
        for (int d = 0; d < 3; ++d) prev_[3 * i + d] = load_[3 * i + d];
      }
    }
    // Pairs: a fast neighbour within the cut-off wakes a sleeper; a touching grain that is
    // awake and not quiet now keeps its partner awake.
    const std::uint32_t* off = list.offsets();
    const std::uint32_t* nb = list.neighbors();
    const std::uint8_t* img = list.images();
    const auto& sh = list.shifts();
    for (std::size_t i = 0; i < std::min(n, list.size()); ++i) {
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nb[k];
        const bool si = asleep_[i] != 0, sj = asleep_[j] != 0;
        if (si && !sj && speed2(j) > vw2) st.woken_by_neighbour += !wake_[i], wake_[i] = 1;
        if (sj && !si && speed2(i) > vw2) st.woken_by_neighbour += !wake_[j], wake_[j] = 1;
        if (si == sj && si) continue;
        const double r2 = detail::separation(in.x, i, j, sh[img[k]]).r2;
        if (!detail::touching(r2, in.radius[i] + in.radius[j])) continue;
        if (!sj && quiet_[j] == 0) block_[i] = 1;
        if (!si && quiet_[i] == 0) block_[j] = 1;
      }
    }
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (asleep_[i]) {
        if (wake_[i]) asleep_[i] = 0, quiet_[i] = 0, changed = true;
      } else if (quiet_[i] >= need) {
        ++st.ready;
        if (block_[i]) {
          ++st.blocked;
          continue;
        }
        asleep_[i] = 1, changed = true;
        for (int d = 0; d < 3; ++d) {
          in.v[3 * i + d] = 0.0, ref_[3 * i + d] = load_[3 * i + d];
          if (in.omega) in.omega[3 * i + d] = 0.0;
        }
      }
    }
    st.asleep = sleeping();
    stats_ = st;
    if (changed) active_valid_ = false;
  }

  /// Follows a removal or re-sort: grain k is the grain that was at new_to_old[k]. The
  /// loads are not carried: a check's step writes them all before they are read.
  void permute(std::span<const std::size_t> new_to_old) {
    if (!cfg_.enabled) return resize(new_to_old.size());
    permute_per_grain(asleep_, new_to_old, 1), permute_per_grain(quiet_, new_to_old, 1);
    permute_per_grain(prev_, new_to_old, 3), permute_per_grain(ref_, new_to_old, 3);
    load_.resize(3 * new_to_old.size());
    active_valid_ = false;
  }

  /// Saves the state (nothing when sleeping is off).
  template <class Writer>
  void save(Writer& w, const std::string& prefix) const {
    if (!cfg_.enabled) return;
    w.put(prefix + "sleep.asleep", asleep_);
    w.put(prefix + "sleep.quiet", quiet_);
    w.put(prefix + "sleep.prev", prev_);
    w.put(prefix + "sleep.ref", ref_);
  }
  /// Restores a state written by save(); a checkpoint without one (written with sleeping
  /// off) leaves every grain awake with nothing quiet yet.
  template <class Reader>
  void load(const Reader& r, const std::string& prefix, std::size_t n) {
    asleep_.assign(n, 0), quiet_.assign(n, 0);
    load_.assign(3 * n, 0.0), prev_.assign(3 * n, 0.0), ref_.assign(3 * n, 0.0);
    active_valid_ = false;
    if (!cfg_.enabled || !r.contains(prefix + "sleep.asleep")) return;
    asleep_ = r.template get_vector<std::uint8_t>(prefix + "sleep.asleep");
    quiet_ = r.template get_vector<std::int32_t>(prefix + "sleep.quiet");
    prev_ = r.template get_vector<double>(prefix + "sleep.prev");
    ref_ = r.template get_vector<double>(prefix + "sleep.ref");
    if (asleep_.size() != n || quiet_.size() != n || prev_.size() != 3 * n || ref_.size() != 3 * n)
      throw Error("checkpoint record " + prefix + "sleep.*", "wrong length", std::to_string(n) + " grains");
  }

 private:
  void build_pairs(const NeighborList& list) {
    rows_.clear(), off_.assign(1, 0), nb_.clear(), img_.clear(), entry_.clear();
    const std::uint32_t* off = list.offsets();
    const std::uint32_t* nb = list.neighbors();
    const std::uint8_t* img = list.images();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::size_t before = nb_.size();
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        if (asleep_[i] && asleep_[nb[k]]) continue;
        nb_.push_back(nb[k]), img_.push_back(img[k]), entry_.push_back(k);
      }
      if (nb_.size() == before) continue;
      rows_.push_back(static_cast<std::uint32_t>(i));
      off_.push_back(static_cast<std::uint32_t>(nb_.size()));
    }
    active_valid_ = true;
  }

  Sleeping cfg_{};
  SleepCheckStats stats_{};
  std::vector<std::uint8_t> asleep_, wake_, block_;
  std::vector<std::int32_t> quiet_;
  std::vector<double> load_, prev_, ref_;
  std::vector<std::uint32_t> rows_, off_, nb_, entry_;
  std::vector<std::uint8_t> img_;
  bool active_valid_ = false;
};

}  // namespace lesdem::dem
