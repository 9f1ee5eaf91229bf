// SPDX-License-Identifier: MIT
// Plane (x-z) and time averages per wall-normal row: mean velocity and Reynolds stresses,
// folded onto the lower half channel and expressed in wall units (u_tau from the mean
// wall shear of both walls). Each row is summed by one thread: deterministic.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/metrics.hpp"

namespace lesdem::fluid {

/// Running plane + time averages of a channel flow.
class Statistics {
 public:
  static constexpr int nq = 7;  ///< sums per row: u, v, w, uu, vv, ww, uv

  /// Mean profiles on the lower half, y in m, velocities in m/s, stresses in m^2/s^2.
  struct Profile {
    /// Per row j < ny/2 (cell centres): y (m), mean u v w (m/s), Reynolds stresses uu vv ww uv
    /// and k (m^2/s^2).
    ///@{
    std::vector<double> y, u, v, w, uu, vv, ww, uv, k;
    ///@}
    double tau_w = 0;   ///< mean kinematic wall shear stress, m^2/s^2
    double u_tau = 0;   ///< friction velocity sqrt(tau_w), m/s
    double re_tau = 0;  ///< u_tau delta / nu
    double u_bulk = 0;  ///< bulk velocity of the mean profile, m/s
    long long samples = 0;  ///< samples averaged
  };

  Statistics() = default;
  /// Empty averages for a grid of ny rows.
  explicit Statistics(int ny) : ny_(ny), sums_(static_cast<std::size_t>(nq) * ny, 0.0) {}

  /// Adds one sample of the current field (ghosts valid).
  void sample(const Metrics& m, const Field& u, const Field& v, const Field& w) {
    const double inv = 1.0 / (static_cast<double>(m.nx) * m.nz);
    detail::loop("lesdem::fluid::statistics", ny_, static_cast<std::ptrdiff_t>(m.nx) * m.ny * m.nz, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double s[nq];
      row_sums(m, u, v, w, j, s);
      for (int q = 0; q < nq; ++q) sums_[static_cast<std::size_t>(nq * j + q)] += s[q] * inv;
    });
    ++samples_;
  }
  /// The same sample of a field held in z-slabs over the ranks of comm (m: this rank's
  /// planes, nz_total: the whole grid's): each row's sums are added over the ranks (in rank
  /// order: the same bits on every rank) before they are averaged.
  /// \tparam Comm a parallel::Communicator
  template <class Comm>
  void sample(const Metrics& m, const Field& u, const Field& v, const Field& w, const Comm& comm, int nz_total) {
    std::vector<double> rows(sums_.size(), 0.0);
    detail::loop("lesdem::fluid::statistics", ny_, static_cast<std::ptrdiff_t>(m.nx) * m.ny * m.nz,
                 [&](std::ptrdiff_t jj) { row_sums(m, u, v, w, static_cast<int>(jj), rows.data() + nq * jj); });
    comm.sum_in_place(rows);
    const double inv = 1.0 / (static_cast<double>(m.nx) * nz_total);
    for (std::size_t n = 0; n < rows.size(); ++n) sums_[n] += rows[n] * inv;
    ++samples_;
  }

  long long samples() const { return samples_; }  ///< samples taken since reset()
  /// Clears the sums and the sample count.
  void reset() {
    std::fill(sums_.begin(), sums_.end(), 0.0);
    samples_ = 0;
  }
  /// Raw sums (for checkpoints): nq values per row, row-major.
  std::vector<double>& sums() { return sums_; }
  const std::vector<double>& sums() const { return sums_; }  ///< raw sums, read-only
  void set_samples(long long n) { samples_ = n; }  ///< sets the sample count (checkpoint restore)

  /// Averages folded onto the lower half (upper rows mirrored; v and uv change sign).
  Profile profile(const Metrics& m, double nu) const {
    Profile p;
    p.samples = samples_;
    if (samples_ == 0) return p;
    const int nh = ny_ / 2;
    const double n = static_cast<double>(samples_);
    auto mean = [&](int j, int q) { return sums_[static_cast<std::size_t>(nq * j + q)] / n; };
    for (int j = 0; j < nh; ++j) {
      const int jm = ny_ - 1 - j;
      auto side = [&](int jj, double sv) {
        const double U = mean(jj, 0), V = mean(jj, 1) * sv, W = mean(jj, 2);
        return std::array<double, 7>{U, V, W, mean(jj, 3) - U * U, mean(jj, 4) - V * V, mean(jj, 5) - W * W,
                                     sv * mean(jj, 6) - U * V};
      };
      const auto a = side(j, 1.0), b = side(jm, -1.0);
      p.y.push_back(m.yc_of(j));
      p.u.push_back(0.5 * (a[0] + b[0]));
      p.v.push_back(0.5 * (a[1] + b[1]));
      p.w.push_back(0.5 * (a[2] + b[2]));
      p.uu.push_back(0.5 * (a[3] + b[3]));
      p.vv.push_back(0.5 * (a[4] + b[4]));
      p.ww.push_back(0.5 * (a[5] + b[5]));
      p.uv.push_back(0.5 * (a[6] + b[6]));
      p.k.push_back(0.5 * (p.uu.back() + p.vv.back() + p.ww.back()));
    }
    // wall gradient from the parabola through (0, 0), (y0, U0), (y1, U1)
    const double y0 = p.y[0], y1 = p.y[1], u0 = p.u[0], u1 = p.u[1];
    const double dudy = (u0 * y1 * y1 - u1 * y0 * y0) / (y0 * y1 * (y1 - y0));
    p.tau_w = nu * dudy;
    p.u_tau = std::sqrt(std::abs(p.tau_w));
    p.re_tau = p.u_tau * 0.5 * m.ly / nu;
    double ub = 0.0;
    for (int j = 0; j < ny_; ++j) ub += mean(j, 0) * m.dy_of(j);
    p.u_bulk = ub / m.ly;
    return p;
  }

 private:
  // Row j's plane sums of u, v, w, uu, vv, ww, uv into s[0..nq).
  static void row_sums(const Metrics& m, const Field& u, const Field& v, const Field& w, int j, double* out) {
    const auto sj = u.stride_j();
    double s[nq] = {0, 0, 0, 0, 0, 0, 0};  // local: the sums stay in registers
    const double* U = u.data(); const double* V = v.data(); const double* W = w.data();
    for (int k = 0; k < m.nz; ++k) {
      const std::ptrdiff_t c0 = u.index(0, j, k);
      for (int i = 0; i < m.nx; ++i) {
        const std::ptrdiff_t c = c0 + i;
        const double uc = 0.5 * (U[c] + U[c + 1]), vc = 0.5 * (V[c] + V[c + sj]);
        s[0] += U[c];
        s[1] += vc;
        s[2] += W[c];
        s[3] += U[c] * U[c];
        s[4] += 0.5 * (V[c] * V[c] + V[c + sj] * V[c + sj]);
        s[5] += W[c] * W[c];
        s[6] += uc * vc;
      }
    }
    for (int q = 0; q < nq; ++q) out[q] = s[q];
  }
  int ny_ = 0;
  std::vector<double> sums_;
  long long samples_ = 0;
};

}  // namespace lesdem::fluid
