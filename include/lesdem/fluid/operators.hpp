// SPDX-License-Identifier: MIT
// The staggered second-order operators on the stretched channel grid: divergence, pressure
// gradient, skew-symmetric (energy-conserving) advection and the viscous term, constant
// nu or variable nu + nu_t in full stress form. Free functions over Fields so that tests
// check them at operator level. All fields of one grid share one offset per (i, j, k).
#pragma once
#include <algorithm>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid/column_set.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/metrics.hpp"

namespace lesdem::fluid::ops {

/// Calls kernel(j, k) over interior rows j in [j0, j1), k in [0, nz), split across threads.
template <class Kernel>
void for_rows(std::string_view label, const Metrics& m, int j0, int j1, Kernel&& kernel) {
  const int nj = j1 - j0;
  if (nj <= 0) return;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(nj) * m.nz;
  detail::loop(label, rows, rows * m.nx, [&](std::ptrdiff_t r) {
    kernel(j0 + static_cast<int>(r % nj), static_cast<int>(r / nj));
  });
}

/// out = scale * div(u) at cell centres (interior). Ghosts of u, v, w must be valid
/// (only interior faces are read in fact: div uses faces i, i+1 of cell i).
inline void divergence(const Metrics& m, const Field& u, const Field& v, const Field& w, Field& out,
                       double scale = 1.0) {
  const double* U = u.data(); const double* V = v.data(); const double* W = w.data();
  double* O = out.data();
  const auto sj = u.stride_j(), sk = u.stride_k();
  for_rows("lesdem::fluid::divergence", m, 0, m.ny, [&](int j, int k) {
    const double ix = m.idx * scale, iy = m.idy[j + 1] * scale, iz = m.idz * scale;
    const std::ptrdiff_t c0 = u.index(0, j, k);
    for (int i = 0; i < m.nx; ++i) {
      const std::ptrdiff_t c = c0 + i;
      O[c] = (U[c + 1] - U[c]) * ix + (V[c + sj] - V[c]) * iy + (W[c + sk] - W[c]) * iz;
    }
  });
}

namespace segmented {
// Segmented = false is the whole-row loop as the fluid runs it (bounds 0 and nx known to the
// compiler); true visits a ColumnSet's segments.
template <bool Segmented>
void subtract_gradient_rows(const Metrics& m, Field& u, Field& v, Field& w, const Field& p, double c, int j_end,
                            const ColumnSet* columns) {
  double* U = u.data(); double* V = v.data(); double* W = w.data();
  const double* P = p.data();
  const auto sj = u.stride_j(), sk = u.stride_k();
  for_rows("lesdem::fluid::project", m, 0, j_end < 0 ? m.ny : std::min(j_end, m.ny), [&](int j, int k) {
    const double cx = c * m.idx, cz = c * m.idz, cy = j > 0 ? c * m.idyc[j + 1] : 0.0;
    const std::ptrdiff_t c0 = u.index(0, j, k);
    const RowSegments seg = Segmented ? columns->row(k) : RowSegments{nullptr, nullptr, 1, m.nx};
    for (int s = 0; s < seg.count; ++s) {
      const int i_begin = Segmented ? seg.begins[s] : 0, i_end = Segmented ? seg.ends[s] : m.nx;
      for (int i = i_begin; i < i_end; ++i) {
        const std::ptrdiff_t q = c0 + i;
        U[q] -= cx * (P[q] - P[q - 1]);
        W[q] -= cz * (P[q] - P[q - sk]);
        V[q] -= cy * (P[q] - P[q - sj]);
      }
    }
  });
}
}  // namespace segmented

/// u -= c grad(p) on every interior face (v on j = 1..ny-1; wall faces stay 0). Needs p's
/// periodic ghosts (i = -1, k = -1). Rows j < j_end only (-1: all) and, given `columns`,
/// only the faces of those cell columns.
inline void subtract_gradient(const Metrics& m, Field& u, Field& v, Field& w, const Field& p, double c, int j_end = -1,
                              const ColumnSet* columns = nullptr) {
  if (columns) segmented::subtract_gradient_rows<true>(m, u, v, w, p, c, j_end, columns);
  else segmented::subtract_gradient_rows<false>(m, u, v, w, p, c, j_end, nullptr);
}

/// Which terms momentum_rhs computes.
struct RhsTerms {
  bool advection = true;              ///< skew-symmetric advection; default true
  bool diffusion = true;              ///< viscous (and SGS) diffusion; default true
  bool wall_normal_diffusion = true;  ///< false: d/dy(nu d u_i/dy) left to an implicit solve
  int j_end = -1;                     ///< compute rows j < j_end only (-1: all); the coupling's near-bed fields
  const ColumnSet* columns = nullptr; ///< compute these cell columns only (null: all); where the coupling's grains sit
};

namespace segmented {
template <bool Variable, bool Segmented>
void momentum_rhs_rows(const Metrics& m, const Field& u, const Field& v, const Field& w, double nu, const Field* nut, Field& hu,
                       Field& hv, Field& hw, const RhsTerms& terms) {
  const double* U = u.data(); const double* V = v.data(); const double* W = w.data();
  const double* N = Variable ? nut->data() : nullptr;
  double* HU = hu.data(); double* HV = hv.data(); double* HW = hw.data();
  const auto sj = u.stride_j(), sk = u.stride_k();
  const double idx = m.idx, idz = m.idz, idx2 = m.idx * m.idx, idz2 = m.idz * m.idz;
  const double adv = terms.advection ? 1.0 : 0.0, dif = terms.diffusion ? 1.0 : 0.0;
  const double dify = terms.wall_normal_diffusion ? dif : 0.0;
  for_rows("lesdem::fluid::momentum_rhs", m, 0, terms.j_end < 0 ? m.ny : std::min(terms.j_end, m.ny), [&](int j, int k) {
    const double idyj = m.idy[j + 1], idycn = m.idyc[j + 2], idycs = m.idyc[j + 1];
    const double dyj = m.dy[j + 1], dys = m.dy[j];  // dy(j), dy(j-1)
    const std::ptrdiff_t c0 = u.index(0, j, k);
    const bool vrow = j > 0;  // v faces j = 1..ny-1 are unknowns
    const double hdyc = vrow ? 0.5 * m.idyc[j + 1] : 0.0;
    const RowSegments seg = Segmented ? terms.columns->row(k) : RowSegments{nullptr, nullptr, 1, m.nx};
    for (int s = 0; s < seg.count; ++s) {
      const int i_begin = Segmented ? seg.begins[s] : 0, i_end = Segmented ? seg.ends[s] : m.nx;
      for (int i = i_begin; i < i_end; ++i) {
        const std::ptrdiff_t c = c0 + i;
        // ---------------- u at (i dx, yc(j), (k+1/2) dz)
        {
          const double fe = 0.5 * (U[c] + U[c + 1]), fw = 0.5 * (U[c - 1] + U[c]);
          const double fn = 0.5 * (V[c + sj] + V[c + sj - 1]), fs = 0.5 * (V[c] + V[c - 1]);
          const double ft = 0.5 * (W[c + sk] + W[c + sk - 1]), fb = 0.5 * (W[c] + W[c - 1]);
          const double conv = 0.5 * ((fe * U[c + 1] - fw * U[c - 1]) * idx + (fn * U[c + sj] - fs * U[c - sj]) * idyj +
                                     (ft * U[c + sk] - fb * U[c - sk]) * idz);
          double d;
          if constexpr (!Variable) {
            d = nu * ((U[c + 1] - 2.0 * U[c] + U[c - 1]) * idx2 + (U[c + sk] - 2.0 * U[c] + U[c - sk]) * idz2) +
                dify * nu * ((U[c + sj] - U[c]) * idycn - (U[c] - U[c - sj]) * idycs) * idyj;
          } else {
            const double ne = nu + N[c], nw = nu + N[c - 1];
            const double nn = nu + 0.25 * (N[c] + N[c - 1] + N[c + sj] + N[c + sj - 1]);
            const double ns = nu + 0.25 * (N[c] + N[c - 1] + N[c - sj] + N[c - sj - 1]);
            const double nt = nu + 0.25 * (N[c] + N[c - 1] + N[c + sk] + N[c + sk - 1]);
            const double nb = nu + 0.25 * (N[c] + N[c - 1] + N[c - sk] + N[c - sk - 1]);
            d = 2.0 * (ne * (U[c + 1] - U[c]) - nw * (U[c] - U[c - 1])) * idx2 +
                (nn * (dify * (U[c + sj] - U[c]) * idycn + (V[c + sj] - V[c + sj - 1]) * idx) -
                 ns * (dify * (U[c] - U[c - sj]) * idycs + (V[c] - V[c - 1]) * idx)) * idyj +
                (nt * ((U[c + sk] - U[c]) * idz + (W[c + sk] - W[c + sk - 1]) * idx) -
                 nb * ((U[c] - U[c - sk]) * idz + (W[c] - W[c - 1]) * idx)) * idz;
          }
          HU[c] = -adv * conv + dif * d;
        }
        // ---------------- w at ((i+1/2) dx, yc(j), k dz)
        {
          const double fe = 0.5 * (U[c + 1] + U[c + 1 - sk]), fw = 0.5 * (U[c] + U[c - sk]);
          const double fn = 0.5 * (V[c + sj] + V[c + sj - sk]), fs = 0.5 * (V[c] + V[c - sk]);
          const double ft = 0.5 * (W[c] + W[c + sk]), fb = 0.5 * (W[c - sk] + W[c]);
          const double conv = 0.5 * ((fe * W[c + 1] - fw * W[c - 1]) * idx + (fn * W[c + sj] - fs * W[c - sj]) * idyj +
                                     (ft * W[c + sk] - fb * W[c - sk]) * idz);
          double d;
          if constexpr (!Variable) {
            d = nu * ((W[c + 1] - 2.0 * W[c] + W[c - 1]) * idx2 + (W[c + sk] - 2.0 * W[c] + W[c - sk]) * idz2) +
                dify * nu * ((W[c + sj] - W[c]) * idycn - (W[c] - W[c - sj]) * idycs) * idyj;
          } else {
            const double ne = nu + 0.25 * (N[c] + N[c + 1] + N[c - sk] + N[c + 1 - sk]);
            const double nw = nu + 0.25 * (N[c] + N[c - 1] + N[c - sk] + N[c - 1 - sk]);
            const double nn = nu + 0.25 * (N[c] + N[c - sk] + N[c + sj] + N[c + sj - sk]);
            const double ns = nu + 0.25 * (N[c] + N[c - sk] + N[c - sj] + N[c - sj - sk]);
            const double nt = nu + N[c], nb = nu + N[c - sk];
            d = (ne * ((W[c + 1] - W[c]) * idx + (U[c + 1] - U[c + 1 - sk]) * idz) -
                 nw * ((W[c] - W[c - 1]) * idx + (U[c] - U[c - sk]) * idz)) * idx +
                (nn * (dify * (W[c + sj] - W[c]) * idycn + (V[c + sj] - V[c + sj - sk]) * idz) -
                 ns * (dify * (W[c] - W[c - sj]) * idycs + (V[c] - V[c - sk]) * idz)) * idyj +
                2.0 * (nt * (W[c + sk] - W[c]) - nb * (W[c] - W[c - sk])) * idz2;
          }
          HW[c] = -adv * conv + dif * d;
        }
        // ---------------- v at ((i+1/2) dx, yf(j), (k+1/2) dz), j = 1..ny-1
        if (vrow) {
          const double ue = (U[c + 1 - sj] * dys + U[c + 1] * dyj) * hdyc, uw = (U[c - sj] * dys + U[c] * dyj) * hdyc;
          const double vn = 0.5 * (V[c] + V[c + sj]), vs = 0.5 * (V[c - sj] + V[c]);
          const double wt = (W[c + sk - sj] * dys + W[c + sk] * dyj) * hdyc, wb = (W[c - sj] * dys + W[c] * dyj) * hdyc;
          const double iyc = m.idyc[j + 1];
          const double conv = 0.5 * ((ue * V[c + 1] - uw * V[c - 1]) * idx + (vn * V[c + sj] - vs * V[c - sj]) * iyc +
                                     (wt * V[c + sk] - wb * V[c - sk]) * idz);
          double d;
          const double idyn = idyj, idys = m.idy[j];
          if constexpr (!Variable) {
            d = nu * ((V[c + 1] - 2.0 * V[c] + V[c - 1]) * idx2 + (V[c + sk] - 2.0 * V[c] + V[c - sk]) * idz2) +
                dify * nu * ((V[c + sj] - V[c]) * idyn - (V[c] - V[c - sj]) * idys) * iyc;
          } else {
            const double ne = nu + 0.25 * (N[c] + N[c + 1] + N[c - sj] + N[c + 1 - sj]);
            const double nw = nu + 0.25 * (N[c] + N[c - 1] + N[c - sj] + N[c - 1 - sj]);
            const double nn = nu + N[c], ns = nu + N[c - sj];
            const double nt = nu + 0.25 * (N[c] + N[c - sj] + N[c + sk] + N[c + sk - sj]);
            const double nb = nu + 0.25 * (N[c] + N[c - sj] + N[c - sk] + N[c - sk - sj]);
            d = (ne * ((V[c + 1] - V[c]) * idx + (U[c + 1] - U[c + 1 - sj]) * iyc) -
                 nw * ((V[c] - V[c - 1]) * idx + (U[c] - U[c - sj]) * iyc)) * idx +
                2.0 * dify * (nn * (V[c + sj] - V[c]) * idyn - ns * (V[c] - V[c - sj]) * idys) * iyc +
                (nt * ((V[c + sk] - V[c]) * idz + (W[c + sk] - W[c + sk - sj]) * iyc) -
                 nb * ((V[c] - V[c - sk]) * idz + (W[c] - W[c - sj]) * iyc)) * idz;
          }
          HV[c] = -adv * conv + dif * d;
        } else {
          HV[c] = 0.0;
        }
      }
    }
  });
}
}  // namespace segmented

/// H = -div(u u) (skew-symmetric form) + div(2 nu_eff S) for u, v, w on interior faces
/// (v on j = 1..ny-1). nut == nullptr: constant nu, Laplacian form (exact for div u = 0);
/// otherwise nu_eff = nu + nu_t with nu_t at centres (ghosts: periodic, and minus the
/// interior value at walls so that edge averages vanish there). All ghosts must be valid.
///
/// Skew-symmetric advection: for each control volume, (1/2V) sum_f F_f u_nb(f), with face
/// mass fluxes averaged from the pressure cells' fluxes. It is the divergence form minus
/// u/2 times the control volume's continuity defect, so sum(u . H V) = 0 exactly for any
/// velocity field on any stretching (discrete kinetic energy is conserved).
template <bool Variable>
void momentum_rhs(const Metrics& m, const Field& u, const Field& v, const Field& w, double nu,
                  const Field* nut, Field& hu, Field& hv, Field& hw, RhsTerms terms = {}) {
  if (terms.columns) segmented::momentum_rhs_rows<Variable, true>(m, u, v, w, nu, nut, hu, hv, hw, terms);
  else segmented::momentum_rhs_rows<Variable, false>(m, u, v, w, nu, nut, hu, hv, hw, terms);
}

}  // namespace lesdem::fluid::ops

