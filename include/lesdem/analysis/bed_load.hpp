// SPDX-License-Identifier: MIT
// Bed load over a flat, periodic sediment bed: the solid-fraction profile of the grains, the
// bed surface it defines, the grains' volumetric flux per unit width, and the empirical
// transport laws and threshold a measured flux is compared with (Einstein number
// q* = q / sqrt((s - 1) g d^3) against the Shields number theta).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"

namespace lesdem::analysis {

/// Solid fraction phi(y) of spheres in a horizontal slab of area `area`, sampled at
/// y_k = (k + 1/2) dy, k < n: each sphere adds its exact cross-section pi (r^2 - (y - y_c)^2)
/// where the plane cuts it. Positions interleaved (x, y, z), radii per sphere.
struct SolidFractionProfile {
  double dy = 0.0;          ///< m
  std::vector<double> phi;  ///< phi(y_k)

  /// \param xyz positions (x, y, z) per sphere, m
  /// \param radius radii, m
  /// \param area the slab's horizontal area, m^2 (> 0)
  /// \param dy_ sample spacing, m (> 0)
  /// \param n number of samples
  SolidFractionProfile(std::span<const double> xyz, std::span<const double> radius, double area, double dy_, std::size_t n)
      : dy(dy_), phi(checked_samples(n), 0.0) {
    require_positive("SolidFractionProfile area", area);
    require_positive("SolidFractionProfile dy", dy_);
    if (xyz.size() != 3 * radius.size())
      throw Error("SolidFractionProfile positions", std::to_string(xyz.size()) + " values", "3 per radius (" + std::to_string(radius.size()) + " radii)");
    for (std::size_t i = 0; i < radius.size(); ++i) {
      const double yc = xyz[3 * i + 1], r = radius[i];
      const auto k0 = static_cast<std::ptrdiff_t>(std::floor((yc - r) / dy - 0.5));
      const auto k1 = static_cast<std::ptrdiff_t>(std::ceil((yc + r) / dy - 0.5));
      for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(k0, 0); k <= std::min<std::ptrdiff_t>(k1, static_cast<std::ptrdiff_t>(n) - 1); ++k) {
        const double s = (static_cast<double>(k) + 0.5) * dy - yc;
        if (s * s < r * r) phi[static_cast<std::size_t>(k)] += std::numbers::pi * (r * r - s * s) / area;
      }
    }
  }
  double y(std::size_t k) const { return (static_cast<double>(k) + 0.5) * dy; }  ///< sample height, m
  /// n, checked before anything is allocated: at most 1e8 samples.
  static std::size_t checked_samples(std::size_t n) {
    if (n > 100000000) throw Error("SolidFractionProfile n", std::to_string(n), "<= 1e8 samples");
    return n;
  }

  /// Mean phi over [y_lo, y_hi] (the bed's bulk packing between two heights).
  double mean(double y_lo, double y_hi) const {
    double s = 0.0;
    int c = 0;
    for (std::size_t k = 0; k < phi.size(); ++k)
      if (y(k) >= y_lo && y(k) <= y_hi) s += phi[k], ++c;
    if (c == 0) throw Error("SolidFractionProfile::mean range", "[" + std::to_string(y_lo) + ", " + std::to_string(y_hi) + "] m", "a range holding samples");
    return s / c;
  }

  /// Bed surface: the highest y at which phi falls through `fraction` * phi_bulk going up
  /// (linear between samples). Saltating grains above it are too dilute to count.
  double surface(double phi_bulk, double fraction = 0.5) const {
    require_positive("bed surface phi_bulk", phi_bulk);
    const double level = fraction * phi_bulk;
    for (std::size_t k = phi.size(); k-- > 1;)
      if (phi[k - 1] >= level && phi[k] < level) return y(k - 1) + dy * (phi[k - 1] - level) / (phi[k - 1] - phi[k]);
    throw Error("bed surface", "phi never reaches " + std::to_string(level), "a profile that holds a bed");
  }
};

/// Volumetric grain flux per unit width along `axis`, m^2/s: sum of V_i v_i[axis] / area.
inline double volume_flux(std::span<const double> velocity, std::span<const double> radius, double area, int axis = 0) {
  require_positive("volume_flux area", area);
  double q = 0.0;
  for (std::size_t i = 0; i < radius.size(); ++i)
    q += 4.0 / 3.0 * std::numbers::pi * radius[i] * radius[i] * radius[i] * velocity[3 * i + static_cast<std::size_t>(axis)];
  return q / area;
}

/// The empirical laws, q* against theta.
namespace bedload {

/// Einstein number q* = q / sqrt((s - 1) g d^3).
inline double einstein_number(double q, double s, double g, double d) { return q / std::sqrt((s - 1.0) * g * d * d * d); }
/// Shields number theta = tau / (rho_f (s - 1) g d) for a kinematic stress tau (m^2/s^2).
inline double shields_number(double tau_kinematic, double s, double g, double d) { return tau_kinematic / ((s - 1.0) * g * d); }

/// Threshold Shields number of Soulsby & Whitehouse (1997) from D* = Ga^(2/3).
inline double threshold_soulsby(double galileo) {
  const double dstar = std::cbrt(galileo * galileo);
  return 0.30 / (1.0 + 1.2 * dstar) + 0.055 * (1.0 - std::exp(-0.020 * dstar));
}
/// Meyer-Peter & Mueller (1948): q* = 8 (theta - theta_c)^1.5, theta_c = 0.047.
inline double meyer_peter_mueller(double theta, double theta_c = 0.047) {
  return theta > theta_c ? 8.0 * std::pow(theta - theta_c, 1.5) : 0.0;
}
/// Wong & Parker (2006), their corrected MPM: q* = 3.97 (theta - 0.0495)^1.5.
inline double wong_parker(double theta, double theta_c = 0.0495) {
  return theta > theta_c ? 3.97 * std::pow(theta - theta_c, 1.5) : 0.0;
}
/// Cheng (2002), no sharp threshold (near-threshold transport): q* = 13 theta^1.5 exp(-0.05 / theta^1.5).
inline double cheng(double theta) {
  if (!(theta > 0.0)) return 0.0;
  const double t15 = std::pow(theta, 1.5);
  return 13.0 * t15 * std::exp(-0.05 / t15);
}

}  // namespace bedload
}  // namespace lesdem::analysis
