// SPDX-License-Identifier: MIT
// FftTridiagonal's direct pressure solve over z-slabs (only with LESDEM_HAS_MPI and
// LESDEM_HAS_FFTW3): one FFTW-MPI 2-D r2c over (z, x) batched over every y row (howmany = ny)
// with transposed output, so that after its one all-to-all each rank holds a block of x-modes
// with every z-mode and every j; the tridiagonal solve in y then runs on local data, and the
// inverse takes the transposed layout back (one all-to-all). The operator, the gauge and the
// row weights are FftTridiagonal's; the solution equals its to FFT round-off.
#pragma once
#if defined(LESDEM_HAS_MPI) && defined(LESDEM_HAS_FFTW3)
#include <algorithm>
#include <cmath>
#include <complex>
#include <concepts>
#include <cstddef>
#include <memory>
#include <mutex>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <fftw3-mpi.h>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/poisson/fftw.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/mpi.hpp"

namespace lesdem::fluid::poisson {

/// Distributed FFT x/z + tridiagonal y solver for L phi = rhs on cell centres (L as in
/// FftTridiagonal). Each rank passes the centre fields of its z-slab, slab(): nx x ny x
/// slab().nz interior values, ghosts untouched. In spectral space the rank holds the x-modes
/// [modes_begin(), modes_begin() + modes()), blocks of ceil((nx/2 + 1) / ranks): ranks past
/// nx/2 + 1 (or past nz, for the planes) hold nothing and idle in the solve.
/// FFTW_ESTIMATE plans: the same arithmetic in every run at a given rank count. Construction
/// and every solve are collective over the communicator, and so is destruction (the plans
/// free their MPI communicators): every rank destroys its solver, before MPI_Finalize. Plans
/// are made under the FFTW planner lock, one solver at a time per process.
class SlabFftTridiagonal {
 public:
  /// Plans the transforms (collective) and factorises once for the grid (any ChannelGrid).
  template <class Grid>
    requires(!std::same_as<std::remove_cvref_t<Grid>, SlabFftTridiagonal>)
  SlabFftTridiagonal(const Grid& g, parallel::Mpi comm)
      : comm_(comm), nx_(g.nx()), ny_(g.ny()), nz_(g.nz()), nh_(g.nx() / 2 + 1), slab_(z_slab(g.nz(), comm)) {
    const double dx = g.dx(), dz = g.dz();
    lx_.resize(static_cast<std::size_t>(nh_)), lz_.resize(static_cast<std::size_t>(nz_));
    for (int m = 0; m < nh_; ++m) lx_[m] = (2.0 * std::cos(2.0 * std::numbers::pi * m / nx_) - 2.0) / (dx * dx);
    for (int n = 0; n < nz_; ++n) lz_[n] = (2.0 * std::cos(2.0 * std::numbers::pi * n / nz_) - 2.0) / (dz * dz);
    a0_.resize(static_cast<std::size_t>(ny_));
    c0_.resize(static_cast<std::size_t>(ny_));
    for (int j = 0; j < ny_; ++j) {
      a0_[j] = j > 0 ? 1.0 / (g.dy(j) * g.dyc(j)) : 0.0;  // zero flux through the walls
      c0_[j] = j < ny_ - 1 ? 1.0 / (g.dy(j) * g.dyc(j + 1)) : 0.0;
    }
    scale_ = 1.0 / (static_cast<double>(nx_) * nz_);  // unnormalised FFT pair
    fft_ = std::make_unique<Transforms>(nx_, ny_, nz_, slab_, comm_);
    factorise(plain_, std::vector<double>(static_cast<std::size_t>(ny_), 1.0),
              std::vector<double>(static_cast<std::size_t>(ny_) + 1, 1.0));
  }

  const ZSlab& slab() const { return slab_; }  ///< the planes of this rank's fields
  int modes_begin() const { return fft_->m_begin; }  ///< first x-mode held in spectral space
  int modes() const { return fft_->m_count; }  ///< x-modes held in spectral space (may be 0)

  /// Solves L phi = rhs (collective). On entry the interior of this rank's slab of `phi`
  /// holds rhs; on exit the solution (gauge: the plane mean of phi in the first cell row
  /// is 0). Ghosts are not touched.
  void solve(Field& phi) { solve_with(plain_, phi, phi); }

  /// Row weights for solve_weighted(), as FftTridiagonal::set_row_weights (the same on
  /// every rank; local, not collective).
  void set_row_weights(std::span<const double> centre, std::span<const double> face) {
    if (centre.size() != static_cast<std::size_t>(ny_) || face.size() != static_cast<std::size_t>(ny_ + 1))
      throw Error("SlabFftTridiagonal::set_row_weights sizes", std::to_string(centre.size()) + ", " + std::to_string(face.size()),
                  std::to_string(ny_) + ", " + std::to_string(ny_ + 1) + " (rows, faces)");
    factorise(weighted_, centre, face);
  }
  /// Solves div(w grad phi) = rhs (collective) with the weights of set_row_weights (all 1
  /// before): the slab interior of `rhs` in, the solution into that of `phi` (may be the same
  /// field; ghosts untouched), gauge as solve().
  void solve_weighted(const Field& rhs, Field& phi) { solve_with(weighted_.a.empty() ? plain_ : weighted_, rhs, phi); }

