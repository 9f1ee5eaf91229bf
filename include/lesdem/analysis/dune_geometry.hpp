// SPDX-License-Identifier: MIT
// Geometry of a single dune from a bed height map: footprint above a threshold height,
// outline, centroid, length L, width W, crest, lee-side toe, horn tips and horn length
// L_h (definitions follow Alvarez & Franklin; see docs/analysis-notes.md).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/core/error.hpp"

namespace lesdem::analysis {

/// Options of measure_dune().
struct DuneOptions {
  /// Footprint threshold height, m, > 0: the dune is where h > threshold. With grains of
  /// diameter d on a bare floor, 1.5 d to 2 d excludes a single layer of loose grains.
  double threshold = 1e-3;
  /// Keep only the largest 4-connected footprint component (by volume), so loose grains
  /// and debris far from the dune do not stretch L and W. Default true.
  bool largest_component_only = true;
  /// Minimum horn length, m, for horns to count as detected; <= 0 (default) selects
  /// max(2 dx, 0.05 L).
  double horn_min_length = 0.0;
};

/// A point of the (x, z) plane, m.
struct PointXZ {
  /// Streamwise (x) and transverse (z) coordinates, m.
  ///@{
  double x = 0.0, z = 0.0;
  ///@}
};

/// Measurements of one dune (all lengths m, flow along +x, z transverse).
///
/// Definitions (docs/analysis-notes.md has the references):
/// - footprint: bins with h > threshold (largest component unless disabled);
/// - outline: the threshold crossings of h along grid lines between a footprint bin and a
///   neighbour outside it (linear interpolation; the vertices marching squares would use);
/// - centroid (xc, zc): area-weighted centroid of the footprint (what top-view images
///   give); volume_centroid: weighted by h;
/// - L = x_max - x_min and W = z_max - z_min over the outline (horns included in L);
/// - symmetry line: z = zc; centreline profile h(x, zc) (linear in z between bins);
/// - crest: maximum of the centreline profile (parabolic refinement);
/// - lee toe x_lee: first threshold crossing of the centreline profile downstream of the
///   crest (the foot of the slip face on the symmetry line); stoss toe likewise upstream;
/// - horn tips: downstream-most outline point on each side (z < zc, z > zc);
/// - L_h = mean over the two sides of (x_tip - x_lee), the streamwise distance from the
///   lee-side toe on the symmetry line to the horn tips; horns_detected when both sides
///   exceed horn_min_length.
/// z values are unwrapped around the dune (the periodic seam is moved into the widest
/// bare gap), then centroid and tips are wrapped back into [z0, z0 + lz).
struct DuneGeometry {
  bool found = false;          ///< false when no bin exceeds the threshold
  double threshold = 0.0;      ///< footprint threshold used, m
  double area = 0.0;           ///< footprint area, m^2
  double volume = 0.0;         ///< bed volume above the floor over the footprint, m^3
  PointXZ centroid;            ///< area-weighted
  PointXZ volume_centroid;     ///< h-weighted
  /// Bounds of the outline, m (z unwrapped).
  ///@{
  double x_min = 0.0, x_max = 0.0, z_min = 0.0, z_max = 0.0;
  ///@}
  double length = 0.0;         ///< L, m
  double width = 0.0;          ///< W, m
  /// Crest position x and height h on the centreline profile, m.
  ///@{
  double x_crest = 0.0, h_crest = 0.0;
  ///@}
  /// Stoss (upstream) and lee (downstream) toes on the symmetry line, m.
  ///@{
  double x_stoss = 0.0, x_lee = 0.0;
  ///@}
  double centreline_length = 0.0;     ///< x_lee - x_stoss
  PointXZ horn_tip[2];                ///< [0]: z < zc side, [1]: z > zc side
  double horn_length_side[2] = {0.0, 0.0};  ///< x_tip - x_lee per side ([0]: z < zc), m
  double horn_length = 0.0;           ///< L_h
  bool horns_detected = false;       ///< both sides exceed horn_min_length
  bool spans_width = false;           ///< footprint touches every z column (W = lz)
  std::vector<PointXZ> outline;       ///< z wrapped into the domain
  std::vector<std::uint8_t> footprint;  ///< 1 in footprint bins, index i + nx k
  /// Centreline profile h(x, zc): bin-centre x and height h, m.
  ///@{
  std::vector<double> centreline_x, centreline_h;
  ///@}
  BedGrid grid;                       ///< bins of the measured map

