// SPDX-License-Identifier: MIT
// The coupling engine of one scene: per coupling interval (one fluid step) it samples the
// fluid at the grains, evaluates the forces once, lets the DEM sub-cycle with them (drag
// implicit), and, for TwoWay, returns the exact impulse the grains received to the fluid
// as a face-centred source spread by the void-fraction weights.
//
// Stiff two-way drag: each grain drags against its own share of the surrounding fluid
// (a parcel of mass m_f = rho_f V_p sum_c w_c eps_c / (1 - eps_c), the fluid of its cells
// split by solid volume). The grain-parcel pair is integrated implicitly in every DEM half
// kick (rate k / (1 + (m_eff / m_f) h k) towards the parcel's current velocity), and the
// parcel gives up exactly the impulse the grain receives. So a dense bed whose drag
// response time is far below the fluid step relaxes to the mixture velocity instead of
// overshooting, and the fluid still receives exactly minus what the grains got.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/fluid_sampler.hpp"
#include "lesdem/coupling/grain_weights.hpp"
#include "lesdem/coupling/void_fraction_field.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/fluid/column_set.hpp"
#include "lesdem/fluid/field.hpp"

namespace lesdem::coupling {

/// The fluid solves the volume-averaged equations (fluid::equations::VolumeAveraged).
template <class Fluid>
concept volume_averaged_fluid = requires { requires Fluid::volume_averaged; };

/// Per-face momentum source handed to the fluid's step: u += dt_sub * a on every face
/// (volume-averaged fluid: dt_sub * a / eps_face), so the fluid receives a * rho_f *
/// V_face * dt over a whole step.
struct FaceSource {
  /// Accelerations on the u-, v- and w-faces, m/s^2.
  ///@{
  fluid::Field ax, ay, az;
  ///@}
  /// Face rows j < rows may be non-zero (the bed band); -1: any row. Above them every face
  /// is zero, and apply() skips them.
  int rows = -1;
  /// Adds dt_sub * a to the fluid's u, v, w (a volume-averaged fluid adds dt_sub * a /
  /// eps_face on its interior faces).
  template <class Fluid>
  void apply(Fluid& f, double dt_sub) const {
    if constexpr (volume_averaged_fluid<Fluid>) {
      f.add_face_source(ax, ay, az, dt_sub, rows);
      return;
    }
    auto add = [dt_sub, this](fluid::Field& u, const fluid::Field& a) {
      double* U = u.data();
      const double* A = a.data();
      const int top = rows < 0 ? a.ny() : std::min(rows, a.ny());
      parallel_for("lesdem::coupling::source", 0, a.nz(), [&](std::ptrdiff_t k) {
        for (std::ptrdiff_t q = a.index(0, 0, static_cast<int>(k)), e = a.index(0, top, static_cast<int>(k)); q < e; ++q)
          U[q] += dt_sub * A[q];
      });
    };
    add(f.u(), ax), add(f.v(), ay), add(f.w(), az);
  }
};

/// The coupler of the whole grid: nothing to add from other ranks.
struct NoHalo {
  /// Leaves the per-cell values (`components` per cell) as they are; returns `rows`.
  int sum(std::vector<double>&, int /*components*/, int rows) const { return rows; }
};

/// The exchange between a fluid and a grain system over one coupling interval: samples the
/// fluid at the grains, evaluates the forces, gives the DEM step its External hook, and
/// (two-way) spreads the returned momentum into a FaceSource.
/// \tparam Policy a coupling policy (OneWay<...> or TwoWay<...>)
/// \tparam Fluid the fluid solver (a fluid::ChannelFlow<...>)
/// \tparam Grains the grain system (a dem::System<...>)
/// \tparam Halo NoHalo, or (slab_coupler.hpp) the sum over the halo planes of a z slab
template <class Policy, class Fluid, class Grains, class Halo = NoHalo>
class Coupler {
  using Forces = typename Policy::forces_type;
  using Grid = typename Fluid::grid_type;
  static constexpr bool two_way = Policy::two_way && Forces::any_returns;
  static constexpr bool has_drag = Forces::has_drag;
  static constexpr bool has_added_mass = Forces::template needs<field::MaterialDerivative>;
  static constexpr bool need_eps =
      two_way || Forces::template needs<field::VoidFraction> || volume_averaged_fluid<Fluid>;

