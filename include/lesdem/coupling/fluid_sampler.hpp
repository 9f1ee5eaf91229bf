// SPDX-License-Identifier: MIT
// The fluid as the grains see it: derived face fields (full pressure gradient, viscous
// stress, material derivative) and centre fields (vorticity), each allocated and computed
// only when some force of the scene reads it, then interpolated to grain positions.
// Derived fields reuse the fluid's own discrete operators, so a grain feels the same
// pressure gradient and stress the fluid momentum equation contains.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>

#include "lesdem/core/vec3.hpp"
#include "lesdem/coupling/force/fluid_force.hpp"
#include "lesdem/coupling/interpolation.hpp"
#include "lesdem/fluid/column_set.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/metrics.hpp"
#include "lesdem/fluid/operators.hpp"

namespace lesdem::coupling {

namespace detail {
struct Absent {};
/// Three staggered fields u-, v-, w-located, as the fluid's velocity.
struct FaceTriple {
  fluid::Field x, y, z;
  template <class Grid>
  explicit FaceTriple(const Grid& g)
      : x(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_x), y(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_y),
        z(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_z) {}
};
/// Three cell-centred fields (vorticity components).
struct CentreTriple {
  fluid::Field x, y, z;
  template <class Grid>
  explicit CentreTriple(const Grid& g)
      : x(g.nx(), g.ny(), g.nz(), fluid::Staggering::centre), y(g.nx(), g.ny(), g.nz(), fluid::Staggering::centre),
        z(g.nx(), g.ny(), g.nz(), fluid::Staggering::centre) {}
};
template <bool On, class T>
using maybe = std::conditional_t<On, T, Absent>;
template <bool On, class T, class Grid>
maybe<On, T> make_if(const Grid& g) {
  if constexpr (On) return T(g);
  else return Absent{};
}
inline Vec3 sample_faces(const auto& grid, const FaceTriple& f, const Vec3& x, bool zero_at_wall) {
  SampleLayout ux = u_face, vy = v_face, wz = w_face;
  ux.zero_at_wall = wz.zero_at_wall = zero_at_wall;
  return {interpolate(grid, f.x, ux, x), interpolate(grid, f.y, vy, x), interpolate(grid, f.z, wz, x)};
}
}  // namespace detail

/// \tparam Forces a coupling::Forces<...> list: decides which fields exist.
template <class Forces, class Grid>
class FluidSampler {
  static constexpr bool need_gradp = Forces::template needs<field::PressureGradient>;
  static constexpr bool need_visc = Forces::template needs<field::ViscousStress>;
  static constexpr bool need_dudt = Forces::template needs<field::MaterialDerivative>;
  static constexpr bool need_vort = Forces::template needs<field::Vorticity>;

 public:
  /// \param grid the fluid's ChannelGrid
  /// \param gravity acceleration vector, m/s^2 (enters the full pressure gradient as the
  ///        hydrostatic part, grad P_h / rho_f = g)
  FluidSampler(const Grid& grid, Vec3 gravity)
      : grid_(grid), metrics_(grid), gravity_(gravity),
        gradp_(detail::make_if<need_gradp, detail::FaceTriple>(grid)),
        visc_(detail::make_if<need_visc, detail::FaceTriple>(grid)),
        dudt_(detail::make_if<need_dudt, detail::FaceTriple>(grid)),
        prev_(detail::make_if<need_dudt, detail::FaceTriple>(grid)),
        vort_(detail::make_if<need_vort, detail::CentreTriple>(grid)) {}

  /// Number of derived 3-component fields this scene stores (0 when forces need none).
  static constexpr int stored_fields = need_gradp + need_visc + 2 * need_dudt + need_vort;