 private:
  // The FFTW-MPI buffers and plans. Real side: this rank's planes as local_nz x 2 (nx/2 + 1)
  // x ny doubles (FFTW-MPI pads the last transformed dimension even out of place; the ny rows
  // of a batch are interleaved, fastest). Spectral side, transposed: modes x nz x ny complex.
  struct Transforms {
    Transforms(int nx, int ny, int nz, const ZSlab& slab, const parallel::Mpi& comm) {
      const int ranks = comm.size();
      const std::ptrdiff_t n[2] = {nz, nx}, nc[2] = {nz, nx / 2 + 1};
      const std::ptrdiff_t block_z = (nz + ranks - 1) / ranks, block_m = (nx / 2 + 1 + ranks - 1) / ranks;
      std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
      fftw_mpi_init();  // idempotent
      std::ptrdiff_t nz_local = 0, k_begin = 0, m_local = 0, m_first = 0;
      const std::ptrdiff_t alloc = std::max<std::ptrdiff_t>(
          1, fftw_mpi_local_size_many_transposed(2, nc, ny, block_z, block_m, comm.native(), &nz_local, &k_begin, &m_local, &m_first));
      if (nz_local != slab.nz || (nz_local > 0 && k_begin != slab.k_begin))
        throw Error("FFTW-MPI planes of rank " + std::to_string(comm.rank()), std::to_string(nz_local) + " from " + std::to_string(k_begin),
                    std::to_string(slab.nz) + " from " + std::to_string(slab.k_begin) + " (fluid::z_slab)");
      m_begin = static_cast<int>(m_first), m_count = static_cast<int>(m_local);
      real = fftw_alloc_real(static_cast<std::size_t>(2 * alloc));
      spectral = fftw_alloc_complex(static_cast<std::size_t>(alloc));
      forward = fftw_mpi_plan_many_dft_r2c(2, n, ny, block_z, block_m, real, spectral, comm.native(),
                                           FFTW_ESTIMATE | FFTW_MPI_TRANSPOSED_OUT);
      backward = fftw_mpi_plan_many_dft_c2r(2, n, ny, block_m, block_z, spectral, real, comm.native(),
                                            FFTW_ESTIMATE | FFTW_MPI_TRANSPOSED_IN);
      if (!forward || !backward) {
        release();
        throw Error("FFTW-MPI plan", std::to_string(nx) + " x " + std::to_string(nz) + " x " + std::to_string(ny) + " rows",
                    "a plan FFTW-MPI can create");
      }
    }
    Transforms(const Transforms&) = delete;
    Transforms& operator=(const Transforms&) = delete;
    ~Transforms() {
      std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
      release();
    }
    void release() {
      if (forward) fftw_destroy_plan(forward);
      if (backward) fftw_destroy_plan(backward);
      fftw_free(real);
      fftw_free(spectral);
      forward = backward = nullptr, real = nullptr, spectral = nullptr;
    }
    double* real = nullptr;
    fftw_complex* spectral = nullptr;
    fftw_plan forward = nullptr, backward = nullptr;
    int m_begin = 0, m_count = 0;
  };
  // One factorisation of the y-tridiagonal systems: sub-diagonal a, and per local wavenumber
  // line (mode, z-mode) the Thomas coefficients cp and 1 / pivot, j fastest.
  struct Factors {
    std::vector<double> a, cp, inv;
  };

  void require_slab_extent(const Field& f, const char* name) const {
    if (f.nx() != nx_ || f.ny() != ny_ || f.nz() != slab_.nz)
      throw Error(std::string("SlabFftTridiagonal field ") + name + " extent",
                  std::to_string(f.nx()) + " x " + std::to_string(f.ny()) + " x " + std::to_string(f.nz()),
                  std::to_string(nx_) + " x " + std::to_string(ny_) + " x " + std::to_string(slab_.nz) +
                      " (this rank's z-slab, planes " + std::to_string(slab_.k_begin) + " to " + std::to_string(slab_.k_end() - 1) + ")");
  }
  std::ptrdiff_t lines() const { return static_cast<std::ptrdiff_t>(fft_->m_count) * nz_; }