  /// -1 / +1 when (x, z) lies in the footprint downstream of the lee toe on the z < zc /
  /// z > zc side (a horn), 0 otherwise.
  int horn_side(double x, double z) const {
    if (!found || x <= x_lee || x < grid.x0 || x >= grid.x0 + grid.lx()) return 0;
    const auto i = static_cast<std::size_t>((x - grid.x0) / grid.dx);
    double zz = z - grid.z0;
    if (grid.periodic_z) zz -= grid.lz() * std::floor(zz / grid.lz());
    if (zz < 0.0 || zz >= grid.lz()) return 0;
    const auto k = std::min(static_cast<std::size_t>(zz / grid.dz), grid.nz - 1);
    if (!footprint[grid.index(std::min(i, grid.nx - 1), k)]) return 0;
    double dz = z - centroid.z;
    if (grid.periodic_z) dz -= grid.lz() * std::round(dz / grid.lz());
    return dz < 0.0 ? -1 : 1;
  }
};

/// Measures the dune on `map` (see DuneGeometry for every definition).
inline DuneGeometry measure_dune(const BedHeightMap& map, const DuneOptions& opt = {}) {
  require_positive("dune threshold height", opt.threshold);
  require_finite("dune horn_min_length", opt.horn_min_length);
  const BedGrid& g = map.grid();
  const std::size_t nx = g.nx, nz = g.nz, n = nx * nz;
  const double thr = opt.threshold;
  DuneGeometry d;
  d.threshold = thr;
  d.grid = g;
  std::vector<std::uint8_t> m(n, 0);
  std::size_t count = 0;
  for (std::size_t c = 0; c < n; ++c) count += (m[c] = map.heights()[c] > thr ? 1 : 0);
  if (count == 0) return d;

  // Largest 4-connected component (periodic in z), by volume.
  if (opt.largest_component_only) {
    std::vector<int> label(n, -1);
    std::vector<std::size_t> stack;
    int best = -1, lab = 0;
    double best_vol = -1.0;
    for (std::size_t s = 0; s < n; ++s) {
      if (!m[s] || label[s] >= 0) continue;
      double vol = 0.0;
      stack.assign(1, s);
      label[s] = lab;
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        vol += map.heights()[c];
        const std::size_t i = c % nx, k = c / nx;
        std::size_t nb[4];
        int nn = 0;
        if (i > 0) nb[nn++] = c - 1;
        if (i + 1 < nx) nb[nn++] = c + 1;
        if (k > 0) nb[nn++] = c - nx;
        else if (g.periodic_z && nz > 1) nb[nn++] = i + nx * (nz - 1);
        if (k + 1 < nz) nb[nn++] = c + nx;
        else if (g.periodic_z && nz > 1) nb[nn++] = i;
        for (int q = 0; q < nn; ++q)
          if (m[nb[q]] && label[nb[q]] < 0) {
            label[nb[q]] = lab;
            stack.push_back(nb[q]);
          }
      }
      if (vol > best_vol) best_vol = vol, best = lab;
      ++lab;
    }
    for (std::size_t c = 0; c < n; ++c) m[c] = label[c] == best ? 1 : 0;
  }