  /// Recomputes the derived fields from the fluid's current state; dt is the time since
  /// the previous update (for Du/Dt; ignored on the first call). Only rows j < j_end are
  /// computed (the rows the grains can sample; -1: all): a bed near the floor does not pay
  /// for the whole channel. Given `columns` (finished), only those cell columns are: every
  /// column a later sample()'s stencil reads must be in it (ColumnSet::mark_neighbourhood
  /// of each sampled point's cell); the others keep stale values.
  template <class Fluid>
  void update(const Fluid& fl, double dt, int j_end = -1, const fluid::ColumnSet* columns = nullptr) {
    j_end = j_end < 0 ? grid_.ny() : std::min(j_end, grid_.ny());
    density_ = fl.properties().density;
    viscosity_ = fl.properties().viscosity;
    drive_ = fl.driving_acceleration();
    if constexpr (need_gradp) {
      zero_rows(gradp_, j_end, columns);  // the rows subtract_gradient accumulates into
      fluid::ops::subtract_gradient(metrics_, gradp_.x, gradp_.y, gradp_.z, fl.p(), -1.0, j_end, columns);  // = +grad p
    }
    if constexpr (need_visc)
      fluid::ops::momentum_rhs<false>(metrics_, fl.u(), fl.v(), fl.w(), viscosity_, nullptr, visc_.x, visc_.y, visc_.z,
                                 {.advection = false, .diffusion = true, .wall_normal_diffusion = true, .j_end = j_end,
                                  .columns = columns});
    if constexpr (need_dudt) {
      // Du/Dt = du/dt + (u . grad) u, the advective part as the fluid computes it (-H_adv).
      fluid::ops::momentum_rhs<false>(metrics_, fl.u(), fl.v(), fl.w(), 0.0, nullptr, dudt_.x, dudt_.y, dudt_.z,
                                 {.advection = true, .diffusion = false, .wall_normal_diffusion = false, .j_end = j_end,
                                  .columns = columns});
      const bool have_prev = has_prev_ && dt > 0.0;
      // The previous velocity is kept on the band and a margin above it (rows a bed's
      // grains reach next interval); a row that enters the grains' reach from beyond the
      // margin gets du/dt = 0 for one interval. It is kept on every column, since the grains
      // reach other columns next interval.
      const int keep = std::min(j_end + 1 + std::max(8, j_end / 2), grid_.ny() + 1);
      auto combine = [&](fluid::Field& a, const fluid::Field& now, fluid::Field& before) {
        double* A = a.data();
        const double* N = now.data();
        double* B = before.data();
        const int rows = std::min(j_end + 1, a.ny()), kept = std::min(keep, a.ny());
        parallel_for("lesdem::coupling::dudt", 0, a.nz(), [&](std::ptrdiff_t k) {
          for (int j = 0; j < rows; ++j) {
            const bool prev = have_prev && j < prev_rows_;
            const std::ptrdiff_t row = a.index(0, j, static_cast<int>(k));
            const fluid::RowSegments seg = fluid::row_segments(columns, static_cast<int>(k), a.nx());
            for (int s = 0; s < seg.count; ++s)
              for (std::ptrdiff_t q = row + seg.begin(s), e = row + seg.end(s); q < e; ++q)
                A[q] = (prev ? (N[q] - B[q]) / dt : 0.0) - A[q];
          }
          std::copy(N + a.index(-1, -1, static_cast<int>(k)), N + a.index(-1, kept, static_cast<int>(k)), B + a.index(-1, -1, static_cast<int>(k)));
        });
      };
      combine(dudt_.x, fl.u(), prev_.x);
      combine(dudt_.y, fl.v(), prev_.y);
      combine(dudt_.z, fl.w(), prev_.z);
      prev_rows_ = keep;
      has_prev_ = true;
    }
    if constexpr (need_vort) compute_vorticity(fl, j_end, columns);
  }

  /// The state carried from one interval to the next (the previous velocity for Du/Dt),
  /// for bit-identical restarts. Writer/Reader: io::CheckpointWriter / CheckpointReader.
  template <class Writer>
  void save(Writer& w, const std::string& prefix) const {
    w.put(prefix + "has_prev", static_cast<std::int64_t>(has_prev_));
    w.put(prefix + "prev_rows", static_cast<std::int64_t>(prev_rows_));
    if constexpr (need_dudt) {
      w.put(prefix + "prev_u", prev_.x.span()), w.put(prefix + "prev_v", prev_.y.span()), w.put(prefix + "prev_w", prev_.z.span());
    }
  }
  /// Restores what save() wrote under `prefix`.
  template <class Reader>
  void load(const Reader& r, const std::string& prefix) {
    has_prev_ = r.get_int64(prefix + "has_prev") != 0;
    // A checkpoint without the record kept the previous velocity on every row.
    prev_rows_ = r.contains(prefix + "prev_rows") ? static_cast<int>(r.get_int64(prefix + "prev_rows")) : grid_.ny() + 1;
    if constexpr (need_dudt) {
      r.read_into(prefix + "prev_u", prev_.x.span()), r.read_into(prefix + "prev_v", prev_.y.span());
      r.read_into(prefix + "prev_w", prev_.z.span());
    }
  }

  /// The fluid at point x (the fields no force needs are left at their defaults).
  template <class Fluid>
  FluidSample sample(const Fluid& fl, const Vec3& x) const {
    FluidSample s;
    s.density = density_;
    s.viscosity = viscosity_;
    s.velocity = {interpolate(grid_, fl.u(), u_face, x), interpolate(grid_, fl.v(), v_face, x),
                  interpolate(grid_, fl.w(), w_face, x)};
    if constexpr (need_gradp)
      s.pressure_gradient = detail::sample_faces(grid_, gradp_, x, false) - drive_ * Vec3::UnitX() + gravity_;
    if constexpr (need_visc) s.viscous_stress = detail::sample_faces(grid_, visc_, x, false);
    if constexpr (need_dudt) s.material_derivative = detail::sample_faces(grid_, dudt_, x, true);
    if constexpr (need_vort)
      s.vorticity = {interpolate(grid_, vort_.x, cell_centre, x), interpolate(grid_, vort_.y, cell_centre, x),
                     interpolate(grid_, vort_.z, cell_centre, x)};
    return s;
  }

