// SPDX-License-Identifier: MIT
// Direct pressure solver on the stretched channel grid: FFT in x and z, where the discrete
// 2nd-order Laplacian is diagonal with modified wavenumbers (2 cos(2 pi m / n) - 2) / h^2,
// then one tridiagonal (Thomas) solve in y per wavenumber pair, zero normal gradient at the
// walls, the (0,0) mode pinned (p = 0 in its first cell). Exact to round-off.
#pragma once
#include <cmath>
#include <complex>
#include <concepts>
#include <memory>
#include <type_traits>
#include <numbers>
#include <span>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/poisson/eigen_fft.hpp"
#include "lesdem/fluid/poisson/fft_backend.hpp"
#include "lesdem/fluid/poisson/fftw.hpp"

namespace lesdem::fluid::poisson {

#if defined(LESDEM_HAS_FFTW3)
using DefaultFft = Fftw;  ///< the backend used when none is named
#else
using DefaultFft = EigenFft;  ///< the backend used when none is named
#endif

/// FFT x/z + tridiagonal y solver for lap(phi) = rhs on cell centres, with the discrete
/// Laplacian L = Dx Gx + Dy Gy + Dz Gz that div(grad) of the MAC projection produces.
/// \tparam Fft an FftBackend (Fftw, EigenFft)
template <class Fft = DefaultFft>
class FftTridiagonal {
  static_assert(FftBackend<Fft>, "lesdem::fluid::poisson::FftTridiagonal<Fft>: Fft must model FftBackend");

 public:
  using backend_type = Fft;  ///< the FFT backend

  /// Factorises once for the grid (any ChannelGrid).
  template <class Grid>
    requires(!std::same_as<std::remove_cvref_t<Grid>, FftTridiagonal>)
  explicit FftTridiagonal(const Grid& g, Fft fft = {})
      : nx_(g.nx()), ny_(g.ny()), nz_(g.nz()), nh_(g.nx() / 2 + 1),
        np_(static_cast<std::ptrdiff_t>(g.nx() / 2 + 1) * g.nz()),
        threads_(std::max(8, max_threads())),
        plan_(std::make_unique<typename Fft::Plan>(g.nx(), g.nz(), threads_, fft)) {
    const double dx = g.dx(), dz = g.dz();
    lx_.resize(static_cast<std::size_t>(nh_)), lz_.resize(static_cast<std::size_t>(nz_));
    for (int m = 0; m < nh_; ++m) lx_[m] = (2.0 * std::cos(2.0 * std::numbers::pi * m / nx_) - 2.0) / (dx * dx);
    for (int n = 0; n < nz_; ++n) lz_[n] = (2.0 * std::cos(2.0 * std::numbers::pi * n / nz_) - 2.0) / (dz * dz);
    a0_.resize(ny_);
    c0_.resize(ny_);
    for (int j = 0; j < ny_; ++j) {
      a0_[j] = j > 0 ? 1.0 / (g.dy(j) * g.dyc(j)) : 0.0;            // zero flux through the walls
      c0_[j] = j < ny_ - 1 ? 1.0 / (g.dy(j) * g.dyc(j + 1)) : 0.0;
    }
    factorise(plain_, std::vector<double>(ny_, 1.0), std::vector<double>(ny_ + 1, 1.0));
    scale_ = 1.0 / (static_cast<double>(nx_) * nz_);  // unnormalised FFT pair
    hat_.resize(static_cast<std::size_t>(np_ * ny_));
    plane_.resize(static_cast<std::size_t>(threads_) * nx_ * nz_);
  }

  /// Solves L phi = rhs. On entry the interior of `phi` holds rhs (1/m^2 times phi's
  /// unit); on exit the solution (gauge: the plane mean of phi in the first cell row is 0).
  /// Ghosts are not touched.
  void solve(Field& phi) { solve_with(plain_, phi, phi); }

  /// Row weights for solve_weighted(): the operator div(w grad phi) with w = centre[j] in x
  /// and z on row j and w = face[j] across face j in y (ny and ny + 1 values, > 0; the wall
  /// faces carry no flux anyway). The exact inverse where w depends on y only, e.g. the
  /// plane-averaged void fraction of a flat bed. Factorises once per call (~ one Thomas sweep).
  void set_row_weights(std::span<const double> centre, std::span<const double> face) {
    if (centre.size() != static_cast<std::size_t>(ny_) || face.size() != static_cast<std::size_t>(ny_ + 1))
      throw Error("FftTridiagonal::set_row_weights sizes", std::to_string(centre.size()) + ", " + std::to_string(face.size()),
                  std::to_string(ny_) + ", " + std::to_string(ny_ + 1) + " (rows, faces)");
    factorise(weighted_, centre, face);
  }
  /// Solves div(w grad phi) = rhs with the weights of set_row_weights (all 1 before): the
  /// interior of `rhs` in, the solution into the interior of `phi` (may be the same field;
  /// ghosts untouched), gauge as solve().
  void solve_weighted(const Field& rhs, Field& phi) { solve_with(weighted_.a.empty() ? plain_ : weighted_, rhs, phi); }

