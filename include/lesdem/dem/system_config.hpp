// SPDX-License-Identifier: MIT
// SystemConfig: the run-time configuration of a DEM scene (box, walls, outflow, gravity,
// neighbour skin, re-sort schedule, time-step safety, sleeping grains), validated by System's constructor.
#pragma once
#include <cstddef>
#include <vector>

#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/sleeping.hpp"

namespace lesdem::dem {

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
  /// Grains that stay quiet stop being simulated until something moves them (off by default;
  /// see sleeping.hpp).
  Sleeping sleep{};
};

}  // namespace lesdem::dem
