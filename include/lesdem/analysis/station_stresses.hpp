// SPDX-License-Identifier: MIT
// Mean velocity and Reynolds stresses on vertical lines of cells ("stations") of a channel
// flow, accumulated over fluid samples: the paper's profiles of -u'v' along a dune's
// symmetry plane over a fixed bed (its Fig. 8).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "lesdem/core/error.hpp"

namespace lesdem::analysis {

/// Sums of u, v, uu, vv, uv at the cell centres of the stations x = xs[q] (periodic in x) in
/// the plane of cells containing z, every j; u and v are face values averaged to the centre.
class StationStresses {
 public:
  /// The moments of one cell, m/s and m^2/s^2.
  struct Moments {
    double u_mean = 0;  ///< mean u, m/s
    double v_mean = 0;  ///< mean v, m/s
    double uu = 0;      ///< covariance u'u', m^2/s^2
    double vv = 0;      ///< covariance v'v', m^2/s^2
    double uv = 0;      ///< covariance u'v', m^2/s^2
  };

  /// \param grid the flow's grid (nx, ny, nz, dx, dz)
  /// \param xs station positions, m (wrapped into the periodic length)
  /// \param z the plane's position, m (clamped to the grid)
  template <class Grid>
  StationStresses(const Grid& grid, const std::vector<double>& xs, double z) : ny_(grid.ny()) {
    if (xs.empty()) throw Error("StationStresses stations", "0", "at least 1");
    const int nx = grid.nx();
    k_ = std::clamp(static_cast<int>(std::floor(z / grid.dz())), 0, grid.nz() - 1);
    for (double x : xs) i_.push_back(((static_cast<int>(std::floor(x / grid.dx())) % nx) + nx) % nx);
    sums_.assign(5 * i_.size() * static_cast<std::size_t>(ny_), 0.0);
  }

  /// Adds the flow's current velocity (fluid.u(), fluid.v() with (i, j, k) access).
  /// A flow in z slabs over MPI ranks: the rank holding the plane adds it, every rank counts
  /// the sample; combine() then gives every rank the plane's sums.
  template <class Fluid>
  void sample(const Fluid& f) {
    int k = k_;
    if constexpr (requires { f.slab(); }) {
      if (!f.slab().holds(k_)) {
        ++samples_;
        return;
      }
      k = k_ - f.slab().k_begin;
    }
    for (std::size_t q = 0; q < i_.size(); ++q)
      for (int j = 0; j < ny_; ++j) {
        const int i = i_[q];
        const double u = 0.5 * (f.u()(i, j, k) + f.u()(i + 1, j, k)), v = 0.5 * (f.v()(i, j, k) + f.v()(i, j + 1, k));
        double* s = &sums_[5 * (q * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j))];
        s[0] += u, s[1] += v, s[2] += u * u, s[3] += v * v, s[4] += u * v;
      }
    ++samples_;
  }

  /// Over MPI ranks, once after the last sample: the plane holder's sums on every rank (the
  /// others hold zeros). Collective; on one rank (parallel::Serial) nothing changes.
  template <class Comm>
  void combine(const Comm& comm) {
    comm.sum_in_place(sums_);
  }

  long long samples() const { return samples_; }       ///< samples added
  std::size_t stations() const { return i_.size(); }  ///< number of stations
  int cell_x(std::size_t q) const { return i_[q]; }   ///< x cell of station q
  int cell_z() const { return k_; }                   ///< z cell of the plane
  /// The moments at station q, cell row j (over max(samples, 1)).
  Moments at(std::size_t q, int j) const {
    const double* s = &sums_[5 * (q * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j))];
    const double n = static_cast<double>(std::max<long long>(samples_, 1));
    Moments m;
    m.u_mean = s[0] / n, m.v_mean = s[1] / n;
    m.uu = s[2] / n - m.u_mean * m.u_mean, m.vv = s[3] / n - m.v_mean * m.v_mean, m.uv = s[4] / n - m.u_mean * m.v_mean;
    return m;
  }

 private:
  int ny_ = 0, k_ = 0;
  std::vector<int> i_;
  std::vector<double> sums_;
  long long samples_ = 0;
};

}  // namespace lesdem::analysis
