// SPDX-License-Identifier: MIT
// The fixed-bed phase (the paper: grain density increased after 2.5 t_c): every grain's mass
// and inertia are multiplied by a large factor and gravity is switched off (the weight would
// crush the contacts); the fluid keeps feeling the bed through the two-way drag, which does
// not depend on the grain mass. Mean velocity and Reynolds stresses are averaged over every
// fluid step in the dune's symmetry plane at stations x = x_crest + f L (its Fig. 8).
#pragma once
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/grain_displacement.hpp"
#include "lesdem/analysis/station_stresses.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/io/csv.hpp"
#include "lesdem/stepper/run.hpp"
#include "example_support.hpp"
#include "grains_on_root.hpp"

namespace lesdem::examples::barchan {

/// The phase's settings.
struct FixedBedOptions {
  double duration = 0;          ///< s of fluid statistics (> 0)
  double mass_factor = 1e5;     ///< on the grains' mass and inertia
  double u_star = 0;            ///< friction velocity of the profiles' wall units, m/s (> 0)
  double delta = 0;             ///< channel half-height, m: profiles up to y = delta
  double period_x = 0, period_z = 0;  ///< grain periods for the displacement check (0: none)
  std::vector<double> stations{-1.5, -1.2, -0.9, -0.6, -0.3, 0.0};  ///< x = x_crest + f L
  std::string label = "fixed bed";  ///< of the progress line
  ProgressOptions progress{};
};

/// What it measured.
struct FixedBedResult {
  double wall = 0;                          ///< s
  double uv_max = NAN, uv_max_at = NAN;     ///< max -u'v'/u*^2 above the bed, its station x/L
  double max_displacement = NAN;            ///< largest grain displacement, m
  long long samples = 0;                    ///< fluid fields averaged
};

/// Runs the phase on `sim` over the dune `geom` (bed map `map`); writes fixed_bed_profiles.csv.
/// Over MPI ranks every rank runs it with the same geom; rank 0 measures and writes.
template <class Sim>
FixedBedResult run_fixed_bed(Sim& sim, const FixedBedOptions& o, const analysis::DuneGeometry& geom,
                             const analysis::BedHeightMap& map, const std::filesystem::path& out) {
  FixedBedResult r;
  const double w0 = wall_seconds();
  auto& grains = sim.grains();
  GrainsOnRoot all(grains);  // over MPI ranks the displacement is measured on the root's copy
  all.refresh();
  const analysis::DisplacementSince frozen(all.particles());
  scale_grain_inertia(grains, o.mass_factor);
  const Vec3 gravity = grains.gravity();
  grains.set_gravity(Vec3::Zero());
  const auto& fg = sim.fluid().grid();
  std::vector<double> xs;
  for (double f : o.stations) xs.push_back(geom.x_crest + f * geom.length);
  analysis::StationStresses stress(fg, xs, geom.centroid.z);
  const double t0 = sim.time();
  ProgressReporter progress(std::cerr, 0.0, o.duration, o.label, o.progress);
  run(sim, t0 + o.duration, [](auto&, const std::string&) {}, [&](Sim& s) {
    stress.sample(s.fluid());
    progress.update(s.time() - t0, s.steps());
  });
  progress.finish(sim.time() - t0, sim.steps());
  grains.set_gravity(gravity);
  stress.combine(sim.fluid().comm());  // over ranks the plane's holder had the sums
  all.refresh();
  r.samples = stress.samples();
  r.wall = wall_seconds() - w0;
  if (sim.fluid().comm().rank() != 0) return r;  // the root measures and writes
  r.max_displacement = frozen.max_displacement(all.particles(), o.period_x, o.period_z);
  io::CsvTable prof({"station", "x_over_L", "y", "y_d_over_delta", "u_mean_over_ustar", "uu_plus", "vv_plus", "minus_uv_plus"});
  const double us2 = o.u_star * o.u_star;
  r.uv_max = -1e300;
  for (std::size_t q = 0; q < stress.stations(); ++q) {
    const double x = (stress.cell_x(q) + 0.5) * fg.dx();
    const double h = map.height_at(x, geom.centroid.z);
    for (int j = 0; j < fg.ny(); ++j) {
      const auto m = stress.at(q, j);
      const double y = fg.yc(j);
      if (y < h || y > o.delta) continue;  // inside the bed, or the upper half
      prof.add_row({static_cast<double>(q), o.stations[q], y, (y - h) / o.delta, m.u_mean / o.u_star, m.uu / us2, m.vv / us2,
                    -m.uv / us2});
      if (-m.uv / us2 > r.uv_max) r.uv_max = -m.uv / us2, r.uv_max_at = o.stations[q];
    }
  }
  prof.write(out / "fixed_bed_profiles.csv");
  r.wall = wall_seconds() - w0;
  return r;
}

}  // namespace lesdem::examples::barchan