 public:
  /// True when the interval ends with a momentum source for the fluid (source()).
  static constexpr bool returns_momentum = two_way;
  /// Validates the policy (lesdem::Error on a bad parameter) and sizes the fields for the
  /// fluid's grid; `grains` gives gravity. `halo` and `z_origin` (m: where the fluid's grid
  /// starts along z) place a slab's extended grid (slab_coupler.hpp).
  Coupler(const Policy& policy, const Fluid& fluid, const Grains& grains, Halo halo = {}, double z_origin = 0.0)
      : policy_(policy), grid_(fluid.grid()), sampler_(fluid.grid(), grains.gravity()), cells_(fluid.grid()),
        halo_(std::move(halo)), z_origin_(z_origin) {
    require_in_range("coupling.min_void_fraction", policy.min_void_fraction, 0.0, 1.0, {false, false});
    if (policy.drag_response != DragResponse::parcel && policy.drag_response != DragResponse::held)
      throw Error("coupling.drag_response", std::to_string(static_cast<int>(policy.drag_response)), "parcel (0), held (1)");
    if (policy.drag_velocity != DragVelocity::interpolated && policy.drag_velocity != DragVelocity::cells)
      throw Error("coupling.drag_velocity", std::to_string(static_cast<int>(policy.drag_velocity)), "interpolated (0), cells (1)");
    if (policy.drag_velocity == DragVelocity::cells && !need_eps)
      throw Error("coupling.drag_velocity", "cells", "interpolated (a scene without void-fraction weights)");

    // Every parameter of the scene's coupling policies is checked here, once.
    if constexpr (requires { policy.void_fraction.validated(); }) policy_.void_fraction = policy.void_fraction.validated();
    policy_.forces = policy.forces.validated();
    eps_.minimum = policy.min_void_fraction;
    if constexpr (two_way) {
      const auto& g = fluid.grid();
      source_.ax = fluid::Field(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_x);
      source_.ay = fluid::Field(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_y);
      source_.az = fluid::Field(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_z);
    }
  }