namespace lesdem::fluid::ops {

/// Which velocity component a wall-normal implicit solve treats.
enum class Component { u, v, w };

/// Crank-Nicolson in y for one component: given the explicit increment `inc` (interior
/// faces) and the current field f (ghosts valid), solves
///   (I - (c/2) Lyy) delta = inc + c Lyy f,  then f += delta,
/// per (i, k) line with Lyy = d/dy(nu_eff d/dy) in the discretisation momentum_rhs uses
/// (2 nu_eff for v), homogeneous wall conditions for delta. `scratch` holds >= 2 ny nx
/// doubles per thread block (it is sized here). Lines of one k-slab are solved together,
/// i innermost, so every access is contiguous.
template <bool Variable>
void implicit_wall_normal(const Metrics& m, Component comp, Field& f, Field& inc, double nu, const Field* nut,
                          double c, std::vector<double>& scratch) {
  const int nx = m.nx, ny = m.ny;
  const int j0 = comp == Component::v ? 1 : 0, j1 = ny - 1;  // rows solved, inclusive
  const int nj = j1 - j0 + 1;
  const std::size_t per = static_cast<std::size_t>(3) * nj * nx;
  const int nt = std::max(1, max_threads());
  if (scratch.size() < per * nt) scratch.assign(per * nt, 0.0);
  double* F = f.data();
  double* R = inc.data();
  const double* N = Variable ? nut->data() : nullptr;
  const auto sj = f.stride_j(), sk = f.stride_k();
  detail::blocks("lesdem::fluid::implicit_y", m.nz, static_cast<std::ptrdiff_t>(m.nz) * ny * nx,
                 [&](int t, std::ptrdiff_t kb, std::ptrdiff_t ke) {
    double* A = scratch.data() + per * t;  // sub-diagonal coefficient (positive, of f_{j-1})
    double* C = A + static_cast<std::size_t>(nj) * nx;  // super-diagonal (of f_{j+1})
    double* Q = C + static_cast<std::size_t>(nj) * nx;  // Thomas c'
    for (std::ptrdiff_t kk = kb; kk < ke; ++kk) {
      const int k = static_cast<int>(kk);
      for (int j = j0; j <= j1; ++j) {
        const std::ptrdiff_t c0 = f.index(0, j, k);
        double* a = A + static_cast<std::size_t>(j - j0) * nx;
        double* cc = C + static_cast<std::size_t>(j - j0) * nx;
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t q = c0 + i;
          double ns = nu, nn = nu;
          if constexpr (Variable) {
            if (comp == Component::u) {
              nn += 0.25 * (N[q] + N[q - 1] + N[q + sj] + N[q + sj - 1]);
              ns += 0.25 * (N[q] + N[q - 1] + N[q - sj] + N[q - sj - 1]);
            } else if (comp == Component::w) {
              nn += 0.25 * (N[q] + N[q - sk] + N[q + sj] + N[q + sj - sk]);
              ns += 0.25 * (N[q] + N[q - sk] + N[q - sj] + N[q - sj - sk]);
            } else {
              nn = 2.0 * (nu + N[q]);
              ns = 2.0 * (nu + N[q - sj]);
            }
          }
          double as, an;
          if (comp == Component::v) {
            as = ns * m.idy[j] * m.idyc[j + 1];       // (v_j - v_{j-1}) / dy(j-1) / dyc(j)
            an = nn * m.idy[j + 1] * m.idyc[j + 1];   // (v_{j+1} - v_j) / dy(j) / dyc(j)
          } else {
            as = ns * m.idyc[j + 1] * m.idy[j + 1];
            an = nn * m.idyc[j + 2] * m.idy[j + 1];
          }
          // explicit part: inc += c Lyy f (ghosts of f give the wall terms)
          R[q] += c * (an * (F[q + sj] - F[q]) - as * (F[q] - F[q - sj]));
          a[i] = as;
          cc[i] = an;
        }
      }
      // matrix rows: -h as d_{j-1} + (1 + h (as + an)) d_j - h an d_{j+1} = r_j, h = c/2;
      // walls: u, w ghost delta = -delta_0 (adds h as to the diagonal), v: delta = 0 there.
      const double h = 0.5 * c;
      for (int j = j0; j <= j1; ++j) {
        const std::size_t r = static_cast<std::size_t>(j - j0) * nx;
        const std::ptrdiff_t c0 = f.index(0, j, k);
        for (int i = 0; i < nx; ++i) {
          const double as = A[r + i], an = C[r + i];
          double diag = 1.0 + h * (as + an);
          double sub = -h * as, sup = -h * an;
          if (j == j0) {
            if (comp != Component::v) diag += h * as;
            sub = 0.0;
          }
          if (j == j1) {
            if (comp != Component::v) diag += h * an;
            sup = 0.0;
          }
          const double qprev = j == j0 ? 0.0 : Q[r - nx + i];
          const double rprev = j == j0 ? 0.0 : R[c0 - sj + i];
          const double den = 1.0 / (diag - sub * qprev);
          Q[r + i] = sup * den;
          R[c0 + i] = (R[c0 + i] - sub * rprev) * den;
        }
      }
      for (int j = j1 - 1; j >= j0; --j) {
        const std::size_t r = static_cast<std::size_t>(j - j0) * nx;
        const std::ptrdiff_t c0 = f.index(0, j, k);
        for (int i = 0; i < nx; ++i) R[c0 + i] -= Q[r + i] * R[c0 + sj + i];
      }
      for (int j = j0; j <= j1; ++j) {
        const std::ptrdiff_t c0 = f.index(0, j, k);
        for (int i = 0; i < nx; ++i) F[c0 + i] += R[c0 + i];
      }
    }
  });
}

}  // namespace lesdem::fluid::ops
