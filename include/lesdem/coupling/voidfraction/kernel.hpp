// SPDX-License-Identifier: MIT
// Kernel void fraction: a Gaussian of standard deviation sigma = smoothing * d centred on
// the grain, integrated exactly over each cell (products of erf differences, so any cell
// size works, from 10x thinner to 4x wider than the grain) and reflected at the walls
// (mirror images across y = 0 and y = ly keep the bed's volume inside the channel).
// Truncated at `cutoff` sigmas and renormalised: weights sum to one to round-off.
// Independent of the grid: the default of the barchan scene, whose wall cells are ~10x
// thinner than a grain.
#pragma once
#include <algorithm>
#include <cmath>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling::voidfraction {

/// Kernel void fraction: a Gaussian of sigma = smoothing d integrated over each cell,
/// reflected at the walls, truncated at cutoff sigmas and renormalised.
struct Kernel {
  using category = void_fraction_method_tag;
  static constexpr bool grid_bound = false;  ///< support follows the grain size, not the grid
  double smoothing = 0.5;  ///< sigma / d; accepted (0.1, 10]; d/2: the most accurate porosity inside a bed on wall-refined grids (bench/coupling study)
  double cutoff = 3.0;     ///< truncation radius in sigmas; accepted [2, 6]

  /// A copy after checking smoothing in (0.1, 10] and cutoff in [2, 6] (throws lesdem::Error).
  Kernel validated() const {
    require_in_range("voidfraction::Kernel.smoothing", smoothing, 0.1, 10.0, {false, true});
    require_in_range("voidfraction::Kernel.cutoff", cutoff, 2.0, 6.0);
    return *this;
  }

  /// Emits the normalised cell integrals of the Gaussian for a grain at x.
  template <class Grid>
  void spread(const Grid& g, const Vec3& x, double radius, WeightSink sink) const {
    const CellIndex id(g);
    const double sigma = smoothing * 2.0 * radius, reach = cutoff * sigma;
    const double inv = 1.0 / (std::sqrt(2.0) * sigma);
    auto cdf = [inv](double t) { return 0.5 * std::erf(t * inv); };
    // x and z: uniform periodic cells; the index range may wrap.
    const double dx = g.dx(), dz = g.dz(), ly = g.ly();
    const int i0 = static_cast<int>(std::floor((x.x() - reach) / dx)), i1 = static_cast<int>(std::floor((x.x() + reach) / dx));
    const int k0 = static_cast<int>(std::floor((x.z() - reach) / dz)), k1 = static_cast<int>(std::floor((x.z() + reach) / dz));
    const int j0 = g.locate_y(x.y() - reach), j1 = g.locate_y(x.y() + reach);
    // Per-direction weights (small fixed-size stacks: reach is a few cells in x and z).
    constexpr int max_cells = 64;
    double wx[max_cells], wz[max_cells];
    const int nxs = std::min(i1 - i0 + 1, max_cells), nzs = std::min(k1 - k0 + 1, max_cells);
    int ix[max_cells], kz[max_cells];  // wrapped (periodic) indices, computed once
    // A cell's integral is the difference of the CDF at its two faces, clipped to the
    // reach: each face's erf is taken once and shared by the cells on both sides.
    auto uniform = [&](double* w, int* index, int count, int first, double h, double centre, int n) {
      double below = cdf(std::max(first * h, centre - reach) - centre);
      for (int a = 0; a < count; ++a) {
        const double above = cdf(std::min((first + a + 1) * h, centre + reach) - centre);
        w[a] = above - below;
        below = above;
        index[a] = ((first + a) % n + n) % n;
      }
    };
    uniform(wx, ix, nxs, i0, dx, x.x(), g.nx());
    uniform(wz, kz, nzs, k0, dz, x.z(), g.nz());
    // y: the grain and its mirror images across both walls (only those within reach),
    // integrated over [yf(j), yf(j+1)] as differences of the CDF at the faces: one erf per
    // face and image instead of two per cell.
    const double yb = -x.y(), yt = 2.0 * ly - x.y();
    const bool bottom = x.y() < reach, top = ly - x.y() < reach;
    // Beyond the reach the CDF is its end value (the images' faces are often there).
    const double c_below = cdf(-reach), c_above = cdf(reach);
    auto face_cdf = [&](double yface, double y0) {
      const double t = yface - y0;
      return t <= -reach ? c_below : t >= reach ? c_above : cdf(t);
    };
    double total = 0.0;
    const std::size_t first = sink.weights->size();
    double c_lo = face_cdf(g.yf(j0), x.y());
    double cb_lo = bottom ? face_cdf(g.yf(j0), yb) : 0.0, ct_lo = top ? face_cdf(g.yf(j0), yt) : 0.0;
    for (int j = j0; j <= j1; ++j) {
      const double yhi = g.yf(j + 1);
      const double c_hi = face_cdf(yhi, x.y());
      const double cb_hi = bottom ? face_cdf(yhi, yb) : 0.0, ct_hi = top ? face_cdf(yhi, yt) : 0.0;
      const double wy = (c_hi - c_lo) + (cb_hi - cb_lo) + (ct_hi - ct_lo);
      c_lo = c_hi, cb_lo = cb_hi, ct_lo = ct_hi;
      if (wy <= 0.0) continue;
      for (int a = 0; a < nxs; ++a) {
        const double wxy = wx[a] * wy;
        for (int c = 0; c < nzs; ++c) {
          const double w = wxy * wz[c];
          if (w <= 0.0) continue;
          sink.add(id(ix[a], j, kz[c]), w);
          total += w;
        }
      }
    }
    // Renormalise the truncated kernel: exact conservation of the grain's volume.
    for (std::size_t n = first; n < sink.weights->size(); ++n) (*sink.weights)[n] /= total;
  }
};
static_assert(VoidFractionMethod<Kernel>);

}  // namespace lesdem::coupling::voidfraction
