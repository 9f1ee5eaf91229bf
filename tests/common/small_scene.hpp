// SPDX-License-Identifier: MIT
// The smallest scene parts the sweeps build a coupled scene from: a 4 x 8 x 4 channel of
// water at rest, driven by a pressure gradient, and a Hertz-Mindlin system of the same box
// (periodic in x and z), no grains. Building a scene from them runs every constructor's checks.
#pragma once
#include "lesdem/dem.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/grid.hpp"

namespace lesdem::test {

using SmallGrid = grid::ChannelGrid<>;
using SmallFluid = fluid::ChannelFlow<SmallGrid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient>;
using SmallGrains = dem::System<dem::contact::HertzMindlin>;

inline SmallFluid small_fluid() { return SmallFluid(SmallGrid(0.02, 0.04, 0.02, 4, 8, 4), fluid::FluidProperties{1000.0, 1e-6}); }
inline SmallGrains small_grains() {
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(0.02, 0.04, 0.02);
  cfg.domain.periodic = {true, false, true};
  return SmallGrains(dem::contact::HertzMindlin{}, cfg);
}

}  // namespace lesdem::test