  /// Starts an interval of length dt (the fluid step) with DEM sub-steps of dt_dem.
  void begin(const Fluid& fluid, Grains& grains, double dt, double dt_dem) {
    interval_ = dt;
    const double half = 0.5 * dt_dem;  // the DEM's half kick
    auto& p = grains.particles();
    const std::size_t n = grains.size();  // over slabs: the rank's own grains (its ghosts follow them in p)
    const auto* x = p.template data<dem::field::Position>();
    const auto* r = p.template data<dem::field::Radius>();
    auto pos = [&](std::size_t i) { return Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2] - z_origin_); };
    // Derived fluid fields are needed only up to the highest grain (+ the stencil), and only
    // in the cell columns round the grains (a quarter of a dune's floor).
    const double top = parallel_max("lesdem::coupling::top", 0, static_cast<std::ptrdiff_t>(n), 0.0,
                                    [&](std::ptrdiff_t i) { return x[3 * i + 1] + r[i]; });
    if constexpr (FluidSampler<Forces, Grid>::stored_fields > 0) {
      mark_grain_columns(n, pos);
      sampler_.update(fluid, last_dt_, grid_.locate_y(top) + 3, &columns_);
    } else {
      sampler_.update(fluid, last_dt_, grid_.locate_y(top) + 3);
    }
    eps_interval_ = last_dt_;
    last_dt_ = dt;
    // A grain must fit the channel: larger than the domain, its void fraction wraps onto itself.
    const double dmax = 2.0 * parallel_max("lesdem::coupling::dmax", 0, static_cast<std::ptrdiff_t>(n), 0.0,
                                           [&](std::ptrdiff_t i) { return r[i]; });
    const double lmin = std::min({grid_.lx(), grid_.ly(), grid_.lz()});
    if (dmax > lmin)
      throw Error("coupling: largest grain diameter", lesdem::detail::to_text(dmax),
                  "<= the smallest domain length (" + lesdem::detail::to_text(lmin) + " m)");
    if constexpr (need_eps) {
      weights_.build(policy_.void_fraction, grid_, n, pos, [&](std::size_t i) { return r[i]; });
      eps_.update(grid_, weights_, [&](std::size_t i) { return 4.18879020478639098 * r[i] * r[i] * r[i]; },
                  [&](std::vector<double>& solid, int rows) { return halo_.sum(solid, 1, rows); });
    }
    gid_.resize(n), force_.resize(n), drag_.resize(n), g_.resize(n);
    const auto* v = p.template data<dem::field::Velocity>();
    const auto* m = p.template data<dem::field::Mass>();
    const auto* id = p.template data<dem::field::GlobalId>();
    const double rho = fluid.properties().density;
    parallel_for("lesdem::coupling::forces", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t ii) {
      const auto i = static_cast<std::size_t>(ii);
      FluidSample s = sampler_.sample(fluid, pos(i));
      double parcel = 0.0;  // fluid-to-grain volume ratio sum_c w eps / (1 - eps) (clamped cells: their water only)
      if constexpr (need_eps) {
        double e = 0.0;
        for (auto q = weights_.begin(i); q < weights_.end(i); ++q) {
          const auto c = static_cast<std::size_t>(weights_.cell(q));
          e += weights_.weight(q) * eps_.eps[c];
          parcel += weights_.weight(q) * eps_.fluid_per_solid[c];
        }
        s.void_fraction = e;
        if (policy_.drag_velocity == DragVelocity::cells) {  // the weights' cells' centre velocities
          Vec3 u = Vec3::Zero();
          for (auto q = weights_.begin(i); q < weights_.end(i); ++q) u += weights_.weight(q) * cell_centre_velocity(fluid, weights_.cell(q));
          s.velocity = u;
        }
      }
      const Vec3 vi(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      const GrainSample gs{vi, 2.0 * r[i], m[i]};
      const GrainForcing f = policy_.forces.evaluate(s, gs);
      gid_[i] = id[i];
      force_[i] = f.explicit_force;
      auto& st = g_[i];
      st.returned = f.returned_force;
      st.added_mass = f.added_mass;
      st.v_start = vi;
      st.weight_row = i;
      auto& d = drag_[i];
      d.effective_mass = m[i] + f.added_mass;
      const double rate = f.drag_coefficient / d.effective_mass;
      const double ratio = two_way && policy_.drag_response == DragResponse::parcel && parcel > 0.0 ? d.effective_mass / (rho * gs.volume() * parcel) : 0.0;
      d.rate = rate / (1.0 + ratio * half * rate);  // the parcel's response, fixed for the interval
      d.share = ratio / d.effective_mass;
      d.target = s.velocity;
      d.impulse = Vec3::Zero();
    });
    departed_.clear();
  }

  /// The External hook the DEM step calls (dem/external.hpp).
  struct External {
    Coupler* c;  ///< the coupler it reads and writes
    static constexpr bool has_force = true;  ///< explicit fluid forces
    static constexpr bool has_drag = Coupler::has_drag;  ///< a Drag<...> is in the force list
    static constexpr bool has_added_mass = Coupler::has_added_mass;  ///< AddedMass is in the list
    Vec3 force(std::size_t i) const { return c->force_[i]; }  ///< explicit force on grain i, N
    /// Implicit drag rate k of grain i, 1/s: K / m_eff, reduced (two-way) by the response of
    /// the grain's fluid parcel.
    double drag_rate(std::size_t i) const { return c->drag_[i].rate; }
    Vec3 drag_velocity(std::size_t i) const { return c->drag_[i].target; }  ///< fluid velocity u the drag relaxes to, m/s
    /// Records the drag impulse J (N s) grain i received (two-way: the parcel velocity loses it).
    void add_drag_impulse(std::size_t i, const Vec3& j) const {
      auto& d = c->drag_[i];
      d.impulse += j;
      if constexpr (two_way) d.target -= j * d.share;  // the parcel gives what the grain gets
    }
    double effective_mass(std::size_t i) const { return c->drag_[i].effective_mass; }  ///< m + added mass, kg
  };
  External external() { return External{this}; }  ///< the hook to pass to the DEM step

  /// After each DEM sub-step: follow the re-sorting and removal the step reports
  /// (dem::System's permutation(): new index k came from old index permutation()[k]); the
  /// global ids check that the bookkeeping agrees, and grains that left keep their impulse.
  void after_substep(const Grains& grains) {
    const auto& p = grains.particles();
    const std::size_t n = grains.size();
    if (!grains.reordered()) {
      if (n != gid_.size())
        throw Error("coupling: grains in the DEM", std::to_string(n), std::to_string(gid_.size()) + " (none added or removed outside a step)");
      return;
    }
    const auto* id = p.template data<dem::field::GlobalId>();
    const std::vector<std::size_t>& old = grains.permutation();
    std::vector<char> kept(gid_.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (old[i] >= gid_.size() || gid_[old[i]] != id[i])
        throw Error("coupling: grain global id", std::to_string(id[i]), "a grain present when the interval began");
      kept[old[i]] = 1;
    }
    for (std::size_t i = 0; i < gid_.size(); ++i)
      if (!kept[i]) departed_.push_back({g_[i], drag_[i].impulse});  // impulse still returned
    auto gather = [&](auto& a) {
      std::remove_cvref_t<decltype(a)> next(n);
      for (std::size_t i = 0; i < n; ++i) next[i] = a[old[i]];
      a.swap(next);
    };
    gather(gid_), gather(force_), gather(drag_), gather(g_);
  }

  /// Ends the interval: for TwoWay, builds the fluid's face source from the impulses.
  void end(const Fluid& fluid, const Grains& grains) {
    if constexpr (two_way) {
      const auto& p = grains.particles();
      const auto* v = p.template data<dem::field::Velocity>();
      auto momentum = [&](const GrainState& s, const Vec3& impulse, const Vec3& v_end) {
        // Drag (implicit) + explicit disturbance forces - the implicit added-mass part.
        return Vec3(impulse + s.returned * interval_ - s.added_mass * (v_end - s.v_start));
      };
      const std::size_t n = g_.size();
      // Per weight-row momentum: rows are the grains as they were at begin().
      row_momentum_.assign(3 * weights_.grains(), 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 dp = momentum(g_[i], drag_[i].impulse, Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
        for (int d = 0; d < 3; ++d) row_momentum_[3 * g_[i].weight_row + d] = dp[d];
      }
      for (const auto& [s, impulse] : departed_) {
        const Vec3 dp = momentum(s, impulse, s.v_start);  // its last velocity is unknown; the implicit added-mass part is dropped
        for (int d = 0; d < 3; ++d) row_momentum_[3 * s.weight_row + d] = dp[d];
      }
      weights_.template scatter<3>(cell_momentum_, cells_.size(),
                                   [&](std::size_t row, int d) { return row_momentum_[3 * row + d]; }, &momentum_rows_);
      momentum_band_ = std::max(weights_.rows(), halo_.sum(cell_momentum_, 3, weights_.rows()));
      momentum_rows_ = momentum_band_;  // the rows the next scatter resets
      to_faces(fluid.properties().density);
    }
  }

  /// Saves / restores what an interval inherits from the previous one (the sampler's
  /// previous velocity, the last interval length): with the fluid's and the DEM's own
  /// checkpoints, a restarted run continues bit-identically.
  template <class Writer>
  void save(Writer& w, const std::string& prefix = "coupling.") const {
    w.put(prefix + "last_dt", last_dt_);
    sampler_.save(w, prefix + "sampler.");
  }
  /// Restores what save() wrote (throws lesdem::Error when records are missing).
  template <class Reader>
  void load(const Reader& r, const std::string& prefix = "coupling.") {
    last_dt_ = r.get_double(prefix + "last_dt");
    sampler_.load(r, prefix + "sampler.");
  }

  const FaceSource& source() const { return source_; }  ///< momentum source for the fluid (two-way)
  const VoidFractionField& void_fraction() const { return eps_; }  ///< eps of the current interval
  /// Time from the previous interval's eps to this one's, s (0 in the first interval).
  double void_fraction_interval() const { return eps_interval_; }
  /// Momentum (N s) the grains received from disturbance forces in the last interval.
  Vec3 returned_momentum() const {
    Vec3 s = Vec3::Zero();
    const int rows = std::min(momentum_rows_, grid_.ny());  // above the band every cell is zero
    for (int k = 0; k < grid_.nz(); ++k)
      for (int j = 0; j < rows; ++j)
        for (std::int64_t c = cells_(0, j, k), e = c + grid_.nx(); c < e; ++c)
          s += Vec3(cell_momentum_[3 * c], cell_momentum_[3 * c + 1], cell_momentum_[3 * c + 2]);
    return s;
  }

 private:
  // What the half kicks of every sub-step read and write, packed in one 72-byte record per
  // grain: the kick streams through these alone. `rate` is already reduced by the parcel's
  // response; `share` = ratio / m_eff turns a drag impulse into the parcel's velocity loss.
  struct DragState {
    Vec3 target = Vec3::Zero(), impulse = Vec3::Zero();
    double rate = 0, effective_mass = 0, share = 0;
  };
  // The rest of a grain's interval state, read once at end().
  struct GrainState {
    Vec3 returned = Vec3::Zero(), v_start = Vec3::Zero();
    double added_mass = 0;
    std::size_t weight_row = 0;
  };
  struct Departed {
    GrainState state;
    Vec3 impulse;
  };

  // The velocity at the centre of coupling cell c (CellIndex numbering: c = i + nx (j + ny k)),
  // the mean of its two faces in each direction.
  Vec3 cell_centre_velocity(const Fluid& fluid, std::int64_t c) const {
    const int nx = grid_.nx(), ny = grid_.ny();
    const int i = static_cast<int>(c % nx), j = static_cast<int>((c / nx) % ny), k = static_cast<int>(c / (static_cast<std::int64_t>(nx) * ny));
    const auto& u = fluid.u();
    const auto& v = fluid.v();
    const auto& w = fluid.w();
    return {0.5 * (u(i, j, k) + u(i + 1, j, k)), 0.5 * (v(i, j, k) + v(i, j + 1, k)), 0.5 * (w(i, j, k) + w(i, j, k + 1))};
  }

  // Cell momentum -> face accelerations. x and z: half to each face of the cell (uniform,
  // periodic); y: half to each interior face, all of it to the interior face for the wall
  // cells (a wall face cannot move), so the faces receive exactly the cells' total. Only the
  // face rows of the band and those the previous interval wrote are visited.
  void to_faces(double rho) {
    const int nx = grid_.nx(), ny = grid_.ny(), nz = grid_.nz();
    auto& ax = source_.ax;
    auto& ay = source_.ay;
    auto& az = source_.az;
    const double scale = -1.0 / (rho * interval_);  // fluid gets minus the grains' momentum
    const double dx = grid_.dx(), dz = grid_.dz();
    // Face rows j <= band rows can be non-zero (the v faces on the band's top).
    const int rows = std::min(momentum_band_, ny) + 1;
    const int top = std::min(std::max(rows, face_rows_), ny + 1);
    face_rows_ = rows;
    source_.rows = rows;
    parallel_for("lesdem::coupling::to_faces", 0, nz, [&](std::ptrdiff_t kk) {
      const int k = static_cast<int>(kk), km = (k + nz - 1) % nz;
      for (int j = 0; j < top; ++j) {
        auto M = [&](int i, int jj, int kq, int d) { return cell_momentum_[3 * static_cast<std::size_t>(cells_(i, jj, kq)) + d]; };
        const double vol_x = j < ny ? dx * grid_.dy(j) * dz : 0.0;
        const double vol_y = j > 0 && j < ny ? dx * grid_.dyc(j) * dz : 0.0;
        const double below = j - 1 == 0 ? 1.0 : 0.5, above = j == ny - 1 ? 1.0 : 0.5;
        for (int i = 0; i < nx; ++i) {
          const int im = i == 0 ? nx - 1 : i - 1;
          if (j < ny) {
            ax(i, j, k) = scale * 0.5 * (M(im, j, k, 0) + M(i, j, k, 0)) / vol_x;
            az(i, j, k) = scale * 0.5 * (M(i, j, km, 2) + M(i, j, k, 2)) / vol_x;
          }
          if (j == 0 || j == ny) {
            ay(i, j, k) = 0.0;
          } else {
            ay(i, j, k) = scale * (below * M(i, j - 1, k, 1) + above * M(i, j, k, 1)) / vol_y;
          }
        }
      }
    });
  }

  // The cell columns the sampler's stencils read at the n grains' positions pos(i).
  template <class Pos>
  void mark_grain_columns(std::size_t n, const Pos& pos) {
    columns_.reset(grid_.nx(), grid_.nz());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = pos(i);
      columns_.mark_around(p.x(), p.z(), grid_.dx(), grid_.dz());
    }
    columns_.finish();
  }

  Policy policy_;
  Grid grid_;  // a copy: the coupler must not dangle when its stepper moves
  FluidSampler<Forces, Grid> sampler_;
  fluid::ColumnSet columns_;  // the cell columns round the grains, for the sampler
  CellIndex cells_;
  GrainWeights weights_;
  VoidFractionField eps_;
  // Per grain, in the DEM's current storage order (re-sorted with it by global id).
  std::vector<std::uint64_t> gid_;
  std::vector<Vec3> force_;
  std::vector<DragState> drag_;
  std::vector<GrainState> g_;
  std::vector<Departed> departed_;
  std::vector<double> row_momentum_, cell_momentum_;
  int momentum_rows_ = 0, face_rows_ = 0;  // band rows written last interval (GrainWeights::scatter)
  int momentum_band_ = 0;                  // rows of this interval's cell momentum (every rank's over slabs)
  [[no_unique_address]] Halo halo_;
  double z_origin_ = 0.0;
  FaceSource source_;
  double interval_ = 0, last_dt_ = 0, eps_interval_ = 0;
};

}  // namespace lesdem::coupling
