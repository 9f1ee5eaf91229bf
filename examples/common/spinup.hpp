// SPDX-License-Identifier: MIT
// The single-phase spin-up of a channel flow, shared by the examples that impose a turbulent
// field on grains: from a perturbed log law to t_end (or from a developed field of the same
// grid, a flow seed, for a short run after it), checkpointed every few wall minutes and
// reused when a finished one is found. Its wall time is kept beside the checkpoint (the
// fluid's state holds only the fluid), so a spin-up continued over several sessions reports
// the cost of all of them.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/flow_seed.hpp"

namespace lesdem::examples {

/// What a spin-up does.
struct SpinupOptions {
  std::filesystem::path file;      ///< its checkpoint: reused when finished, continued when not
  bool file_given = false;         ///< the file was named by the user: it must exist and load
  double t_end = 1.0;              ///< s of flow
  double u_bulk = 0.3, u_tau_guess = 0.02;  ///< m/s, the initial log law
  std::uint64_t seed = 1;          ///< of the initial perturbations
  double cfl = 0.5;                ///< on the advective limit only, as StepperConfig::cfl
  double max_fluid_dt = 1.0;       ///< s
  double checkpoint_minutes = 0;   ///< wall minutes between checkpoints (0: at the end only)
  /// A developed field on the same grid (io/flow_seed.hpp) to start from instead of the
  /// perturbed log law, when the file exists and its grid matches; then the spin-up runs
  /// t_after_seed seconds of flow instead of t_end.
  std::filesystem::path seed_file{};
  double t_after_seed = 0.5;       ///< s of flow after a seed
  std::string label = "spin-up";   ///< of the progress line and the messages
  ProgressOptions progress{};      ///< of the progress line
  /// Over MPI ranks, each rank's yes made every rank's (Ranks::any): whether a spin-up file is
  /// missing or unreadable, whether a checkpoint is due; unset on one rank.
  std::function<bool(bool)> agree{};
};

/// What it did.
struct SpinupResult {
  std::filesystem::path file;       ///< the checkpoint holding the spun-up field
  double wall = 0, time = 0, u_tau = 0;  ///< wall s over all its sessions, simulated s, m/s
  long long steps = 0;              ///< fluid steps of this session
  bool reused = false;              ///< a finished spin-up was found and not stepped
  bool seeded = false;              ///< it started from o.seed_file
};

/// The wall-seconds file kept beside a spin-up checkpoint.
inline std::filesystem::path spinup_wall_file(const std::filesystem::path& f) { return f.string() + ".wall"; }
/// The wall seconds a spin-up checkpoint has cost so far (0 when none are recorded).
inline double read_spinup_wall(const std::filesystem::path& f) {
  std::ifstream in(spinup_wall_file(f));
  double w = 0.0;
  return in >> w && std::isfinite(w) && w >= 0 ? w : 0.0;
}
/// Writes the flow's checkpoint and the wall seconds it has cost.
template <class Flow>
void save_spinup(const Flow& flow, const std::filesystem::path& f, double wall) {
  io::save_checkpoint(f, flow);
  std::ostringstream os;
  os.precision(17);
  os << wall << "\n";
  io::write_text_atomically(spinup_wall_file(f), os.str());
}

/// Spins up the flow `make()` returns (a fluid at rest with the target bulk velocity) and
/// leaves it in o.file. The step is min(stable_dt(cfl), max_fluid_dt), the coupled stepper's:
/// cfl scales the advective limit only, never the viscous one.
template <class Make>
SpinupResult spin_up(Make make, const SpinupOptions& o, std::ostream& log, bool quiet) {
  namespace fs = std::filesystem;
  SpinupResult r;
  r.file = o.file;
  double w0 = wall_seconds();
  auto flow = make();
  // A seed on this grid replaces the slow transition from rest: the target is then the
  // short run after it (a spin-up file written from the same seed is reused against it).
  const bool seedable = !o.seed_file.empty() && fs::exists(o.seed_file) && io::flow_seed_matches(o.seed_file, flow);
  const double t_end = seedable ? o.t_after_seed : o.t_end;
  auto agree = [&](bool yes) { return o.agree ? o.agree(yes) : yes; };
  if (!agree(!fs::exists(r.file))) {  // every rank has its file
    std::string failure;
    try {
      io::load_checkpoint(r.file, flow);
    } catch (const Error& e) {
      failure = e.what();
    }
    if (agree(!failure.empty())) {  // one rank could not load its file: none reuses its own
      if (o.file_given) throw failure.empty() ? Error("spinup_from", r.file.string(), "a spin-up every rank can load (another rank could not)") : Error(failure);
      if (!quiet) log << o.label << ": spin-up file not reusable (" << (failure.empty() ? "another rank's" : failure) << "), recomputing\n";
      flow = make();
    } else {
      w0 -= read_spinup_wall(r.file);  // continuing: the earlier sessions' cost counts
      if (flow.time() + 1e-12 >= t_end) {
        r.reused = true;
        r.time = flow.time();
        r.u_tau = std::sqrt(std::abs(flow.wall_shear_stress()));
        if (!quiet) log << o.label << ": reusing the spin-up field " << r.file << " (t = " << r.time << " s)\n";
        return r;
      }
    }
  } else if (o.file_given) {
    throw Error("spinup_from", r.file.string(), "an existing spin-up checkpoint");
  }
  if (flow.time() == 0.0) {
    if (seedable) {
      io::read_flow_seed(o.seed_file, flow);
      r.seeded = true;
      if (!quiet) log << o.label << ": starting from the developed field " << o.seed_file << " (" << t_end << " s of flow after it)\n";
    } else {
      flow.set_turbulent(o.u_bulk, o.u_tau_guess, 0.15, o.seed);
    }
  }
  ProgressReporter progress(log, flow.time(), std::max(t_end, flow.time() + 1e-9), o.label + " spin-up", o.progress);
  double next_ckpt = wall_seconds() + 60.0 * (o.checkpoint_minutes > 0 ? o.checkpoint_minutes : 1e9);
  while (flow.time() < t_end - 1e-12) {
    const double dt = std::min({flow.stable_dt(o.cfl), o.max_fluid_dt, t_end - flow.time() + 1e-15});
    flow.step(dt);
    if (!std::isfinite(flow.bulk_velocity())) throw Error("spin-up bulk velocity", "not finite", "a stable run: lower cfl");
    if (agree(wall_seconds() > next_ckpt)) {
      save_spinup(flow, r.file, wall_seconds() - w0);
      next_ckpt += 60.0 * o.checkpoint_minutes;
    }
    char u[32];
    std::snprintf(u, sizeof u, "%.4g", std::sqrt(std::abs(flow.wall_shear_stress())));
    progress.update(flow.time(), flow.steps(), std::string("u_tau = ") + u + " m/s");
  }
  progress.finish(flow.time(), flow.steps());
  save_spinup(flow, r.file, wall_seconds() - w0);
  r.wall = wall_seconds() - w0;
  r.time = flow.time();
  r.steps = flow.steps();
  r.u_tau = std::sqrt(std::abs(flow.wall_shear_stress()));
  return r;
}

/// Writes the spun-up field of `spinup_file` as a flow seed `seed_file` (io/flow_seed.hpp), the
/// developed field a later spin-up starts from; `make()` gives a fluid of the same grid.
template <class Make>
void write_seed_of(const std::filesystem::path& spinup_file, const std::filesystem::path& seed_file, Make make, std::ostream& log, bool quiet) {
  auto flow = make();
  io::load_checkpoint(spinup_file, flow);
  io::write_flow_seed(seed_file, flow);
  if (!quiet) log << "wrote the flow seed " << seed_file.string() << " (t = " << flow.time() << " s)\n";
}

}  // namespace lesdem::examples