  // Unwrap z: put the periodic seam in the widest run of empty columns.
  std::vector<std::uint8_t> col(nz, 0);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx && !col[k]; ++i) col[k] = m[i + nx * k];
  std::size_t k_start = 0;
  if (g.periodic_z) {
    std::size_t best_len = 0, best_end = 0, run = 0;
    bool any_empty = false;
    for (std::size_t q = 0; q < 2 * nz; ++q) {  // two passes handle a run across the seam
      const std::size_t k = q % nz;
      if (!col[k]) {
        any_empty = true;
        run = std::min(run + 1, nz);
        if (run > best_len) best_len = run, best_end = k;
      } else {
        run = 0;
      }
    }
    if (any_empty) k_start = (best_end + 1) % nz;
    d.spans_width = !any_empty;
  } else {
    d.spans_width = std::all_of(col.begin(), col.end(), [](std::uint8_t v) { return v != 0; });
  }
  // Unwrapped position of column k: z0 + (u + k_start + 0.5) dz, u = (k - k_start) mod nz.
  auto zu = [&](std::size_t k) {
    const std::size_t u = (k + nz - k_start) % nz;
    return g.z0 + (static_cast<double>(k_start + u) + 0.5) * g.dz;
  };
  auto wrap_z = [&](double z) {
    if (!g.periodic_z) return z;
    return z - g.lz() * std::floor((z - g.z0) / g.lz());
  };

  // Area and volume, centroids.
  double sx = 0, sz = 0, shx = 0, shz = 0, sh = 0;
  std::size_t cells = 0;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t c = i + nx * k;
      if (!m[c]) continue;
      const double h = map.heights()[c];
      ++cells;
      sx += g.x(i), sz += zu(k);
      sh += h, shx += h * g.x(i), shz += h * zu(k);
    }
  d.found = true;
  d.area = static_cast<double>(cells) * g.dx * g.dz;
  d.volume = sh * g.dx * g.dz;
  const double zc_unwrapped = sz / static_cast<double>(cells);
  d.centroid = {sx / static_cast<double>(cells), wrap_z(zc_unwrapped)};
  d.volume_centroid = {shx / sh, wrap_z(shz / sh)};

  // Outline: threshold crossings between footprint bins and their outside neighbours.
  d.x_min = d.z_min = std::numeric_limits<double>::infinity();
  d.x_max = d.z_max = -std::numeric_limits<double>::infinity();
  double tip_x[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double tip_z[2] = {0.0, 0.0};
  auto crossing = [&](double xa, double za, double ha, double xb, double zb, double hb) {
    const double t = hb < thr ? (ha - thr) / (ha - hb) : 0.5;
    const double x = xa + t * (xb - xa), z = za + t * (zb - za);
    d.x_min = std::min(d.x_min, x), d.x_max = std::max(d.x_max, x);
    d.z_min = std::min(d.z_min, z), d.z_max = std::max(d.z_max, z);
    const int side = z < zc_unwrapped ? 0 : 1;
    if (x > tip_x[side]) tip_x[side] = x, tip_z[side] = z;
    d.outline.push_back({x, wrap_z(z)});
  };
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t c = i + nx * k;
      if (!m[c]) continue;
      const double x = g.x(i), z = zu(k), h = map.heights()[c];
      // x neighbours; the bounded x ends close the outline at the domain edge.
      if (i == 0) crossing(x, z, h, g.x0, z, thr);
      else if (!m[c - 1]) crossing(x, z, h, x - g.dx, z, map.heights()[c - 1]);
      if (i + 1 == nx) crossing(x, z, h, g.x0 + g.lx(), z, thr);
      else if (!m[c + 1]) crossing(x, z, h, x + g.dx, z, map.heights()[c + 1]);
      // z neighbours (periodic or closed at the z edges).
      const bool has_lo = k > 0 || g.periodic_z, has_hi = k + 1 < nz || g.periodic_z;
      const std::size_t klo = (k + nz - 1) % nz, khi = (k + 1) % nz;
      if (!has_lo) crossing(x, z, h, x, g.z0, thr);
      else if (!m[i + nx * klo]) crossing(x, z, h, x, z - g.dz, map.heights()[i + nx * klo]);
      if (!has_hi) crossing(x, z, h, x, g.z0 + g.lz(), thr);
      else if (!m[i + nx * khi]) crossing(x, z, h, x, z + g.dz, map.heights()[i + nx * khi]);
    }
  d.length = d.x_max - d.x_min;
  d.width = d.spans_width ? g.lz() : d.z_max - d.z_min;

  // Centreline profile h(x, zc): footprint heights, linear in z between bin columns.
  auto hm = [&](std::size_t i, std::size_t k) {
    const std::size_t c = i + nx * k;
    const double h = map.heights()[c];
    return m[c] ? h : std::min(h, thr);  // other components never rise above the threshold
  };
  const double fz = (zc_unwrapped - g.z0) / g.dz - 0.5;  // unwrapped fractional column
  const double fz0 = std::floor(fz);
  const double az = fz - fz0;
  auto column = [&](double f) -> long {
    long k = static_cast<long>(f);
    if (g.periodic_z) return ((k % static_cast<long>(nz)) + static_cast<long>(nz)) % static_cast<long>(nz);
    return std::clamp(k, 0L, static_cast<long>(nz) - 1);
  };
  const auto ka = static_cast<std::size_t>(column(fz0)), kb = static_cast<std::size_t>(column(fz0 + 1));
  d.centreline_x.resize(nx);
  d.centreline_h.resize(nx);
  std::size_t ic = 0;
  for (std::size_t i = 0; i < nx; ++i) {
    d.centreline_x[i] = g.x(i);
    d.centreline_h[i] = (1.0 - az) * hm(i, ka) + az * hm(i, kb);
    if (d.centreline_h[i] > d.centreline_h[ic]) ic = i;
  }
  const auto& hc = d.centreline_h;
  d.x_crest = g.x(ic);
  d.h_crest = hc[ic];
  if (ic > 0 && ic + 1 < nx) {
    const double a = hc[ic - 1], b = hc[ic], c = hc[ic + 1], den = a - 2 * b + c;
    if (den < 0.0) {
      const double s = 0.5 * (a - c) / den;
      d.x_crest += s * g.dx;
      d.h_crest = b - 0.25 * (a - c) * s;
    }
  }
  if (d.h_crest > thr) {
    std::size_t i = ic;
    while (i + 1 < nx && hc[i + 1] > thr) ++i;
    d.x_lee = i + 1 < nx ? g.x(i) + (hc[i] - thr) / (hc[i] - hc[i + 1]) * g.dx : g.x0 + g.lx();
    i = ic;
    while (i > 0 && hc[i - 1] > thr) --i;
    d.x_stoss = i > 0 ? g.x(i) - (hc[i] - thr) / (hc[i] - hc[i - 1]) * g.dx : g.x0;
  } else {  // the symmetry line misses the footprint (e.g. two separate horns only)
    d.x_lee = d.x_stoss = d.centroid.x;
  }
  d.centreline_length = d.x_lee - d.x_stoss;

  const double min_h = opt.horn_min_length > 0.0 ? opt.horn_min_length : std::max(2.0 * g.dx, 0.05 * d.length);
  for (int s = 0; s < 2; ++s) {
    if (!std::isfinite(tip_x[s])) tip_x[s] = d.x_lee, tip_z[s] = zc_unwrapped;
    d.horn_tip[s] = {tip_x[s], wrap_z(tip_z[s])};
    d.horn_length_side[s] = std::max(0.0, tip_x[s] - d.x_lee);
  }
  d.horn_length = 0.5 * (d.horn_length_side[0] + d.horn_length_side[1]);
  d.horns_detected = d.horn_length_side[0] > min_h && d.horn_length_side[1] > min_h;
  d.footprint = std::move(m);
  return d;
}

}  // namespace lesdem::analysis