 private:
  // Zeroes the face rows j < j_end of each field (ghost columns of those rows included), or
  // given `columns` only those columns' faces of the rows.
  static void zero_rows(detail::FaceTriple& f, int j_end, const fluid::ColumnSet* columns) {
    for (fluid::Field* a : {&f.x, &f.y, &f.z}) {
      const int rows = std::min(j_end, a->ny());
      double* A = a->data();
      parallel_for("lesdem::coupling::zero_rows", 0, a->nz(), [&](std::ptrdiff_t kk) {
        const int k = static_cast<int>(kk);
        if (!columns) {
          std::fill(A + a->index(-1, 0, k), A + a->index(-1, rows, k), 0.0);
          return;
        }
        const fluid::RowSegments seg = columns->row(k);
        for (int j = 0; j < rows; ++j)
          for (int s = 0; s < seg.count; ++s) std::fill(A + a->index(seg.begin(s), j, k), A + a->index(seg.end(s), j, k), 0.0);
      });
    }
  }

  // Vorticity at cell centres from centred differences of the face velocities averaged to
  // the centres (second order in the interior, one-sided next to the walls).
  template <class Fluid>
  void compute_vorticity(const Fluid& fl, int j_end, const fluid::ColumnSet* columns) {
    const auto& u = fl.u();
    const auto& v = fl.v();
    const auto& w = fl.w();
    const int nx = grid_.nx(), ny = grid_.ny(), nz = grid_.nz();
    const double dx = grid_.dx(), dz = grid_.dz();
    auto uc = [&](int i, int j, int k) { return 0.5 * (u(i, j, k) + u(i + 1, j, k)); };
    auto vc = [&](int i, int j, int k) { return 0.5 * (v(i, j, k) + v(i, j + 1, k)); };
    auto wc = [&](int i, int j, int k) { return 0.5 * (w(i, j, k) + w(i, j, k + 1)); };
    parallel_for("lesdem::coupling::vorticity", 0, nz, [&](std::ptrdiff_t kk) {
      const int k = static_cast<int>(kk), kp = (k + 1) % nz, km = (k + nz - 1) % nz;
      for (int j = 0; j < std::min(j_end, ny); ++j) {
        const int jp = std::min(j + 1, ny - 1), jm = std::max(j - 1, 0);
        const double hy = grid_.yc(jp) - grid_.yc(jm);
        const fluid::RowSegments seg = fluid::row_segments(columns, k, nx);
        for (int s = 0; s < seg.count; ++s) {
          for (int i = seg.begin(s); i < seg.end(s); ++i) {
            const int ip = (i + 1) % nx, im = (i + nx - 1) % nx;
            const double dwdy = (wc(i, jp, k) - wc(i, jm, k)) / hy, dudy = (uc(i, jp, k) - uc(i, jm, k)) / hy;
            const double dvdz = (vc(i, j, kp) - vc(i, j, km)) / (2 * dz), dudz = (uc(i, j, kp) - uc(i, j, km)) / (2 * dz);
            const double dvdx = (vc(ip, j, k) - vc(im, j, k)) / (2 * dx), dwdx = (wc(ip, j, k) - wc(im, j, k)) / (2 * dx);
            vort_.x(i, j, k) = dwdy - dvdz;
            vort_.y(i, j, k) = dudz - dwdx;
            vort_.z(i, j, k) = dvdx - dudy;
          }
        }
      }
    });
  }

  Grid grid_;  // a copy: the coupler must not dangle when its stepper moves
  fluid::Metrics metrics_;
  Vec3 gravity_;
  double density_ = 1000.0, viscosity_ = 1e-6, drive_ = 0.0;
  bool has_prev_ = false;
  int prev_rows_ = 0;  // rows j < prev_rows_ of prev_ hold the previous interval's velocity
  [[no_unique_address]] detail::maybe<need_gradp, detail::FaceTriple> gradp_;
  [[no_unique_address]] detail::maybe<need_visc, detail::FaceTriple> visc_;
  [[no_unique_address]] detail::maybe<need_dudt, detail::FaceTriple> dudt_;
  [[no_unique_address]] detail::maybe<need_dudt, detail::FaceTriple> prev_;
  [[no_unique_address]] detail::maybe<need_vort, detail::CentreTriple> vort_;
};

}  // namespace lesdem::coupling
