// SPDX-License-Identifier: MIT
// Bed-load analysis on inputs with known answers: the solid fraction of a simple cubic
// lattice of spheres (pi / 6 per layer, the exact top-layer profile and so the surface at
// sqrt(2/3) r above the top centres), the volumetric flux of grains of known velocity, and
// the empirical laws' own limits (threshold curve, zero below threshold, growth above), and
// the block standard error of a correlated series.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "lesdem/analysis/bed_load.hpp"
#include "lesdem/analysis/statistics.hpp"
#include "lesdem/core/error.hpp"

using namespace lesdem::analysis;

namespace {
// n x n columns of `layers` spheres of radius r touching in a simple cubic lattice on y = 0.
struct Lattice {
  std::vector<double> xyz, r;
  double area = 0;
  Lattice(int n, int layers, double rad) {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < layers; ++l) {
          xyz.insert(xyz.end(), {(2 * i + 1) * rad, (2 * l + 1) * rad, (2 * k + 1) * rad});
          r.push_back(rad);
        }
    area = (2 * n * rad) * (2 * n * rad);
  }
};
}  // namespace

TEST_CASE("solid fraction of a simple cubic bed: pi/6 per layer, surface sqrt(2/3) r above the top centres", "[analysis][bedload]") {
  const double rad = 0.25e-3, dy = rad / 200;
  const Lattice lat(6, 4, rad);
  const SolidFractionProfile prof(lat.xyz, lat.r, lat.area, dy, static_cast<std::size_t>(std::ceil(12 * rad / dy)));
  // The layer mean is pi/6, and the profile integrates to the grains' volume.
  CHECK(prof.mean(0.0, 8 * rad) == Approx(std::numbers::pi / 6).epsilon(1e-4));
  double integral = 0;
  for (double f : prof.phi) integral += f * dy;
  const double volume = lat.r.size() * 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
  CHECK(integral * lat.area == Approx(volume).epsilon(1e-4));
  // Inside a layer phi = pi (1 - s^2/r^2) / 4: at a centre pi/4, at the contacts 0.
  CHECK(prof.phi[static_cast<std::size_t>(3 * rad / dy)] == Approx(std::numbers::pi / 4).epsilon(1e-3));
  CHECK(prof.surface(std::numbers::pi / 6) == Approx(7 * rad + std::sqrt(2.0 / 3.0) * rad).epsilon(1e-4));
  // A higher threshold fraction puts the surface lower.
  CHECK(prof.surface(std::numbers::pi / 6, 0.9) < prof.surface(std::numbers::pi / 6, 0.5));
  // A profile holding no bed at that level is an error, not a number.
  CHECK_THROWS_AS(prof.surface(10.0), lesdem::Error);
  CHECK_THROWS_AS(SolidFractionProfile(lat.xyz, std::vector<double>(3, rad), lat.area, dy, 10), lesdem::Error);
}

TEST_CASE("volume flux is the grains' volume times velocity per unit area", "[analysis][bedload]") {
  const double rad = 0.25e-3, area = 1e-4;
  const std::vector<double> r{rad, rad, 2 * rad};
  const std::vector<double> v{0.01, 5, 0, -0.002, 0, 0, 0.003, 0, 7};
  const double V = 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
  CHECK(volume_flux(v, r, area, 0) == Approx(V * (0.01 - 0.002 + 8 * 0.003) / area));
  CHECK(volume_flux(v, r, area, 2) == Approx(V * 8 * 7 / area));
  CHECK(volume_flux(v, r, area, 1) == Approx(V * 5 / area));
  CHECK_THROWS_AS(volume_flux(v, r, 0.0), lesdem::Error);
}

TEST_CASE("empirical bed-load laws: thresholds and growth", "[analysis][bedload]") {
  using namespace bedload;
  // Soulsby-Whitehouse: 0.1375 at D* = 1, the Shields curve's minimum ~0.03 near D* ~ 10-20, 0.055 for large grains.
  CHECK(threshold_soulsby(1.0) == Approx(0.30 / 2.2 + 0.055 * (1 - std::exp(-0.02))));
  const double ga = std::sqrt(1.5 * 9.81 * std::pow(0.5e-3, 3)) / 1e-6;  // the paper's Ga = 43
  CHECK(ga == Approx(43).epsilon(0.01));
  CHECK(threshold_soulsby(ga) == Approx(0.031).margin(0.002));
  CHECK(threshold_soulsby(1e9) == Approx(0.055).epsilon(1e-3));
  CHECK(threshold_soulsby(10.0) > threshold_soulsby(ga));
  // No transport at or below the threshold, 8 (theta - 0.047)^1.5 above it.
  CHECK(meyer_peter_mueller(0.047) == 0.0);
  CHECK(meyer_peter_mueller(0.047 + 0.04) == Approx(8 * 0.008));
  CHECK(wong_parker(0.0495 + 0.01) == Approx(3.97e-3));
  CHECK(wong_parker(0.04) == 0.0);
  // Wong-Parker is half of MPM far above the threshold (3.97 / 8).
  CHECK(wong_parker(10.0) / meyer_peter_mueller(10.0) == Approx(3.97 / 8).epsilon(0.01));
  // Cheng: positive below the MPM threshold, tends to 13 theta^1.5 far above it.
  CHECK(cheng(0.03) > 0.0);
  CHECK(cheng(0.03) < cheng(0.04));
  CHECK(cheng(4.0) / (13 * 8) == Approx(1.0).epsilon(0.01));
  CHECK(einstein_number(std::sqrt(1.5 * 9.81 * 1e-9), 2.5, 9.81, 1e-3) == Approx(1.0));
  CHECK(shields_number(1.5 * 9.81 * 1e-3, 2.5, 9.81, 1e-3) == Approx(1.0));
}

TEST_CASE("block standard error: the spread of block means over sqrt(blocks)", "[analysis][bedload][statistics]") {
  // Eight blocks of 5 equal values 0..7 (and a remainder of 3 dropped): block means 0..7,
  // sample standard deviation sqrt(6), error sqrt(6 / 8).
  std::vector<double> v;
  for (int b = 0; b < 8; ++b)
    for (int k = 0; k < 5; ++k) v.push_back(b);
  v.insert(v.end(), {100.0, 100.0, 100.0});
  CHECK(block_standard_error(v, 8) == Approx(std::sqrt(6.0 / 8.0)));
  // A constant series has no error; too short a series has no estimate; one block is refused.
  CHECK(block_standard_error(std::vector<double>(40, 3.0)) == 0.0);
  CHECK(std::isnan(block_standard_error(std::vector<double>(15, 1.0), 8)));
  CHECK_THROWS_AS(block_standard_error(v, 1), lesdem::Error);
}
