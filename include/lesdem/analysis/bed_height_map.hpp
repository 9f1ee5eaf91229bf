// SPDX-License-Identifier: MIT
// Bed height map h(x, z): the top of the granular surface in each bin of a regular (x, z)
// grid over a domain bounded in x and periodic in z, built from grain centres and radii.
// Every dune measurement (outline, L, W, horns, centroid) starts from this map.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <span>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/vtk.hpp"

namespace lesdem::analysis {

/// Geometry of the (x, z) bins: nx x nz bins of size dx x dz starting at (x0, z0), m.
/// x is bounded ([x0, x0 + nx dx)), z is periodic with period nz dz.
struct BedGrid {
  double x0 = 0.0;       ///< m, upstream edge of the first bin
  double z0 = 0.0;       ///< m, lower z edge of the first bin
  double dx = 1e-3;      ///< m, bin size in x, > 0
  double dz = 1e-3;      ///< m, bin size in z, > 0
  std::size_t nx = 1;    ///< bins in x, >= 1
  std::size_t nz = 1;    ///< bins in z, >= 1
  bool periodic_z = true;  ///< grains near z edges also cover bins across the boundary

  /// Length covered in x, nx dx, m.
  double lx() const { return dx * static_cast<double>(nx); }
  /// Width covered in z (the period when periodic_z), nz dz, m.
  double lz() const { return dz * static_cast<double>(nz); }
  /// Centre of bin i in x, m.
  double x(std::size_t i) const { return x0 + (static_cast<double>(i) + 0.5) * dx; }
  /// Centre of bin k in z, m.
  double z(std::size_t k) const { return z0 + (static_cast<double>(k) + 0.5) * dz; }
  /// Flat index: x fastest (VTK order), h[i + nx * k].
  std::size_t index(std::size_t i, std::size_t k) const { return i + nx * k; }
  /// The most bins a grid may hold (a bound on what a map allocates).
  static constexpr double max_bins = 1e8;
  /// Throws lesdem::Error unless x0, z0 are finite, dx, dz > 0 and 1 <= nx, nz with
  /// nx nz <= max_bins.
  void validate() const {
    require_finite("bed grid x0", x0);
    require_finite("bed grid z0", z0);
    require_positive("bed grid dx", dx);
    require_positive("bed grid dz", dz);
    require_at_least("bed grid nx", static_cast<long long>(nx), 1);
    require_at_least("bed grid nz", static_cast<long long>(nz), 1);
    if (!(static_cast<double>(nx) * static_cast<double>(nz) <= max_bins))
      throw Error(nx >= nz ? "bed grid nx" : "bed grid nz", std::to_string(std::max(nx, nz)),
                  "nx nz <= 1e8 bins (given " + std::to_string(nx) + " x " + std::to_string(nz) + ")");
  }
};

/// h(x, z) over a BedGrid, index h[i + nx*k] (i along x, k along z).
///
/// Definition: h of a bin is the highest point, over the bin's (x, z) rectangle, of the
/// union of the grains' spheres, measured from the floor y_floor (default 0, the bottom
/// wall); a bin no sphere reaches has h = 0. For a sphere of centre (x, y, z) and radius r
/// whose horizontal distance rho to the nearest point of the rectangle is < r, that
/// highest point is y + sqrt(r^2 - rho^2) (y + r when the centre lies over the bin). The
/// definition holds at any bin size: bins much larger than a grain give the tallest grain
/// top in the bin; bins smaller than a grain see the spheres' caps, so a packed layer on
/// the floor reads h close to d with no holes unless the bins are smaller than the gaps
/// between the grains' footprints.
/// Optional smoothing: a separable Gaussian filter of standard deviation `sigma` (m),
/// periodic in z, truncated at 3 sigma and renormalised at the x ends.
class BedHeightMap {
 public:
  /// A map of zero heights over `grid` (validated; throws lesdem::Error when invalid).
  explicit BedHeightMap(BedGrid grid) : grid_(grid) {
    grid_.validate();
    h_.assign(grid_.nx * grid_.nz, 0.0);
  }

