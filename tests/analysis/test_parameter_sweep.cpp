// SPDX-License-Identifier: MIT
// Bad-input sweep of the analysis: BedGrid (validated by BedHeightMap), DuneOptions
// (measure_dune), DuneTrackerOptions (DuneTracker), KdeOptions (gaussian_kde), and the
// entry points taking physical parameters: the flux counter, the solid-fraction profile,
// the radial profile, the histogram. Each parameter gets NaN, +-inf, -1, 0, 1e-300, 1e300
// (integers -1, 0, the largest); the rows say which are refused (a lesdem::Error naming the
// parameter) and which accepted; the aggregates' field counts are checked.
#include <catch2/catch.hpp>

#include <vector>

#include "common/parameter_sweep.hpp"
#include "lesdem/analysis.hpp"

namespace sw = lesdem::test::sweep;
using namespace lesdem::analysis;

TEST_CASE("analysis parameter sweep: option structs", "[analysis][sweep]") {
  using B = BedGrid;
  const B grid{0.0, 0.0, 1e-3, 1e-3, 16, 8, true};
  sw::aggregate<B>("BedGrid", grid, [](const B& b) { BedHeightMap m(b); },
                   {sw::real<B>("bed grid x0", &B::x0, sw::non_finite),
                    sw::real<B>("bed grid z0", &B::z0, sw::non_finite),
                    sw::real<B>("bed grid dx", &B::dx, sw::not_positive),
                    sw::real<B>("bed grid dz", &B::dz, sw::not_positive),
                    // >= 1, and at most 1e8 bins: nothing unbounded is allocated
                    sw::integer<B>("bed grid nx", &B::nx, sw::zero | sw::huge),
                    sw::integer<B>("bed grid nz", &B::nz, sw::zero | sw::huge),
                    sw::flag<B>("periodic_z", &B::periodic_z)});

  const BedHeightMap map(grid);
  using D = DuneOptions;
  sw::aggregate<D>("DuneOptions", D{}, [&](const D& o) { (void)measure_dune(map, o); },
                   {sw::real<D>("dune threshold height", &D::threshold, sw::not_positive),
                    sw::flag<D>("largest_component_only", &D::largest_component_only),
                    // <= 0: the default length
                    sw::real<D>("dune horn_min_length", &D::horn_min_length, sw::non_finite)});

  using T = DuneTrackerOptions;
  sw::aggregate<T>("DuneTrackerOptions", T{}, [](const T& o) { DuneTracker t(o); },
                   {sw::integer<T>("dune tracker horn_persistence", &T::horn_persistence, sw::negative | sw::zero),
                    sw::real<T>("dune tracker stable_tolerance", &T::stable_tolerance, sw::reals & ~sw::tiny),  // (0, 1)
                    sw::real<T>("dune tracker stable_margin", &T::stable_margin, sw::not_non_negative),
                    sw::integer<T>("dune tracker stable_window", &T::stable_window, sw::negative | sw::zero),
                    sw::real<T>("dune tracker stable_min_tc", &T::stable_min_tc, sw::not_non_negative),
                    sw::flag<T>("stable_requires_horns", &T::stable_requires_horns),
                    sw::flag<T>("stable_volume", &T::stable_volume),
                    sw::real<T>("dune tracker final_fraction", &T::final_fraction, sw::reals & ~sw::tiny),  // (0, 1]
                    sw::integer<T>("dune tracker final_samples", &T::final_samples, sw::negative | sw::zero),
                    sw::flag<T>("volume_centroid", &T::volume_centroid)});

  using K = KdeOptions;
  const std::vector<double> samples{1.0, 2.0, 2.5, 4.0}, at{0.0, 1.0, 2.0, 3.0};
  sw::aggregate<K>("KdeOptions", K{}, [&](const K& o) { (void)gaussian_kde(samples, at, o); },
                   {// <= 0 (and -inf): the normal-reference bandwidth
                    sw::real<K>("kde bandwidth", &K::bandwidth, sw::nan | sw::pos_inf),
                    // -inf: no reflection
                    sw::real<K>("kde lower_bound", &K::lower_bound, sw::nan | sw::pos_inf)});
}

TEST_CASE("analysis parameter sweep: entry points", "[analysis][sweep]") {
  const BedHeightMap map(BedGrid{0.0, 0.0, 1e-3, 1e-3, 16, 8, true});
  const std::vector<double> xyz{0.0, 1e-3, 0.0}, radius{5e-4}, vel{0.1, 0.0, 0.0};
  sw::Call t0 = sw::real_arg("flux counter t0", [](double t) { PlaneFluxCounter c({0.01}, 0.1, t); }, sw::non_finite);
  sw::calls("analysis", {
      sw::real_arg("flux counting interval", [](double v) { PlaneFluxCounter c({0.01}, v); }, sw::not_positive),
      t0,
      sw::real_arg("flux plane x", [](double x) { PlaneFluxCounter c({0.01, x}, 0.1); }, sw::non_finite),
      sw::real_arg("flux counter x period", [](double p) { PlaneFluxCounter c({0.01}, 0.1); c.set_period(p); },
                   sw::not_positive),
      // +inf = no outlet
      sw::real_arg("flux counter outlet", [](double x) { PlaneFluxCounter c({0.01}, 0.1); c.set_outlet(x); },
                   sw::nan | sw::neg_inf),
      sw::real_arg("SolidFractionProfile area", [&](double a) { SolidFractionProfile p(xyz, radius, a, 1e-4, 40); },
                   sw::not_positive),
      sw::real_arg("SolidFractionProfile dy", [&](double d) { SolidFractionProfile p(xyz, radius, 1e-4, d, 40); },
                   sw::not_positive),
      sw::integer_arg<std::size_t>("SolidFractionProfile n",
                                   [&](std::size_t n) { SolidFractionProfile p(xyz, radius, 1e-4, 1e-4, n); }, sw::huge),
      sw::real_arg("volume_flux area", [&](double a) { (void)volume_flux(vel, radius, a); }, sw::not_positive),
      sw::real_arg("radial_profile dr", [&](double d) { (void)radial_profile(map, 8e-3, 4e-3, d, 8); }, sw::not_positive),
      sw::real_arg("radial_profile x_axis", [&](double x) { (void)radial_profile(map, x, 4e-3, 1e-3, 8); }, sw::non_finite),
      sw::integer_arg<std::size_t>("radial_profile rings", [&](std::size_t n) { (void)radial_profile(map, 8e-3, 4e-3, 1e-3, n); },
                                   sw::huge),
      sw::real_arg("histogram range", [](double lo) { (void)histogram(std::vector<double>{0.5}, lo, 1.0, 4); },
                   sw::nan | sw::pos_inf | sw::neg_inf | sw::huge),  // 1e300 > hi
      sw::integer_arg<std::size_t>("histogram bins", [](std::size_t n) { (void)histogram(std::vector<double>{0.5}, 0.0, 1.0, n); },
                                   sw::zero | sw::huge),
  });
}
