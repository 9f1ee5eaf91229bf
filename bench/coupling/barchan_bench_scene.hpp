// SPDX-License-Identifier: MIT
// The barchan benchmark's scene (bench_barchan.cpp, and its MPI timing in bench/mpi): the
// `reduced` preset's and the paper's grid and pile, in the barchan example's DEM
// configuration (x open with an inlet wall and an outflow face, z periodic, floor and lid),
// from the spin-up's initial perturbed log law and a loose cubic lattice cone. Templated on
// the fluid and grain types so that the same scene runs on one rank or over z slabs (every
// rank builds it alike: the grains' global ids are the serial ones).
#pragma once
#include <cmath>
#include <numbers>
#include <utility>

#include "lesdem/presets.hpp"

namespace lesdem::bench {

/// A benchmark size of the barchan scene.
struct BarchanCase {
  double lx, ly, lz;  ///< m
  int nx, ny, nz;
  double expansion_ratio, first_cell;
  double u_bulk, u_tau;  ///< m/s
  long long grains;
  double pile_radius, pile_x;  ///< m
};
/// The `reduced` preset's grid, 0.14 x 0.025 x 0.06 m, 56 x 48 x 48 cells, 5,000 grains.
inline constexpr BarchanCase reduced{0.14, 0.025, 0.06, 56, 48, 48, 0.0, 5.0e-5, 0.272, 0.0168, 5000, 0.0125, 0.03};
/// The paper's grid, 0.3 x 0.05 x 0.16 m, 150 x 150 x 160 cells, 40,000 grains.
inline constexpr BarchanCase paper{0.3, 0.05, 0.16, 150, 150, 160, 19.0, 0.0, 0.294, 0.0168, 40000, 0.025, 0.05};

/// The grains: a cubic lattice cone (spacing 1.01 d) holding the case's grains, filled from
/// the floor up; extra constructor arguments (a communicator and the fluid's planes) follow
/// the rolling policy.
template <class Grains, class... CommArgs>
Grains barchan_grains(const BarchanCase& c, CommArgs&&... comm) {
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(c.lx, c.ly, c.lz);
  cfg.domain.periodic = {false, false, true};
  cfg.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(c.ly), dem::PlaneWall{Vec3::Zero(), Vec3::UnitX(), Vec3::Zero()}};
  cfg.outflow = dem::Outflow{true, 0, c.lx};
  cfg.gravity = Vec3(0.0, -9.81, 0.0);
  Grains g(dem::contact::HertzMindlin{}, cfg, dem::rolling::ConstantTorque{0.05}, std::forward<CommArgs>(comm)...);
  const double d = 0.5e-3, a = 1.01 * d;
  const double h = 3.0 * static_cast<double>(c.grains) * a * a * a / (std::numbers::pi * c.pile_radius * c.pile_radius);
  long long added = 0;
  for (int iy = 0; added < c.grains; ++iy) {
    const double y = 0.5 * d + iy * a, rmax = c.pile_radius * (1.0 - y / (1.3 * h));
    if (rmax <= 0.0) break;
    const int m = static_cast<int>(rmax / a);
    for (int ix = -m; ix <= m && added < c.grains; ++ix)
      for (int iz = -m; iz <= m && added < c.grains; ++iz)
        if (std::hypot(ix * a, iz * a) < rmax) {
          g.add_grain(Vec3(c.pile_x + ix * a, y, 0.5 * c.lz + iz * a), 0.5 * d, 2500.0);
          ++added;
        }
  }
  return g;
}

/// The fluid maker (a callable: the fluid owns FFT plans): WALE, the case's bulk velocity
/// held, the perturbed log law at its u*; extra arguments (a communicator) go last.
template <class Fluid, class... CommArgs>
auto barchan_fluid(const BarchanCase& c, CommArgs... comm) {
  return [c, comm...] {
    using Grid = typename Fluid::grid_type;
    Fluid f(Grid(c.lx, c.ly, c.lz, c.nx, c.ny, c.nz, grid::GeometricStretching{c.expansion_ratio, c.first_cell}),
            fluid::FluidProperties{1000.0, 1e-6}, fluid::sgs::Wale{0.325}, fluid::forcing::ConstantFlowRate{c.u_bulk}, {}, comm...);
    f.set_turbulent(c.u_bulk, c.u_tau, 0.15, 1);
    return f;
  };
}

/// The barchan example's steps: the paper's DEM step, CFL 0.5, at most 2 ms a fluid step.
inline StepperConfig barchan_stepper_config() { return StepperConfig{.dem_dt = 5e-6, .fluid_dt = 0.0, .cfl = 0.5, .max_fluid_dt = 2e-3}; }

}  // namespace lesdem::bench