  /// Rebuilds the map from grains. positions: interleaved x y z (length 3N), radii: N.
  /// Grains whose sphere does not reach into [x0, x0 + lx) are ignored.
  /// Cost: O(N * bins per grain), serial (an observer called every output interval;
  /// a scatter into shared bins would need per-thread maps for no measurable gain).
  void build(std::span<const double> positions, std::span<const double> radii, double y_floor = 0.0) {
    if (positions.size() != 3 * radii.size())
      throw Error("bed height map positions length", std::to_string(positions.size()),
                  "3 x radii length (" + std::to_string(3 * radii.size()) + ")");
    std::fill(h_.begin(), h_.end(), 0.0);
    const BedGrid& g = grid_;
    for (std::size_t p = 0; p < radii.size(); ++p) {
      const double xc = positions[3 * p], yc = positions[3 * p + 1] - y_floor, zc = positions[3 * p + 2];
      const double r = radii[p];
      if (!(r > 0.0)) continue;
      const long i_lo = static_cast<long>(std::floor((xc - r - g.x0) / g.dx));
      const long i_hi = static_cast<long>(std::floor((xc + r - g.x0) / g.dx));
      const long k_lo = static_cast<long>(std::floor((zc - r - g.z0) / g.dz));
      const long k_hi = static_cast<long>(std::floor((zc + r - g.z0) / g.dz));
      for (long kk = k_lo; kk <= k_hi; ++kk) {
        long k = kk;
        if (g.periodic_z) {
          k %= static_cast<long>(g.nz);
          if (k < 0) k += static_cast<long>(g.nz);
        } else if (k < 0 || k >= static_cast<long>(g.nz)) {
          continue;
        }
        // Rectangle of bin kk in the grain's own (unwrapped) frame.
        const double zb0 = g.z0 + static_cast<double>(kk) * g.dz;
        const double dzn = zc < zb0 ? zb0 - zc : (zc > zb0 + g.dz ? zc - zb0 - g.dz : 0.0);
        for (long i = std::max(i_lo, 0L); i <= std::min(i_hi, static_cast<long>(g.nx) - 1); ++i) {
          const double xb0 = g.x0 + static_cast<double>(i) * g.dx;
          const double dxn = xc < xb0 ? xb0 - xc : (xc > xb0 + g.dx ? xc - xb0 - g.dx : 0.0);
          const double rho2 = dxn * dxn + dzn * dzn;
          if (rho2 >= r * r) continue;
          const double top = yc + std::sqrt(r * r - rho2);
          double& hb = h_[g.index(static_cast<std::size_t>(i), static_cast<std::size_t>(k))];
          hb = std::max(hb, top);
        }
      }
    }
    if (sigma_ > 0.0) smooth();
  }

  /// Gaussian smoothing width (m), applied by build(); 0 (default) = none.
  void set_smoothing(double sigma) {
    require_non_negative("bed height map smoothing sigma", sigma);
    sigma_ = sigma;
  }
  /// Gaussian smoothing width, m (0 = none).
  double smoothing() const { return sigma_; }

  /// The bins.
  const BedGrid& grid() const { return grid_; }
  /// Bins in x.
  std::size_t nx() const { return grid_.nx; }
  /// Bins in z.
  std::size_t nz() const { return grid_.nz; }
  /// Heights, m, x fastest.
  std::span<const double> heights() const { return h_; }
  /// Heights, m, x fastest (writable).
  std::span<double> heights() { return h_; }
  /// Height of bin (i, k), m.
  double operator()(std::size_t i, std::size_t k) const { return h_[grid_.index(i, k)]; }
  /// Height of bin (i, k), m (writable).
  double& operator()(std::size_t i, std::size_t k) { return h_[grid_.index(i, k)]; }