  void solve_with(const Factors& f, const Field& rhs, Field& phi) {
    require_slab_extent(phi, "phi");
    require_slab_extent(rhs, "rhs");
    const std::ptrdiff_t row = 2 * static_cast<std::ptrdiff_t>(nh_) * ny_;  // one plane, padded
    double* real = fft_->real;
    parallel_for("lesdem::fluid::poisson::slab_pack", 0, slab_.nz, [&](std::ptrdiff_t k) {
      for (int j = 0; j < ny_; ++j) {
        const double* src = rhs.data() + rhs.index(0, j, static_cast<int>(k));
        double* dst = real + k * row + j;
        for (int i = 0; i < nx_; ++i) dst[static_cast<std::ptrdiff_t>(i) * ny_] = src[i];
      }
    });
    fftw_execute(fft_->forward);
    tridiagonal(f);
    fftw_execute(fft_->backward);
    if (comm_.size() > 1) {  // two transposes, each sending the others all but 1/P of this rank's spectral data
      auto& t = parallel::Mpi::traffic();
      const auto mine = static_cast<std::int64_t>(slab_.nz) * nh_ * ny_ * 16;
      t.all_to_all += 2, t.all_to_all_bytes += 2 * (mine - mine / comm_.size());
    }
    parallel_for("lesdem::fluid::poisson::slab_unpack", 0, slab_.nz, [&](std::ptrdiff_t k) {
      for (int j = 0; j < ny_; ++j) {
        double* dst = &phi(0, j, static_cast<int>(k));
        const double* src = real + k * row + j;
        for (int i = 0; i < nx_; ++i) dst[i] = src[static_cast<std::ptrdiff_t>(i) * ny_];
      }
    });
  }

  void factorise(Factors& f, std::span<const double> wc, std::span<const double> wf) {
    std::vector<double> c(static_cast<std::size_t>(ny_));
    f.a.resize(static_cast<std::size_t>(ny_));
    for (int j = 0; j < ny_; ++j) f.a[j] = a0_[j] * wf[j], c[j] = c0_[j] * wf[j + 1];
    f.cp.resize(static_cast<std::size_t>(lines() * ny_));
    f.inv.resize(static_cast<std::size_t>(lines() * ny_));
    for (int ml = 0; ml < fft_->m_count; ++ml)
      for (int n = 0; n < nz_; ++n) {
        const int m = fft_->m_begin + ml;
        const std::ptrdiff_t line = (static_cast<std::ptrdiff_t>(ml) * nz_ + n) * ny_;
        const double lam = lx_[m] + lz_[n];
        const bool pinned = m == 0 && n == 0;
        double cprev = 0.0;
        for (int j = 0; j < ny_; ++j) {
          double den = -(f.a[j] + c[j]) + wc[j] * lam - f.a[j] * cprev;
          double cj = c[j];
          if (pinned && j == 0) den = 1.0, cj = 0.0;  // pinned mean mode
          cprev = cj / den;
          f.cp[line + j] = cprev;
          f.inv[line + j] = 1.0 / den;
        }
      }
  }

  // The Thomas sweeps of FftTridiagonal::tridiagonal, in the same order of operations, on
  // contiguous j lines.
  void tridiagonal(const Factors& f) {
    const double sc = scale_;
    double* spectral = reinterpret_cast<double*>(fft_->spectral);
    parallel_for("lesdem::fluid::poisson::slab_thomas", 0, lines(), [&](std::ptrdiff_t l) {
      double* d = spectral + 2 * l * ny_;
      const double* inv = f.inv.data() + l * ny_;
      const double* cp = f.cp.data() + l * ny_;
      if (l == 0 && fft_->m_begin == 0) d[0] = d[1] = 0.0;  // pinned mean mode, first row
      d[0] *= sc * inv[0];
      d[1] *= sc * inv[0];
      for (int j = 1; j < ny_; ++j) {
        d[2 * j] = (sc * d[2 * j] - f.a[j] * d[2 * j - 2]) * inv[j];
        d[2 * j + 1] = (sc * d[2 * j + 1] - f.a[j] * d[2 * j - 1]) * inv[j];
      }
      for (int j = ny_ - 2; j >= 0; --j) {
        d[2 * j] -= cp[j] * d[2 * j + 2];
        d[2 * j + 1] -= cp[j] * d[2 * j + 3];
      }
    });
  }

  parallel::Mpi comm_;
  int nx_, ny_, nz_, nh_;
  ZSlab slab_;
  std::unique_ptr<Transforms> fft_;  // movable solver, plans never copied
  double scale_ = 1.0;
  std::vector<double> lx_, lz_, a0_, c0_;  // modified wavenumbers; unit-weight y coefficients
  Factors plain_, weighted_;  // weighted_: empty until set_row_weights
};

}  // namespace lesdem::fluid::poisson
#else
namespace lesdem::fluid::poisson {
/// Declared only: this build has no MPI or no FFTW3. Naming it fails with "incomplete type
/// lesdem::fluid::poisson::SlabFftTridiagonal"; configure lesdem with -DLESDEM_WITH_MPI=ON
/// (and FFTW3, the default where installed) and link lesdem::lesdem.
class SlabFftTridiagonal;
}  // namespace lesdem::fluid::poisson
#endif
