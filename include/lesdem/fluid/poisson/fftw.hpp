// SPDX-License-Identifier: MIT
// FFTW3 backend (only when LESDEM_HAS_FFTW3 is defined, i.e. linked through lesdem::lesdem
// with LESDEM_WITH_FFTW): one 2-D r2c and one c2r plan per plane shape, made once
// (FFTW_MEASURE or FFTW_ESTIMATE), executed concurrently with the new-array interface.
#pragma once
#if defined(LESDEM_HAS_FFTW3)
#include <complex>
#include <mutex>

#include <fftw3.h>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/poisson/fft_backend.hpp"

namespace lesdem::fluid::poisson {

namespace detail {
/// FFTW's planner is global state and not thread-safe: every plan creation and
/// destruction goes through this one lock (the only static object in the fluid code).
inline std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace detail

/// FFTW3 plane transforms.
struct Fftw {
  using category = fft_backend_tag;
  /// false (default): FFTW_ESTIMATE, the same plan in every process, so a run repeats bit
  /// for bit. true: FFTW_MEASURE, plans chosen by timing, 5-25 % faster transforms, but the
  /// choice (and with it the last bits of every solve) can change from run to run with the
  /// machine's load, and a chaotic coupled run then diverges (bench/fluid:
  /// BM_fluid_poisson_planner).
  bool measure = false;

  /// FFTW plans of one plane size (FFTW_UNALIGNED; planning is serialised by a mutex).
  class Plan {
   public:
    /// Plans nx x nz r2c and c2r transforms; throws lesdem::Error if FFTW cannot.
    Plan(int nx, int nz, int /*max_threads*/, const Fftw& cfg) {
      const unsigned flags = (cfg.measure ? FFTW_MEASURE : FFTW_ESTIMATE) | FFTW_UNALIGNED;
      const std::size_t nr = static_cast<std::size_t>(nx) * nz, nc = static_cast<std::size_t>(nx / 2 + 1) * nz;
      std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
      double* r = fftw_alloc_real(nr);
      fftw_complex* c = fftw_alloc_complex(nc);
      fwd_ = fftw_plan_dft_r2c_2d(nz, nx, r, c, flags);
      bwd_ = fftw_plan_dft_c2r_2d(nz, nx, c, r, flags);
      fftw_free(r);
      fftw_free(c);
      if (!fwd_ || !bwd_) throw Error("FFTW plan", std::to_string(nx) + " x " + std::to_string(nz), "a plan FFTW can create");
    }
    Plan(const Plan&) = delete;
    Plan& operator=(const Plan&) = delete;
    ~Plan() {
      std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
      if (fwd_) fftw_destroy_plan(fwd_);
      if (bwd_) fftw_destroy_plan(bwd_);
    }
    /// Forward r2c transform of the nx x nz plane `in` (x fastest) into (nx/2 + 1) x nz
    /// coefficients `out` (unscaled; any thread).
    void forward(int, const double* in, std::complex<double>* out) {
      fftw_execute_dft_r2c(fwd_, const_cast<double*>(in), reinterpret_cast<fftw_complex*>(out));
    }
    /// Inverse c2r transform of `in` (destroyed) into `out` (unscaled: the round trip
    /// multiplies by nx nz).
    void backward(int, std::complex<double>* in, double* out) {
      fftw_execute_dft_c2r(bwd_, reinterpret_cast<fftw_complex*>(in), out);
    }

   private:
    fftw_plan fwd_ = nullptr, bwd_ = nullptr;
  };
};
static_assert(FftBackend<Fftw>);

}  // namespace lesdem::fluid::poisson
#endif