  /// Bilinear interpolation between bin centres (periodic in z, clamped in x), m.
  double height_at(double x, double z) const {
    const BedGrid& g = grid_;
    double fx = (x - g.x0) / g.dx - 0.5;
    fx = std::clamp(fx, 0.0, static_cast<double>(g.nx - 1));
    const std::size_t i0 = std::min(static_cast<std::size_t>(fx), g.nx > 1 ? g.nx - 2 : 0);
    const double ax = g.nx > 1 ? fx - static_cast<double>(i0) : 0.0;
    const std::size_t i1 = g.nx > 1 ? i0 + 1 : 0;
    double fz = (z - g.z0) / g.dz - 0.5;
    std::size_t k0, k1;
    double az;
    if (g.periodic_z) {
      const double n = static_cast<double>(g.nz);
      fz = fz - n * std::floor(fz / n);
      k0 = std::min(static_cast<std::size_t>(fz), g.nz - 1);
      k1 = (k0 + 1) % g.nz;
      az = fz - static_cast<double>(k0);
    } else {
      fz = std::clamp(fz, 0.0, static_cast<double>(g.nz - 1));
      k0 = std::min(static_cast<std::size_t>(fz), g.nz > 1 ? g.nz - 2 : 0);
      k1 = g.nz > 1 ? k0 + 1 : 0;
      az = g.nz > 1 ? fz - static_cast<double>(k0) : 0.0;
    }
    const double a = (*this)(i0, k0) * (1 - ax) + (*this)(i1, k0) * ax;
    const double b = (*this)(i0, k1) * (1 - ax) + (*this)(i1, k1) * ax;
    return a * (1 - az) + b * az;
  }

  /// Bed volume above the floor, m^3 (sum of h times bin area).
  double volume() const {
    double s = 0.0;
    for (double v : h_) s += v;
    return s * grid_.dx * grid_.dz;
  }

 private:
  void smooth() {
    const BedGrid& g = grid_;
    auto kernel = [&](double d) {
      const int half = static_cast<int>(std::ceil(3.0 * sigma_ / d));
      std::vector<double> w(static_cast<std::size_t>(2 * half + 1));
      for (int m = -half; m <= half; ++m) w[static_cast<std::size_t>(m + half)] = std::exp(-0.5 * (m * d / sigma_) * (m * d / sigma_));
      return w;
    };
    const auto wx = kernel(g.dx), wz = kernel(g.dz);
    const long hx = static_cast<long>(wx.size() / 2), hz = static_cast<long>(wz.size() / 2);
    std::vector<double> tmp(h_.size());
    const long nx = static_cast<long>(g.nx), nz = static_cast<long>(g.nz);
    for (long k = 0; k < nz; ++k)
      for (long i = 0; i < nx; ++i) {
        double s = 0.0, ws = 0.0;
        for (long m = -hx; m <= hx; ++m) {
          const long ii = i + m;
          if (ii < 0 || ii >= nx) continue;  // renormalised at the bounded x ends
          const double w = wx[static_cast<std::size_t>(m + hx)];
          s += w * h_[static_cast<std::size_t>(ii + nx * k)];
          ws += w;
        }
        tmp[static_cast<std::size_t>(i + nx * k)] = s / ws;
      }
    for (long k = 0; k < nz; ++k)
      for (long i = 0; i < nx; ++i) {
        double s = 0.0, ws = 0.0;
        for (long m = -hz; m <= hz; ++m) {
          long kk = k + m;
          if (g.periodic_z) kk = ((kk % nz) + nz) % nz;
          else if (kk < 0 || kk >= nz) continue;
          const double w = wz[static_cast<std::size_t>(m + hz)];
          s += w * tmp[static_cast<std::size_t>(i + nx * kk)];
          ws += w;
        }
        h_[static_cast<std::size_t>(i + nx * k)] = s / ws;
      }
  }

  BedGrid grid_;
  std::vector<double> h_;
  double sigma_ = 0.0;
};

/// Writes the map as a .vti image for ParaView: points {nx, 1, nz} at the bin centres
/// (origin x(0), 0, z(0); spacing dx, 1, dz), point array "h" (m) in the map's order.
inline void write_vti(const std::filesystem::path& path, const BedHeightMap& map) {
  const BedGrid& g = map.grid();
  io::VtkImage img;
  img.points[0] = g.nx, img.points[2] = g.nz;
  img.origin[0] = g.x(0), img.origin[2] = g.z(0);
  img.spacing[0] = g.dx, img.spacing[2] = g.dz;
  io::write_vti(path, img, {{"h", map.heights()}});
}

}  // namespace lesdem::analysis