  // The three parts of solve(), public for benchmarks (the FFT share of a solve).
  /// Step 1 of solve(): an (x, z) plane FFT of phi at every j, into the spectral buffer.
  void forward(const Field& phi) {
    fluid::detail::blocks("lesdem::fluid::poisson::fft_forward", ny_, work(), [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      double* pl = plane_.data() + static_cast<std::ptrdiff_t>(t) * nx_ * nz_;
      for (std::ptrdiff_t j = b; j < e; ++j) {
        for (int k = 0; k < nz_; ++k) {
          const double* src = phi.data() + phi.index(0, static_cast<int>(j), k);
          double* dst = pl + static_cast<std::ptrdiff_t>(k) * nx_;
          for (int i = 0; i < nx_; ++i) dst[i] = src[i];
        }
        plan_->forward(t, pl, hat_.data() + j * np_);
      }
    });
  }
  /// Step 2 of solve(): one tridiagonal solve in y per wavenumber (mean mode pinned).
  void tridiagonal() { tridiagonal(plain_); }
  /// Step 3 of solve(): inverse (x, z) plane FFTs from the spectral buffer into phi.
  void backward(Field& phi) {
    fluid::detail::blocks("lesdem::fluid::poisson::fft_backward", ny_, work(), [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      double* pl = plane_.data() + static_cast<std::ptrdiff_t>(t) * nx_ * nz_;
      for (std::ptrdiff_t j = b; j < e; ++j) {
        plan_->backward(t, hat_.data() + j * np_, pl);
        for (int k = 0; k < nz_; ++k) {
          double* dst = &phi(0, static_cast<int>(j), k);
          const double* src = pl + static_cast<std::ptrdiff_t>(k) * nx_;
          for (int i = 0; i < nx_; ++i) dst[i] = src[i];
        }
      }
    });
  }

 private:
  // One factorisation of the y-tridiagonal systems: sub-diagonal a, and per wavenumber the
  // Thomas coefficients cp and 1 / pivot.
  struct Factors {
    std::vector<double> a, cp, inv;
  };
  void solve_with(const Factors& f, const Field& rhs, Field& phi) {
    if (max_threads() > threads_)
      throw Error("threads for the pressure solver", std::to_string(max_threads()),
                  "<= " + std::to_string(threads_) + " (the count it was built for)");
    forward(rhs);
    tridiagonal(f);
    backward(phi);
  }
  void factorise(Factors& f, std::span<const double> wc, std::span<const double> wf) {
    std::vector<double> c(ny_);
    f.a.resize(ny_);
    for (int j = 0; j < ny_; ++j) f.a[j] = a0_[j] * wf[j], c[j] = c0_[j] * wf[j + 1];
    f.cp.resize(static_cast<std::size_t>(np_ * ny_));
    f.inv.resize(static_cast<std::size_t>(np_ * ny_));
    for (int n = 0; n < nz_; ++n)
      for (int m = 0; m < nh_; ++m) {
        const std::ptrdiff_t p = static_cast<std::ptrdiff_t>(n) * nh_ + m;
        const double lam = lx_[m] + lz_[n];
        double cprev = 0.0;
        for (int j = 0; j < ny_; ++j) {
          double den = -(f.a[j] + c[j]) + wc[j] * lam - f.a[j] * cprev;
          double cj = c[j];
          if (p == 0 && j == 0) den = 1.0, cj = 0.0;  // pinned mean mode
          cprev = cj / den;
          f.cp[j * np_ + p] = cprev;
          f.inv[j * np_ + p] = 1.0 / den;
        }
      }
  }
  void tridiagonal(const Factors& f) {
    const double sc = scale_;
    fluid::detail::blocks("lesdem::fluid::poisson::thomas", np_, work(), [&](int, std::ptrdiff_t b, std::ptrdiff_t e) {
      if (b == 0 && e > 0) hat_[0] = 0.0;  // pinned mean mode, first row
      double* d = reinterpret_cast<double*>(hat_.data());
      {
        const double* inv = f.inv.data();
        for (std::ptrdiff_t p = b; p < e; ++p) {
          d[2 * p] *= sc * inv[p];
          d[2 * p + 1] *= sc * inv[p];
        }
      }
      for (int j = 1; j < ny_; ++j) {
        double* dj = d + 2 * j * np_;
        const double* dm = dj - 2 * np_;
        const double* inv = f.inv.data() + j * np_;
        const double aj = f.a[j];
        for (std::ptrdiff_t p = b; p < e; ++p) {
          dj[2 * p] = (sc * dj[2 * p] - aj * dm[2 * p]) * inv[p];
          dj[2 * p + 1] = (sc * dj[2 * p + 1] - aj * dm[2 * p + 1]) * inv[p];
        }
      }
      for (int j = ny_ - 2; j >= 0; --j) {
        double* dj = d + 2 * j * np_;
        const double* dn = dj + 2 * np_;
        const double* cp = f.cp.data() + j * np_;
        for (std::ptrdiff_t p = b; p < e; ++p) {
          dj[2 * p] -= cp[p] * dn[2 * p];
          dj[2 * p + 1] -= cp[p] * dn[2 * p + 1];
        }
      }
    });
  }
  std::ptrdiff_t work() const { return static_cast<std::ptrdiff_t>(nx_) * ny_ * nz_; }
  int nx_, ny_, nz_, nh_;
  std::ptrdiff_t np_;
  int threads_;
  std::unique_ptr<typename Fft::Plan> plan_;  // movable solver, plans never copied
  double scale_ = 1.0;
  std::vector<double> lx_, lz_, a0_, c0_;  // modified wavenumbers; unit-weight y coefficients
  Factors plain_, weighted_;  // weighted_: empty until set_row_weights
  std::vector<std::complex<double>> hat_;
  std::vector<double> plane_;
};

}  // namespace lesdem::fluid::poisson
