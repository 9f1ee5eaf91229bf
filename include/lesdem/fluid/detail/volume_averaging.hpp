// SPDX-License-Identifier: MIT
// What ChannelFlow<..., equations::VolumeAveraged> adds to the incompressible solver: the
// void fraction at centres and faces, its rate of change, the advection correction
// (skew-symmetric form -> (u . grad) u), the source divided by eps, and the projection
// onto div(eps u) = -d eps / dt by preconditioned conjugate gradients (equations/
// volume_averaged.hpp has the equations and what is left out). Over MPI ranks (Comm =
// parallel::Mpi) the fields are the rank's z-slab: ghosts are exchanged between slabs, and the
// projection's inner products and the preconditioner's plane means are reduced over the ranks.
// IWYU pragma: private, include <lesdem/fluid.hpp>
#pragma once
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/equations/volume_averaged.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/metrics.hpp"
#include "lesdem/fluid/operators.hpp"
#include "lesdem/fluid/slab_halo.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/serial.hpp"

namespace lesdem::fluid::detail {

/// The volume-averaged part of a ChannelFlow's state and its kernels (on the slab of this
/// rank of comm; the whole grid with parallel::Serial).
template <class Comm = parallel::Serial>
class VolumeAveraging {
 public:
  VolumeAveraging() = default;
  /// The whole grid of m on one rank.
  VolumeAveraging(const Metrics& m, equations::VolumeAveraged opt)
    requires std::same_as<Comm, parallel::Serial>
      : VolumeAveraging(m, opt, Comm{}, ZSlab{m.nz, 0, m.nz}) {}
  /// m: the metrics of this rank's planes `slab` (the slab's plane count, the whole grid's spacing).
  VolumeAveraging(const Metrics& m, equations::VolumeAveraged opt, Comm comm, ZSlab slab)
      : opt_(opt), comm_(comm), slab_(slab),
        eps_(m.nx, m.ny, m.nz, Staggering::centre), ex_(m.nx, m.ny, m.nz, Staggering::face_x),
        ey_(m.nx, m.ny, m.nz, Staggering::face_y), ez_(m.nx, m.ny, m.nz, Staggering::face_z),
        deps_(m.nx, m.ny, m.nz, Staggering::centre), div_(deps_), b_(deps_), r_(deps_), z_(deps_), d_(deps_),
        q_(deps_) {
    opt_.validate();
    eps_.fill(1.0);
    faces(m);
  }

  const equations::VolumeAveraged& options() const { return opt_; }
  const Field& eps() const { return eps_; }  ///< eps at cell centres, ghosts valid
  /// eps on the faces of one staggering (the arithmetic mean of the two cells; 0 on walls).
  const Field& face_eps(Staggering s) const {
    return s == Staggering::face_x ? ex_ : s == Staggering::face_y ? ey_ : s == Staggering::face_z ? ez_ : eps_;
  }
  int last_iterations() const { return iterations_; }  ///< CG iterations of the last projection

  /// New eps per cell of this rank's planes (c = i + nx (j + ny k), k local, each in (0, 1]); dt (s) since the previous
  /// eps, or 0 when there is none: d eps / dt = (eps - eps_previous) / dt, else 0.
  void set(const Metrics& m, std::span<const double> cells, double dt) {
    const std::size_t n = static_cast<std::size_t>(m.nx) * m.ny * m.nz;
    if (cells.size() != n)
      throw Error("volume-averaged fluid: void-fraction cells", std::to_string(cells.size()), std::to_string(n) + " (nx ny nz)");
    if (!(dt >= 0.0) || !std::isfinite(dt))
      throw Error("volume-averaged fluid: interval since the previous void fraction", lesdem::detail::to_text(dt), ">= 0, finite (s)");
    for (std::size_t c = 0; c < n; ++c)
      if (!(cells[c] > 0.0 && cells[c] <= 1.0))
        throw Error("volume-averaged fluid: void fraction of cell " + std::to_string(c), lesdem::detail::to_text(cells[c]), "(0, 1]");
    const bool rate = has_eps_ && dt > 0.0;
    ops::for_rows("lesdem::fluid::va_set", m, 0, m.ny, [&](int j, int k) {
      const double* e = cells.data() + static_cast<std::size_t>(m.nx) * (j + static_cast<std::size_t>(m.ny) * k);
      for (int i = 0; i < m.nx; ++i) {
        deps_(i, j, k) = rate ? (e[i] - eps_(i, j, k)) / dt : 0.0;
        eps_(i, j, k) = e[i];
      }
    });
    has_eps_ = true;
    faces(m);
  }

