// SPDX-License-Identifier: MIT
// The phases the bed examples share: a stretch of the coupled scene's time stepped through
// lesdem::run with a progress line, and the hold (the grains frozen in place while an imposed
// flow adjusts to them, then released at rest); and the wall-clock observers of a long run
// (periodic checkpoints, a wall-time limit).
#pragma once
#include <string>
#include <utility>

#include "lesdem/core/error.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/stepper/run.hpp"
#include "lesdem/stepper/watchdog.hpp"
#include "example_support.hpp"

namespace lesdem::examples {

/// Steps `sim` through lesdem::run for `duration` s of its time with a progress line `label`;
/// `note(sim)` gives the line's text. Nothing stops the phase early but an exception.
template <class Scene, class Note>
void run_phase(Scene& sim, double duration, const std::string& label, const ProgressOptions& popt, Note note) {
  const double t0 = sim.time();
  ProgressReporter progress(std::cerr, 0.0, duration, label, popt);
  run(sim, t0 + duration, [](auto&, const std::string&) {}, [&](Scene& s) { progress.update(s.time() - t0, s.steps(), note(s)); });
  progress.finish(sim.time() - t0, sim.steps(), note(sim));
}

/// Holds the grains for `duration` s: their mass and inertia times `mass_factor` and gravity
/// off, so the flow's forces cannot move them while the two-way drag stops the through-flow;
/// then releases them at rest under `gravity`.
template <class Scene, class Note>
void hold_grains(Scene& sim, double duration, double mass_factor, const Vec3& gravity, const std::string& label,
                 const ProgressOptions& popt, Note note) {
  auto& grains = sim.grains();
  scale_grain_inertia(grains, mass_factor);
  grains.set_gravity(Vec3::Zero());
  run_phase(sim, duration, label, popt, note);
  scale_grain_inertia(grains, 1.0 / mass_factor);
  grains.set_gravity(gravity);
}

/// A wall-clock decision taken alone (one rank); over MPI ranks Ranks::any makes it every rank's.
struct DecideAlone {
  bool operator()(bool yes) const { return yes; }
};

/// An observer for lesdem::run that calls fn() every `minutes` of wall time from now (a
/// periodic checkpoint); never when minutes <= 0. `agree` makes the decision every rank's.
template <class Fn, class Agree = DecideAlone>
auto every_wall_minutes(double minutes, Fn fn, Agree agree = {}) {
  return [minutes, fn = std::move(fn), agree, next = wall_seconds() + 60.0 * minutes](auto&) mutable {
    if (minutes > 0 && agree(wall_seconds() > next)) fn(), next += 60.0 * minutes;
  };
}

/// An observer that stops the run cleanly (RunStopped: the run's stop handler saves its state)
/// once `minutes` of wall time have passed since the wall clock read `start`; never when
/// minutes <= 0. `agree` makes the decision every rank's.
template <class Agree = DecideAlone>
auto wall_time_limit(double minutes, double start, Agree agree = {}) {
  return [minutes, start, agree](auto&) {
    if (minutes > 0 && agree(wall_seconds() - start > 60.0 * minutes))
      throw RunStopped("max_wall_minutes = " + detail::to_text(minutes) + " reached");
  };
}

}  // namespace lesdem::examples
