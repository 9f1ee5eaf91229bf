// SPDX-License-Identifier: MIT
// What the barchan run remembers across sessions beside the scene and the measurements: when
// the coupled phase began, its output schedule and counters, and the wall time of every phase
// (so a resumed run reports the cost of all its sessions).
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"

namespace lesdem::examples::barchan {

/// The run's own clock and costs.
struct RunRecord {
  double t0 = 0;                    ///< fluid time at the start of the coupled phase, s
  double next_frame = 0, next_vtk = 0, next_vtk_fluid = 0;  ///< next output times (fluid time), s
  long long vtk_count = 0, vtk_fluid_count = 0;  ///< frames written
  double wall_coupled = 0;          ///< wall s of the coupled phase, all sessions
  long long steps_coupled = 0;      ///< coupling intervals of the coupled phase, all sessions
  double pour_wall = 0, hold_wall = 0, hold_disp = NAN;  ///< wall s; largest displacement of the held pile, m
  double spinup_wall = 0, spinup_u_tau = 0, spinup_time = 0;  ///< of the spin-up the run imposed

  /// Writes the record under "run/" (`coupled_wall`: the coupled phase's wall s up to now).
  void save(io::CheckpointWriter& w, double coupled_wall) const {
    w.put("run/t0", t0);
    w.put("run/next_output", std::vector<double>{next_frame, next_vtk, next_vtk_fluid});
    w.put("run/frames", std::vector<std::int64_t>{vtk_count, vtk_fluid_count, steps_coupled});
    w.put("run/walls", std::vector<double>{coupled_wall, pour_wall, hold_wall, spinup_wall});
    w.put("run/hold_disp", hold_disp);
    w.put("run/spinup", std::vector<double>{spinup_u_tau, spinup_time});
  }
  /// Restores what save() wrote (throws lesdem::Error for a missing or short record).
  void load(const io::CheckpointReader& r) {
    auto get = [&](const char* name, std::size_t n) {
      auto v = r.get_vector<double>(name);
      if (v.size() != n) throw Error(std::string("checkpoint record ") + name + " in " + r.path(), std::to_string(v.size()) + " values", std::to_string(n));
      return v;
    };
    t0 = r.get_double("run/t0");
    const auto next = get("run/next_output", 3), walls = get("run/walls", 4), spin = get("run/spinup", 2);
    const auto frames = r.get_vector<std::int64_t>("run/frames");
    if (frames.size() != 3) throw Error("checkpoint record run/frames in " + r.path(), std::to_string(frames.size()) + " values", "3");
    next_frame = next[0], next_vtk = next[1], next_vtk_fluid = next[2];
    vtk_count = frames[0], vtk_fluid_count = frames[1], steps_coupled = frames[2];
    wall_coupled = walls[0], pour_wall = walls[1], hold_wall = walls[2], spinup_wall = walls[3];
    hold_disp = r.get_double("run/hold_disp");
    spinup_u_tau = spin[0], spinup_time = spin[1];
  }
};

}  // namespace lesdem::examples::barchan