  /// H += (1/2) u_f D_f: the skew-symmetric advection of momentum_rhs is the divergence
  /// form minus u / 2 times each control volume's continuity defect D_f; adding it back
  /// leaves (u . grad) u. Ghosts of u, v, w must be valid.
  void correct_advection(const Metrics& m, const Field& u, const Field& v, const Field& w, Field& hu, Field& hv,
                         Field& hw) {
    ops::divergence(m, u, v, w, div_);
    update_ghosts(div_);
    const double* U = u.data(); const double* V = v.data(); const double* W = w.data();
    const double* D = div_.data();
    double* HU = hu.data(); double* HV = hv.data(); double* HW = hw.data();
    const auto sj = u.stride_j(), sk = u.stride_k();
    ops::for_rows("lesdem::fluid::va_advection", m, 0, m.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = u.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) {
        HU[c] += 0.25 * U[c] * (D[c - 1] + D[c]);
        HW[c] += 0.25 * W[c] * (D[c - sk] + D[c]);
      }
      if (j > 0) {
        const double ws = 0.25 * m.dy[j] * m.idyc[j + 1], wn = 0.25 * m.dy[j + 1] * m.idyc[j + 1];
        for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) HV[c] += V[c] * (ws * D[c - sj] + wn * D[c]);
      }
    });
  }

  /// u += dt a / eps_f on interior faces: the fluid of a face holds rho eps_f V_f, so the
  /// momentum a rho V_f dt changes its velocity by a dt / eps_f.
  void add_source(const Metrics& m, Field& u, Field& v, Field& w, const Field& ax, const Field& ay, const Field& az,
                  double dt, int rows = -1) const {
    ops::for_rows("lesdem::fluid::va_source", m, 0, rows < 0 ? m.ny : std::min(rows, m.ny), [&](int j, int k) {
      const std::ptrdiff_t c0 = u.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) {
        u.data()[c] += dt * ax.data()[c] / ex_.data()[c];
        w.data()[c] += dt * az.data()[c] / ez_.data()[c];
      }
      if (j > 0)
        for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) v.data()[c] += dt * ay.data()[c] / ey_.data()[c];
    });
  }

  /// out = div(eps_f u) + d eps / dt at centres (the mass residual; ghosts of u, w valid).
  void mass_residual(const Metrics& m, const Field& u, const Field& v, const Field& w, Field& out) const {
    const double* U = u.data(); const double* V = v.data(); const double* W = w.data();
    const double* X = ex_.data(); const double* Y = ey_.data(); const double* Z = ez_.data();
    const double* R = deps_.data();
    double* O = out.data();
    const auto sj = u.stride_j(), sk = u.stride_k();
    ops::for_rows("lesdem::fluid::va_mass", m, 0, m.ny, [&](int j, int k) {
      const double iy = m.idy[j + 1];
      const std::ptrdiff_t c0 = u.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c)
        O[c] = (X[c + 1] * U[c + 1] - X[c] * U[c]) * m.idx + (Y[c + sj] * V[c + sj] - Y[c] * V[c]) * iy +
               (Z[c + sk] * W[c + sk] - Z[c] * W[c]) * m.idz + R[c];
    });
  }

  /// Projection of a substage of length c = alpha dt: solves div(eps_f grad phi) =
  /// (div(eps_f u) + d eps / dt) / c (its volume mean removed: a closed periodic box keeps
  /// its fluid volume) and sets u -= c grad phi. `phi` holds the first guess on entry (the
  /// previous pressure) and the solution on exit, ghosts valid. Ghosts of u, v, w must be
  /// valid. Throws lesdem::Error when max_iterations do not reach the tolerance.
  template <class Poisson>
  void project(const Metrics& m, Poisson& poisson, Field& u, Field& v, Field& w, Field& phi, double c) {
    if (weights_changed_) poisson.set_row_weights(row_eps_, row_face_eps_), weights_changed_ = false;
    mass_residual(m, u, v, w, b_);
    const double mean = sum(m, b_, b_, true) / m.ly;
    axpby(m, b_, 1.0 / c, -mean / c, b_);  // b = (b - mean) / c
    const double bnorm = std::sqrt(sum(m, b_, b_));
    update_ghosts(phi);
    apply(m, phi, q_);
    combine(m, r_, b_, 1.0, q_, -1.0);  // r = b - L phi
    double rnorm = std::sqrt(sum(m, r_, r_));
    const double goal = opt_.tolerance * std::max(bnorm, rnorm);
    iterations_ = 0;
    if (rnorm > goal && rnorm > 0.0) {
      precondition(m, poisson, z_);
      copy(m, z_, d_);
      double rz = sum(m, r_, z_);
      for (int it = 1;; ++it) {
        update_ghosts(d_);
        const double dq = fused(m, [&](int j, std::ptrdiff_t c0, std::ptrdiff_t c1) {  // q = L d, sum d q
          apply_row(m, d_, q_, j, c0, c1);
          double t = 0.0;
          for (std::ptrdiff_t q = c0; q < c1; ++q) t += d_.data()[q] * q_.data()[q];
          return t;
        });
        const double alpha = rz / dq;
        rnorm = std::sqrt(fused(m, [&](int, std::ptrdiff_t c0, std::ptrdiff_t c1) {  // phi, r updated, sum r^2
          double* P = phi.data(); double* R = r_.data();
          const double* D = d_.data(); const double* Q = q_.data();
          double t = 0.0;
          for (std::ptrdiff_t q = c0; q < c1; ++q) {
            P[q] += alpha * D[q];
            R[q] -= alpha * Q[q];
            t += R[q] * R[q];
          }
          return t;
        }));
        iterations_ = it;
        if (rnorm <= goal) break;
        if (it >= opt_.max_iterations)
          throw Error("VolumeAveraged.max_iterations (pressure residual " + lesdem::detail::to_text(rnorm / std::max(bnorm, 1e-300)) +
                          " of the right-hand side, tolerance " + lesdem::detail::to_text(opt_.tolerance) + ")",
                      std::to_string(opt_.max_iterations), "more iterations, or a larger tolerance or min_void_fraction");
        precondition(m, poisson, z_);
        const double rz_new = sum(m, r_, z_);
        combine(m, d_, z_, 1.0, d_, rz_new / rz);
        rz = rz_new;
      }
    }
    update_ghosts(phi);
    ops::subtract_gradient(m, u, v, w, phi, c);
  }

  /// Writes eps and the flag to a checkpoint writer under `prefix` (the rate follows from
  /// the next set()).
  template <class Writer>
  void save(Writer& wr, const std::string& prefix) const {
    wr.put(prefix + "eps", eps_.span());
    wr.put(prefix + "deps", deps_.span());
    wr.put(prefix + "has_eps", std::int64_t{has_eps_ ? 1 : 0});
  }
  /// Restores what save() wrote.
  template <class Reader>
  void load(const Metrics& m, const Reader& rd, const std::string& prefix) {
    rd.read_into(prefix + "eps", eps_.span());
    rd.read_into(prefix + "deps", deps_.span());
    has_eps_ = rd.get_int64(prefix + "has_eps") != 0;
    faces(m);
  }

 private:
  // Face values from the centres: periodic and wall ghosts of eps first.
  void faces(const Metrics& m) {
    update_ghosts(eps_);
    const double* E = eps_.data();
    double* X = ex_.data(); double* Y = ey_.data(); double* Z = ez_.data();
    const auto sj = eps_.stride_j(), sk = eps_.stride_k();
    ops::for_rows("lesdem::fluid::va_faces", m, 0, m.ny + 1, [&](int j, int k) {
      const std::ptrdiff_t c0 = eps_.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) {
        if (j < m.ny) {
          X[c] = 0.5 * (E[c - 1] + E[c]);
          Z[c] = 0.5 * (E[c - sk] + E[c]);
        }
        Y[c] = j == 0 || j == m.ny ? 0.0 : 0.5 * (E[c - sj] + E[c]);  // no flux through the walls
      }
    });
    fluid::exchange_periodic(ex_, slab_, comm_);
    fluid::exchange_periodic(ey_, slab_, comm_);
    fluid::exchange_periodic(ez_, slab_, comm_);
    // plane means for the preconditioner (walls: 1, they carry no flux either way); each
    // rank's plane sums added over the ranks (rank order: the same weights on every rank)
    std::vector<double>& sums = plane_sums_;  // eps rows, then y-face rows
    sums.assign(2 * (static_cast<std::size_t>(m.ny) + 1), 0.0);
    for (int j = 0; j <= m.ny; ++j) {
      double se = 0.0, sf = 0.0;
      for (int k = 0; k < m.nz; ++k)
        for (int i = 0; i < m.nx; ++i) {
          if (j < m.ny) se += eps_(i, j, k);
          sf += ey_(i, j, k);
        }
      sums[static_cast<std::size_t>(j)] = se, sums[static_cast<std::size_t>(m.ny + 1 + j)] = sf;
    }
    comm_.sum_in_place(sums);
    row_eps_.assign(static_cast<std::size_t>(m.ny), 0.0);
    row_face_eps_.assign(static_cast<std::size_t>(m.ny) + 1, 1.0);
    const double per = 1.0 / (static_cast<double>(m.nx) * slab_.nz_total);
    for (int j = 0; j <= m.ny; ++j) {
      if (j < m.ny) row_eps_[j] = sums[static_cast<std::size_t>(j)] * per;
      if (j > 0 && j < m.ny) row_face_eps_[j] = sums[static_cast<std::size_t>(m.ny + 1 + j)] * per;
    }
    weights_changed_ = true;
  }
  // out = L_eps phi = div(eps_f grad phi) on the cells [c0, c1) of row j: the operator of
  // the projection (phi's ghosts valid).
  void apply_row(const Metrics& m, const Field& phi, Field& out, int j, std::ptrdiff_t c0, std::ptrdiff_t c1) const {
    const double* P = phi.data();
    const double* X = ex_.data(); const double* Y = ey_.data(); const double* Z = ez_.data();
    double* O = out.data();
    const auto sj = phi.stride_j(), sk = phi.stride_k();
    const double ix2 = m.idx * m.idx, iz2 = m.idz * m.idz;
    const double iy = m.idy[j + 1], in = m.idyc[j + 2], is = m.idyc[j + 1];
    for (std::ptrdiff_t c = c0; c < c1; ++c)
      O[c] = (X[c + 1] * (P[c + 1] - P[c]) - X[c] * (P[c] - P[c - 1])) * ix2 +
             (Y[c + sj] * (P[c + sj] - P[c]) * in - Y[c] * (P[c] - P[c - sj]) * is) * iy +
             (Z[c + sk] * (P[c + sk] - P[c]) - Z[c] * (P[c] - P[c - sk])) * iz2;
  }
  void apply(const Metrics& m, const Field& phi, Field& out) const {
    ops::for_rows("lesdem::fluid::va_laplacian", m, 0, m.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = phi.index(0, j, k);
      apply_row(m, phi, out, j, c0, c0 + m.nx);
    });
  }
  // Runs kernel(j, c0, c1) over every x-row of interior cells (one thread per j-plane, a
  // fixed order: deterministic) and returns the volume-weighted sum of what it returns, / (dx dz).
  template <class Kernel>
  double fused(const Metrics& m, Kernel&& kernel) const {
    const std::ptrdiff_t work = static_cast<std::ptrdiff_t>(m.nx) * m.ny * m.nz;
    const double s = detail::reduce("lesdem::fluid::va_fused", m.ny, work, 0.0, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double t = 0.0;
      for (int k = 0; k < m.nz; ++k) {
        const std::ptrdiff_t c0 = eps_.index(0, j, k);
        t += kernel(j, c0, c0 + m.nx);
      }
      return t * m.dy[j + 1];
    });
    return comm_.sum(s) / (static_cast<double>(m.nx) * slab_.nz_total);
  }
  // z = M^-1 r, M = div(eps_row grad) with eps_row the plane mean of eps per row (and per
  // y-face), which the direct solver inverts exactly: a flat bed converges at once, a local
  // pile in about as many iterations as eps_max / eps_min asks. (Tried and dropped: the
  // symmetric scaling E^-1/2 L^-1 E^-1/2, E = diag(eps), which needs about twice the
  // iterations over a pile whose surface is a cell or two thick.)
  template <class Poisson>
  void precondition(const Metrics&, Poisson& poisson, Field& z) {
    poisson.solve_weighted(r_, z);
  }
  // Volume-weighted sum of a b (or of a alone when `plain_a`) over interior cells, / (dx dz).
  double sum(const Metrics& m, const Field& a, const Field& b, bool plain_a = false) const {
    const std::ptrdiff_t work = static_cast<std::ptrdiff_t>(m.nx) * m.ny * m.nz;
    const double* A = a.data(); const double* B = b.data();
    const double s = detail::reduce("lesdem::fluid::va_dot", m.ny, work, 0.0, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double t = 0.0;
      for (int k = 0; k < m.nz; ++k) {
        const std::ptrdiff_t c0 = a.index(0, j, k);
        if (plain_a)
          for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) t += A[c];
        else
          for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) t += A[c] * B[c];
      }
      return t * m.dy[j + 1];
    });
    return comm_.sum(s) / (static_cast<double>(m.nx) * slab_.nz_total);
  }
  // Wall ghosts, then the periodic images (over the slabs with MPI).
  void update_ghosts(Field& f) const { fluid::update_ghosts(f, slab_, comm_); }
  // out = alpha a + beta b (interior).
  static void combine(const Metrics& m, Field& out, const Field& a, double alpha, const Field& b, double beta) {
    const double* A = a.data(); const double* B = b.data();
    double* O = out.data();
    ops::for_rows("lesdem::fluid::va_axpy", m, 0, m.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = out.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) O[c] = alpha * A[c] + beta * B[c];
    });
  }
  // out = alpha a + beta (interior).
  static void axpby(const Metrics& m, const Field& a, double alpha, double beta, Field& out) {
    const double* A = a.data();
    double* O = out.data();
    ops::for_rows("lesdem::fluid::va_scale", m, 0, m.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = out.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m.nx; ++c) O[c] = alpha * A[c] + beta;
    });
  }
  static void copy(const Metrics& m, const Field& a, Field& out) { combine(m, out, a, 1.0, a, 0.0); }

  equations::VolumeAveraged opt_{};
  [[no_unique_address]] Comm comm_{};
  ZSlab slab_{};
  Field eps_, ex_, ey_, ez_, deps_, div_, b_, r_, z_, d_, q_;
  std::vector<double> row_eps_, row_face_eps_;  // plane means of eps: the preconditioner's weights
  std::vector<double> plane_sums_;  // faces() scratch: the rank's plane sums before the reduction
  bool has_eps_ = false, weights_changed_ = true;
  int iterations_ = 0;
};

}  // namespace lesdem::fluid::detail
