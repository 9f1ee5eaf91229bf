// SPDX-License-Identifier: MIT
// The free driver of a run (odeint's integrate + observers): steps a CoupledStepper to
// t_end and calls each observer after every step. Steppers do no output; progress, VTK,
// CSV, checkpoints and watchdogs are observers. A watchdog's RunStopped ends the run
// cleanly: on_stop (e.g. a final checkpoint) runs and the reason is returned.
#pragma once
#include <algorithm>
#include <string>
#include <tuple>
#include <utility>

#include "lesdem/stepper/watchdog.hpp"

namespace lesdem {

/// What run() returns.
struct RunResult {
  bool completed = true;  ///< t_end reached (false: a RunStopped ended the run)
  std::string reason;  ///< why the run stopped early (empty when completed)
  long long steps = 0;  ///< steps of the stepper at the end
  double time = 0;      ///< simulated time at the end, s
};

/// Calls f(sim) every `interval` seconds of simulated time (at the first step after each
/// multiple of the interval), e.g. for output.
template <class F>
struct Every {
  double interval;    ///< s, > 0
  F f;                ///< the observer called
  double next = 0.0;  ///< next simulated time at which f is due, s
  /// Calls f(sim) when sim.time() has reached `next`, then advances `next`.
  template <class Sim>
  void operator()(Sim& sim) {
    if (sim.time() + 1e-12 >= next) {
      f(sim);
      next += interval * (1 + static_cast<long long>((sim.time() - next) / interval));
    }
  }
};
template <class F>
Every<F> every(double interval, F f, double first = 0.0) {
  require_positive("every.interval", interval);
  require_finite("every.first", first);
  return Every<F>{interval, std::move(f), first};
}

/// Steps sim until t_end; observers are called after every step, in order.
template <class Sim, class OnStop, class... Observers>
RunResult run(Sim& sim, double t_end, OnStop&& on_stop, Observers&&... obs) {
  require_finite("run t_end", t_end);  // NaN would end at once, +inf never
  RunResult r;
  try {
    while (sim.time() < t_end - 1e-12 * std::max(1.0, std::abs(t_end))) {
      sim.step();
      (obs(sim), ...);
    }
  } catch (const RunStopped& e) {
    r.completed = false;
    r.reason = e.what();
    on_stop(sim, r.reason);
  }
  r.steps = sim.steps();
  r.time = sim.time();
  return r;
}

}  // namespace lesdem
