// SPDX-License-Identifier: MIT
// Header-only FFT backend on Eigen's <unsupported/Eigen/FFT> (kissfft): the fallback when
// FFTW3 is not linked. Rows along x as real half-spectrum transforms, then columns along z.
#pragma once
#include <complex>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "lesdem/fluid/poisson/fft_backend.hpp"

namespace lesdem::fluid::poisson {

/// Eigen (kissfft) plane transforms; one FFT object and scratch per thread.
struct EigenFft {
  using category = fft_backend_tag;

  /// Transforms of one plane size; per-thread scratch.
  class Plan {
   public:
    /// Plans nx x nz real transforms with scratch for max_threads threads (>= 1).
    Plan(int nx, int nz, int max_threads, const EigenFft&)
        : nx_(nx), nz_(nz), nh_(nx / 2 + 1), per_(static_cast<std::size_t>(max_threads < 1 ? 1 : max_threads)) {
      for (auto& s : per_) {
        s.fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
        s.fft.SetFlag(Eigen::FFT<double>::Unscaled);
        s.col.resize(static_cast<std::size_t>(nz));
        s.col2.resize(static_cast<std::size_t>(nz));
        s.row.resize(static_cast<std::size_t>(nh_));
      }
    }
    /// Forward r2c transform of the nx x nz plane `in` (x fastest) into (nx/2 + 1) x nz
    /// coefficients `out`, by thread t (unscaled).
    void forward(int t, const double* in, std::complex<double>* out) {
      auto& s = per_[static_cast<std::size_t>(t)];
      for (int k = 0; k < nz_; ++k) s.fft.fwd(out + k * nh_, in + k * nx_, nx_);
      if (nz_ > 1)
        for (int m = 0; m < nh_; ++m) {
          for (int k = 0; k < nz_; ++k) s.col[k] = out[k * nh_ + m];
          s.fft.fwd(s.col2.data(), s.col.data(), nz_);
          for (int k = 0; k < nz_; ++k) out[k * nh_ + m] = s.col2[k];
        }
    }
    /// Inverse c2r transform of `in` (overwritten) into `out`, by thread t (unscaled: the
    /// round trip multiplies by nx nz).
    void backward(int t, std::complex<double>* in, double* out) {
      auto& s = per_[static_cast<std::size_t>(t)];
      if (nz_ > 1)
        for (int m = 0; m < nh_; ++m) {
          for (int k = 0; k < nz_; ++k) s.col[k] = in[k * nh_ + m];
          s.fft.inv(s.col2.data(), s.col.data(), nz_);
          for (int k = 0; k < nz_; ++k) in[k * nh_ + m] = s.col2[k];
        }
      for (int k = 0; k < nz_; ++k) {
        for (int m = 0; m < nh_; ++m) s.row[m] = in[k * nh_ + m];
        s.fft.inv(out + k * nx_, s.row.data(), nx_);
      }
    }

   private:
    struct Scratch {
      Eigen::FFT<double> fft;
      std::vector<std::complex<double>> col, col2, row;
    };
    int nx_, nz_, nh_;
    std::vector<Scratch> per_;
  };
};
static_assert(FftBackend<EigenFft>);

}  // namespace lesdem::fluid::poisson
