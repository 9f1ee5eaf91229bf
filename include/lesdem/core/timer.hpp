// SPDX-License-Identifier: MIT
// Wall-clock timers for per-phase accounting (fluid, pressure, contacts, coupling...).
// Steppers own a PhaseTimers and expose it; examples print and save the breakdown.
#pragma once
#include <chrono>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lesdem {

/// Monotonic wall clock in seconds.
inline double wall_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

/// Accumulates wall time per named phase. Phases keep their first-use order.
class PhaseTimers {
 public:
  /// Accumulated time of one phase.
  struct Phase {
    std::string name;      ///< phase name (e.g. "pressure")
    double seconds = 0.0;  ///< total wall time, s
    long long calls = 0;   ///< number of timed scopes (add() calls)
  };

  /// RAII scope: adds its lifetime to a phase.
  class Scope {
   public:
    /// Starts timing phase `id` of `t`; the destructor adds the elapsed time.
    Scope(PhaseTimers& t, std::size_t id) : t_(&t), id_(id), start_(wall_seconds()) {}
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    ~Scope() { t_->add(id_, wall_seconds() - start_); }

   private:
    PhaseTimers* t_;
    std::size_t id_;
    double start_;
  };

  /// Index of a phase (created on first use). Look it up once, outside hot loops.
  std::size_t id(std::string_view name) {
    for (std::size_t i = 0; i < phases_.size(); ++i)
      if (phases_[i].name == name) return i;
    phases_.push_back({std::string(name), 0.0, 0});
    return phases_.size() - 1;
  }
  /// A scope timing the phase `name` (looked up, created on first use).
  Scope scope(std::string_view name) { return Scope(*this, id(name)); }
  /// A scope timing the phase of index `id` (from id()).
  Scope scope(std::size_t id) { return Scope(*this, id); }
  /// Adds `seconds` (s) and one call to the phase of index `id`.
  void add(std::size_t id, double seconds) {
    phases_[id].seconds += seconds;
    ++phases_[id].calls;
  }
  /// Total wall time of phase `name` in s (0 if it never ran).
  double seconds(std::string_view name) const {
    for (const auto& p : phases_)
      if (p.name == name) return p.seconds;
    return 0.0;
  }
  /// All phases, in first-use order.
  const std::vector<Phase>& phases() const { return phases_; }
  /// Zeroes every phase's time and calls (keeps the phases and their indices).
  void reset() {
    for (auto& p : phases_) p.seconds = 0.0, p.calls = 0;
  }

 private:
  std::vector<Phase> phases_;
};

}  // namespace lesdem
