// SPDX-License-Identifier: MIT
// Memory over a long coupled run: 1e5 DEM sub-steps of a driven bed (two-way, rolling
// resistance, neighbour rebuilds all along) must not grow the resident set once the first
// rebuilds have sized the buffers. A leak or a buffer that grows with the step count shows
// as a steady climb; reallocation noise of a few pages is allowed.
#include <catch2/catch.hpp>

#include <cstdio>
#include <unistd.h>

#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/force/drag.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/rolling/constant_torque.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

using namespace lesdem;
namespace cp = lesdem::coupling;

namespace {
// Resident set size from /proc/self/statm, bytes (0 where /proc is missing).
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  long pages = 0, resident = 0;
  const int got = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return got == 2 ? static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) : 0.0;
}
}  // namespace

TEST_CASE("1e5 coupled sub-steps of a driven bed: the resident set stops growing after the first rebuilds",
          "[stability][memory]") {
#if defined(__SANITIZE_ADDRESS__)
  // ASan keeps freed blocks in its quarantine (up to 256 MiB): the resident set grows by
  // design there, and the run is 10x slower. Measured in the release build only.
  WARN("AddressSanitizer build: the resident-set check is skipped");
  return;
#endif
  using Grid = grid::ChannelGrid<grid::UniformStretching>;
  using Fluid = fluid::ChannelFlow<Grid, fluid::sgs::None, fluid::forcing::ConstantPressureGradient>;
  using Grains = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque>;
  using F = cp::Forces<cp::force::Drag<cp::drag::Gidaspow>, cp::force::PressureGradient>;
  using Scene = CoupledStepper<Fluid, Grains, cp::TwoWay<cp::voidfraction::Kernel, F>>;
  const double lx = 0.01, ly = 0.01, lz = 0.005;
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(lx, ly, lz);
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(ly)};
  Scene sim([&] { return Fluid(Grid(lx, ly, lz, 8, 16, 8), {}, {}, {.acceleration = 2.0}); },
            Grains(dem::contact::HertzMindlin{}, cfg, dem::rolling::ConstantTorque{0.05, -1.0}), {},
            StepperConfig{.dem_dt = 5e-6, .fluid_dt = 5e-4});
  // 400 grains in four loose layers: they fall, and the driven water shears them along.
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 5; ++c)
        sim.grains().add_grain(Vec3(5e-4 * (a + 0.5), 4e-4 + 6e-4 * b, 1e-3 * (c + 0.5)), 2.5e-4, 2500.0);
  const int intervals = 1000, per_interval = 100;  // 1e5 sub-steps
  double after_warmup = 0, peak = 0;
  long long rebuilds_at_warmup = 0;
  for (int s = 0; s < intervals; ++s) {
    sim.step();
    if (s == 99) after_warmup = resident_bytes(), rebuilds_at_warmup = sim.grains().rebuild_count();
    if (s > 99) peak = std::max(peak, resident_bytes());
  }
  REQUIRE(sim.steps() == static_cast<std::uint64_t>(intervals));
  const auto sub_steps = static_cast<long>(intervals) * per_interval;
  INFO("sub-steps " << sub_steps << ", rebuilds " << rebuilds_at_warmup << " -> " << sim.grains().rebuild_count()
                    << ", RSS after warm-up " << after_warmup / 1048576.0 << " MiB, peak after " << peak / 1048576.0 << " MiB");
  if (after_warmup == 0.0) {
    WARN("/proc/self/statm not readable: memory not measured");
    return;
  }
  CHECK(sim.grains().rebuild_count() > rebuilds_at_warmup + 20);  // the lists were rebuilt all along
  CHECK(peak - after_warmup < 1.0 * 1048576.0);                   // < 1 MiB over 9e4 sub-steps
}
