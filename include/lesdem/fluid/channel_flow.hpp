// SPDX-License-Identifier: MIT
// ChannelFlow: the incompressible LES/DNS of plane channel flow. Staggered 2nd-order
// energy-conserving finite differences on a stretched grid, Wray's low-storage RK3 with a
// direct FFT-tridiagonal pressure projection per substage, SGS and forcing as policies.
// Steppers do no output: statistics, checkpoints and plots are asked for by the caller.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <type_traits>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/detail/volume_averaging.hpp"
#include "lesdem/fluid/equations/equations.hpp"
#include "lesdem/fluid/equations/incompressible.hpp"
#include "lesdem/fluid/equations/volume_averaged.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/fluid/forcing/flow_forcing.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/metrics.hpp"
#include "lesdem/fluid/operators.hpp"
#include "lesdem/fluid/poisson/fft_tridiagonal.hpp"
#include "lesdem/fluid/poisson/slab_fft_tridiagonal.hpp"
#include "lesdem/fluid/sgs/none.hpp"
#include "lesdem/fluid/sgs/subgrid_model.hpp"
#include "lesdem/fluid/slab_halo.hpp"
#include "lesdem/fluid/statistics.hpp"
#include "lesdem/fluid/time/low_storage_rk3.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/communicator.hpp"
#include "lesdem/parallel/serial.hpp"

namespace lesdem::fluid {

/// Fluid material properties.
struct FluidProperties {
  double density = 1000.0;  ///< rho_f, kg/m^3, > 0
  double viscosity = 1e-6;  ///< kinematic viscosity nu, m^2/s, > 0
  /// Throws lesdem::Error unless density and viscosity are > 0 and finite.
  void validate() const {
    require_positive("FluidProperties.density", density);
    require_positive("FluidProperties.viscosity", viscosity);
  }
};

/// The null momentum source: step(dt) == step(dt, NoSource{}).
struct NoSource {
  /// Does nothing (the source interface: apply(fluid, dt)).
  void apply(auto&, double) const {}
};

namespace detail {
struct NoField {};
}  // namespace detail

/// A wall of the channel: y = 0 or y = L_y.
enum class ChannelWall { bottom, top };

/// Incompressible channel flow between walls at y = 0 and y = ly, periodic in x and z.
/// \tparam Grid a lesdem::grid::ChannelGrid<...>
/// \tparam Sgs a SubgridModel (sgs::None, sgs::Smagorinsky, sgs::Wale)
/// \tparam Forcing a FlowForcing (forcing::ConstantFlowRate, forcing::ConstantPressureGradient)
/// \tparam TimeScheme time::LowStorageRK3<time::ExplicitDiffusion>
/// \tparam Fft the pressure solver's FftBackend (Fftw when linked, EigenFft otherwise)
/// \tparam Equations equations::Incompressible (div u = 0, the default) or
///         equations::VolumeAveraged (eps in continuity and momentum, eps from the coupler)
/// \tparam Comm parallel::Serial (the default: the whole grid here) or parallel::Mpi: each
///         rank holds the z-slab fluid::z_slab(nz, comm) of every field (local k = global k -
///         slab().k_begin), exchanges its z ghosts with the neighbouring slabs, solves the
///         pressure with poisson::SlabFftTridiagonal and reduces over the ranks (bulk
///         velocity, wall stress, energy, time-step limits, statistics, the volume-averaged
///         projection's inner products); save / load write and read this rank's slab (one file per rank, restored
///         at the same rank count).
template <class Grid, class Sgs = sgs::None, class Forcing = forcing::ConstantFlowRate,
          class TimeScheme = time::LowStorageRK3<time::ExplicitDiffusion>, class Fft = poisson::DefaultFft,
          class Equations = equations::Incompressible, class Comm = parallel::Serial>
class ChannelFlow {
  static_assert(parallel::Communicator<Comm>,
                "lesdem::fluid::ChannelFlow<..., Comm>: Comm must model parallel::Communicator (parallel::Serial, "
                "parallel::Mpi; see lesdem/parallel/communicator.hpp)");
  static constexpr bool distributed = !std::same_as<Comm, parallel::Serial>;

  static_assert(sgs::SubgridModel<Sgs>,
                "lesdem::fluid::ChannelFlow<Grid, Sgs, ...>: Sgs must model SubgridModel (see fluid/sgs/subgrid_model.hpp)");
  static_assert(forcing::FlowForcing<Forcing>,
                "lesdem::fluid::ChannelFlow<Grid, Sgs, Forcing, ...>: Forcing must model FlowForcing (see fluid/forcing/flow_forcing.hpp)");
  static_assert(time::TimeScheme<TimeScheme>,
                "lesdem::fluid::ChannelFlow<..., TimeScheme>: TimeScheme must model TimeScheme (see fluid/time/low_storage_rk3.hpp)");
  static_assert(equations::Equations<Equations>,
                "lesdem::fluid::ChannelFlow<..., Equations>: Equations must model Equations (equations::Incompressible, "
                "equations::VolumeAveraged; see fluid/equations/equations.hpp)");

 public:
  using grid_type = Grid;                ///< the ChannelGrid
  using sgs_type = Sgs;                  ///< the subgrid model
  using forcing_type = Forcing;          ///< the mean flow forcing
  using time_scheme_type = TimeScheme;   ///< the time scheme
  using equations_type = Equations;      ///< the fluid equations
  using comm_type = Comm;                ///< the communicator (parallel::Serial: one rank)
  /// The pressure solver: FftTridiagonal on one rank, SlabFftTridiagonal over MPI ranks.
  using poisson_type = std::conditional_t<distributed, poisson::SlabFftTridiagonal, poisson::FftTridiagonal<Fft>>;
  /// eps enters continuity and momentum (set_void_fraction each coupling interval).
  static constexpr bool volume_averaged = Equations::volume_averaged;
  static constexpr bool has_nu_t = Sgs::has_viscosity;  ///< an eddy-viscosity field is stored
  /// Wall-normal diffusion is implicit (CrankNicolsonWallNormal).
  static constexpr bool implicit_y = TimeScheme::diffusion_type::implicit_wall_normal;
  /// Field when has_nu_t, else an empty placeholder.
  using nu_t_storage = std::conditional_t<has_nu_t, Field, detail::NoField>;
  /// The void-fraction state when volume_averaged, else an empty placeholder.
  using averaging_storage = std::conditional_t<volume_averaged, detail::VolumeAveraging<Comm>, detail::NoField>;

  /// Validates every parameter (lesdem::Error on bad input). The flow starts at rest
  /// (volume-averaged: with eps = 1 everywhere until set_void_fraction).
  /// With parallel::Mpi, every rank of comm constructs it (collective: the solver's plans).
  ChannelFlow(Grid grid, FluidProperties props, Sgs sgs = {}, Forcing forcing = {}, Equations eq = {}, Comm comm = {})
      : grid_(std::move(grid)), props_(props), sgs_(sgs), forcing_(forcing), comm_(comm),
        slab_(z_slab(grid_.nz(), comm_)), m_(slab_metrics(grid_, slab_)), poisson_(make_poisson(grid_, comm_)),
        u_(m_.nx, m_.ny, m_.nz, Staggering::face_x), v_(m_.nx, m_.ny, m_.nz, Staggering::face_y),
        w_(m_.nx, m_.ny, m_.nz, Staggering::face_z), p_(m_.nx, m_.ny, m_.nz, Staggering::centre),
        hu_(u_), hv_(v_), hw_(w_), ou_(u_), ov_(v_), ow_(w_), stats_(m_.ny) {
    props_.validate();
    sgs_.validate();
    forcing_.validate();
    eq.validate();
    if constexpr (has_nu_t) nut_ = Field(m_.nx, m_.ny, m_.nz, Staggering::centre);
    if constexpr (volume_averaged) va_ = detail::VolumeAveraging<Comm>(m_, eq, comm_, slab_);
    if constexpr (!Forcing::holds_flow_rate) f_drive_ = forcing_.acceleration;
    else if (forcing_.bulk_velocity != 0.0) target_ub_ = forcing_.bulk_velocity, target_set_ = true;
  }

  const Grid& grid() const { return grid_; }                     ///< the grid
  const Metrics& metrics() const { return m_; }                   ///< the grid metrics
  const FluidProperties& properties() const { return props_; }    ///< density and viscosity
  const Sgs& sgs() const { return sgs_; }                         ///< the subgrid model
  const Forcing& forcing() const { return forcing_; }             ///< the forcing policy
  double time() const { return time_; }                           ///< simulated time, s
  long long steps() const { return steps_; }                      ///< steps taken
  const Comm& comm() const { return comm_; }                      ///< the communicator
  /// The planes of the grid this rank holds (all of them with parallel::Serial); the fields'
  /// local plane k is global plane k + slab().k_begin.
  const ZSlab& slab() const { return slab_; }

  /// Staggered velocity components and kinematic pressure (m^2/s^2), ghosts included,
  /// access f(i, j, k); index conventions in field.hpp. After modifying u, v, w directly,
  /// call refresh() (ghosts, nu_t) before the next step or query.
  Field& u() { return u_; }
  Field& v() { return v_; }              ///< wall-normal velocity (face_y), m/s
  Field& w() { return w_; }              ///< spanwise velocity (face_z), m/s
  Field& p() { return p_; }              ///< kinematic pressure (centre), m^2/s^2
  const Field& u() const { return u_; }  ///< streamwise velocity (face_x), m/s
  const Field& v() const { return v_; }  ///< wall-normal velocity (face_y), m/s
  const Field& w() const { return w_; }  ///< spanwise velocity (face_z), m/s
  const Field& p() const { return p_; }  ///< kinematic pressure (centre), m^2/s^2
  /// Eddy viscosity at cell centres (only when Sgs has one).
  const Field& nu_t() const requires has_nu_t { return nut_; }

  /// Current mean streamwise body force per unit mass f_drive (m/s^2) = -dP_mean/dx / rho.
  double driving_acceleration() const { return f_drive_; }
  /// Target bulk velocity of ConstantFlowRate (m/s), once set.
  double target_bulk_velocity() const { return target_ub_; }
  /// Holds the bulk velocity at ub (m/s) from the next step on: a flow started at rest (a
  /// pour in still water) then driven, without a checkpoint that carries the target. Only
  /// with a Forcing that holds the flow rate; throws lesdem::Error for a non-finite ub.
  void set_target_bulk_velocity(double ub) {
    static_assert(Forcing::holds_flow_rate, "ChannelFlow::set_target_bulk_velocity: the Forcing must hold the flow rate (forcing::ConstantFlowRate)");
    if (!std::isfinite(ub)) throw Error("ChannelFlow target bulk velocity", lesdem::detail::to_text(ub), "finite (m/s)");
    target_ub_ = ub, target_set_ = true;
  }

  /// Bulk velocity U_b = int u dV / (Lx Ly Lz), m/s.
  double bulk_velocity() const {
    const double s = detail::reduce("lesdem::fluid::bulk", m_.ny, work(), 0.0, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double a = 0.0;
      for (int k = 0; k < m_.nz; ++k)
        for (int i = 0; i < m_.nx; ++i) a += u_(i, j, k);
      return a * m_.dy_of(j);
    });
    return comm_.sum(s) / (static_cast<double>(m_.nx) * slab_.nz_total * m_.ly);
  }

  /// Discrete kinetic energy per unit mass, 1/2 sum(u^2 V) over the staggered volumes, m^5/s^2.
  double kinetic_energy() const { return kinetic_energy_of(u_, v_, w_); }
  /// max |div u| over the cells, 1/s.
  double max_divergence() const {
    Field d(m_.nx, m_.ny, m_.nz, Staggering::centre);
    ops::divergence(m_, u_, v_, w_, d);
    return comm_.max(max_abs(d));
  }
  /// max |div(eps u) + d eps / dt| over the cells, 1/s: the continuity residual of the
  /// equations solved (= max_divergence() for Incompressible).
  double max_mass_residual() const {
    if constexpr (!volume_averaged) {
      return max_divergence();
    } else {
      Field d(m_.nx, m_.ny, m_.nz, Staggering::centre);
      va_.mass_residual(m_, u_, v_, w_, d);
      return comm_.max(max_abs(d));
    }
  }

  /// Volume-averaged only: the fluid volume fraction of every cell for the coming step,
  /// cells numbered c = i + nx (j + ny k) (k local to the slab() over MPI ranks), each in
  /// (0, 1]; `dt` (s) is the time since the previous call (0: none), which gives d eps / dt
  /// for continuity.
  void set_void_fraction(std::span<const double> cells, double dt) requires volume_averaged { va_.set(m_, cells, dt); }
  /// Volume-averaged only: eps at cell centres (ghosts valid).
  const Field& void_fraction() const requires volume_averaged { return va_.eps(); }
  /// Volume-averaged only: eps on the faces of staggering s (mean of the two cells; 0 on walls).
  const Field& face_void_fraction(Staggering s) const requires volume_averaged { return va_.face_eps(s); }
  /// Volume-averaged only: conjugate-gradient iterations of the last projection.
  int pressure_iterations() const requires volume_averaged { return va_.last_iterations(); }
  /// Volume-averaged only: u += dt a / eps_f on interior faces (a momentum source per unit
  /// volume and density: the fluid of a face holds eps_f of it); only face rows j < rows
  /// (-1: all), where a source confined to a bed band is non-zero.
  void add_face_source(const Field& ax, const Field& ay, const Field& az, double dt, int rows = -1) requires volume_averaged {
    va_.add_source(m_, u_, v_, w_, ax, ay, az, dt, rows);
  }

  /// max over faces of |u|, |v|, |w|, m/s.
  double max_velocity() const {
    return comm_.max(detail::reduce("lesdem::fluid::maxvel", m_.ny, work(), 0.0, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double a = 0.0;
      for (int k = 0; k < m_.nz; ++k)
        for (int i = 0; i < m_.nx; ++i)
          a = std::max({a, std::abs(u_(i, j, k)), std::abs(v_(i, j, k)), std::abs(w_(i, j, k))});
      return a;
    }, max2));
  }

  /// Largest stable time step, s: min(cfl / max(|u|/dx + |v|/dy + |w|/dz),
  /// 1.65 / (4 max(nu_eff (1/dx^2 + 1/dy^2 + 1/dz^2)))) (RK3's advective and viscous
  /// stability limits, the latter for the explicitly treated terms: without 1/dy^2 under
  /// CrankNicolsonWallNormal).
  /// \param cfl Courant number, in (0, 1]; default 0.5
  double stable_dt(double cfl = 0.5) const {
    require_in_range("stable_dt cfl", cfl, 0.0, 1.0, {false, true});
    const double ix2 = m_.idx * m_.idx, iz2 = m_.idz * m_.idz;
    const auto sj = u_.stride_j();
    struct Two { double adv, vis; };
    const Two local = detail::reduce<Two>("lesdem::fluid::stable_dt", m_.ny, work(), Two{0, 0}, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      const double iy = m_.idy[j + 1];
      Two t{0, 0};
      for (int k = 0; k < m_.nz; ++k) {
        const std::ptrdiff_t c0 = u_.index(0, j, k);
        for (int i = 0; i < m_.nx; ++i) {
          const std::ptrdiff_t c = c0 + i;
          const double* V = v_.data();
          const double a = std::abs(u_.data()[c]) * m_.idx + std::max(std::abs(V[c]), std::abs(V[c + sj])) * iy +
                           std::abs(w_.data()[c]) * m_.idz;
          t.adv = std::max(t.adv, a);
          double nu = props_.viscosity;
          if constexpr (has_nu_t) nu += nut_.data()[c];
          t.vis = std::max(t.vis, nu * (ix2 + (implicit_y ? 0.0 : iy * iy) + iz2));
        }
      }
      return t;
    }, [](Two a, Two b) { return Two{std::max(a.adv, b.adv), std::max(a.vis, b.vis)}; });
    const Two r{comm_.max(local.adv), comm_.max(local.vis)};
    const double dt_adv = r.adv > 0 ? cfl / r.adv : std::numeric_limits<double>::infinity();
    const double dt_vis = 1.65 / (4.0 * r.vis);
    last_dt_adv_ = dt_adv;
    last_dt_vis_ = dt_vis;
    return std::min(dt_adv, dt_vis);
  }
  /// The advective and viscous limits found by the last stable_dt call, s.
  double last_advective_dt() const { return last_dt_adv_; }
  double last_viscous_dt() const { return last_dt_vis_; }  ///< viscous limit, s (see above)

  /// One RK3 step of dt seconds (> 0).
  void step(double dt) {
    NoSource none;
    step(dt, none);
  }

  /// One RK3 step with a momentum source: source.apply(*this, dt_substage) is called in every
  /// substage after the predictor velocity is formed and before the projection; it may
  /// modify u, v, w in place (interior faces). dt_substage = alpha_s dt.
  template <class Source>
  void step(double dt, Source& source) {
    if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("ChannelFlow::step dt", lesdem::detail::to_text(dt), "> 0, finite (s)");
    if (!ready_) refresh();
    if constexpr (Forcing::holds_flow_rate) {
      if (!target_set_) target_ub_ = bulk_velocity(), target_set_ = true;
    }
    double shift_total = 0.0;
    for (int s = 0; s < TimeScheme::stages; ++s) {
      const double g = TimeScheme::gamma[s], z = TimeScheme::zeta[s], a = g + z;
      {
        auto sc = timers_.scope(t_rhs_);
        const ops::RhsTerms terms{true, true, !implicit_y};
        if constexpr (has_nu_t)
          ops::momentum_rhs<true>(m_, u_, v_, w_, props_.viscosity, &nut_, hu_, hv_, hw_, terms);
        else
          ops::momentum_rhs<false>(m_, u_, v_, w_, props_.viscosity, nullptr, hu_, hv_, hw_, terms);
        if constexpr (volume_averaged) va_.correct_advection(m_, u_, v_, w_, hu_, hv_, hw_);
      }
      {
        auto sc = timers_.scope(t_update_);
        double fx = 0.0;
        if constexpr (!Forcing::holds_flow_rate) fx = a * dt * f_drive_;
        // implicit y-diffusion: the last step's driving force goes into the predictor too
        // (incremental, like the pressure), the flow-rate shift then only corrects it
        if constexpr (Forcing::holds_flow_rate && implicit_y) fx = a * dt * f_drive_;
        if constexpr (!implicit_y) {
          predictor(dt * g, s == 0 ? 0.0 : dt * z, fx);
        } else {
          increment(dt * g, s == 0 ? 0.0 : dt * z, fx);
          // incremental pressure correction: with an implicit viscous operator the old
          // pressure gradient must be in the predictor, or the splitting error
          // (c/2) Lyy c grad(p) makes the scheme first order in dt
          ops::subtract_gradient(m_, hu_, hv_, hw_, p_, a * dt);
          const Field* nt = nullptr;
          if constexpr (has_nu_t) nt = &nut_;
          constexpr bool var = has_nu_t;
          ops::implicit_wall_normal<var>(m_, ops::Component::u, u_, hu_, props_.viscosity, nt, a * dt, scratch_);
          ops::implicit_wall_normal<var>(m_, ops::Component::v, v_, hv_, props_.viscosity, nt, a * dt, scratch_);
          ops::implicit_wall_normal<var>(m_, ops::Component::w, w_, hw_, props_.viscosity, nt, a * dt, scratch_);
        }
      }
      source.apply(*this, a * dt);
      // volume-averaged: the flow-rate shift goes before the projection (after it, a
      // uniform shift would break div(eps u) where eps varies; the projection leaves the
      // bulk velocity unchanged, x being periodic)
      if constexpr (volume_averaged && Forcing::holds_flow_rate) shift_total += shift_to_target_flow_rate();
      {
        auto sc = timers_.scope(t_pressure_);
        update_ghosts(u_);
        update_ghosts(v_);
        update_ghosts(w_);
        Field& q = implicit_y ? phi_ : p_;  // the pressure, or its increment (Crank-Nicolson)
        if constexpr (volume_averaged) {
          va_.project(m_, poisson_, u_, v_, w_, q, a * dt);
        } else {
          ops::divergence(m_, u_, v_, w_, q, 1.0 / (a * dt));
          poisson_.solve(q);
          update_ghosts(q);
          ops::subtract_gradient(m_, u_, v_, w_, q, a * dt);
        }
        if constexpr (implicit_y) {  // p += phi
          double* P = p_.data();
          const double* F = phi_.data();
          parallel_for("lesdem::fluid::p_plus_phi", 0, static_cast<std::ptrdiff_t>(p_.size()),
                       [&](std::ptrdiff_t c) { P[c] += F[c]; });
        }
      }
      if constexpr (!volume_averaged && Forcing::holds_flow_rate) shift_total += shift_to_target_flow_rate();
      update_ghosts(u_);
      update_ghosts(v_);
      update_ghosts(w_);
      if constexpr (has_nu_t) {
        // nu_t is frozen within a step (as OpenFOAM's PIMPLE does): one evaluation per
        // step, from the end-of-step state, valid for the next step's three substages.
        if (s == TimeScheme::stages - 1) {
          auto sc = timers_.scope(t_sgs_);
          compute_nu_t();
        }
      }
    }
    if constexpr (Forcing::holds_flow_rate) f_drive_ = (implicit_y ? f_drive_ : 0.0) + shift_total / dt;
    time_ += dt;
    ++steps_;
  }

  /// Recomputes every ghost layer (and nu_t) from the interior: call after editing u, v, w.
  void refresh() {
    update_ghosts(u_);
    update_ghosts(v_);
    update_ghosts(w_);
    update_ghosts(p_);
    if constexpr (has_nu_t) compute_nu_t();
    ready_ = true;
  }

  /// Projects the current velocity onto the divergence-free space (p unchanged).
  void project() {
    update_ghosts(u_);
    update_ghosts(v_);
    update_ghosts(w_);
    Field phi(m_.nx, m_.ny, m_.nz, Staggering::centre);
    ops::divergence(m_, u_, v_, w_, phi);
    poisson_.solve(phi);
    update_ghosts(phi);
    ops::subtract_gradient(m_, u_, v_, w_, phi, 1.0);
    refresh();
  }

  /// Laminar Poiseuille profile with bulk velocity ub (m/s, finite; either sign):
  /// u = 1.5 ub (1 - (y/delta - 1)^2). Throws lesdem::Error for a NaN or infinite ub.
  void set_laminar(double ub) {
    require_finite("set_laminar ub", ub);
    set_profile([&](double y) {
      const double e = y / (0.5 * m_.ly) - 1.0;
      return 1.5 * ub * (1.0 - e * e);
    });
  }

  /// Turbulent start: Reichardt's law-of-the-wall profile scaled to bulk velocity ub (m/s)
  /// at friction velocity u_tau (m/s), plus perturbations of amplitude `amplitude` ub that
  /// trigger turbulence within a few eddy turnovers: streamwise vortex pairs (v, w from a
  /// stream function, discretely divergence-free) at the near-wall streak spacing
  /// lambda_z+ ~ 150 and at the box scale, meandering in x, streaks in u, and weak
  /// deterministic noise; projected afterwards.
  /// Throws lesdem::Error for a non-finite ub, u_tau not > 0 or amplitude outside [0, 10].
  void set_turbulent(double ub, double u_tau, double amplitude = 0.1, std::uint64_t seed = 12345) {
    require_finite("set_turbulent ub", ub);
    require_positive("set_turbulent u_tau", u_tau);
    require_in_range("set_turbulent amplitude", amplitude, 0.0, 10.0);  // of ub; 1e300 would overflow the field
    const double nu = props_.viscosity, h = 0.5 * m_.ly;
    auto reichardt = [&](double y) {
      const double yp = std::min(y, m_.ly - y) * u_tau / nu;
      return u_tau * (std::log(1.0 + 0.41 * yp) / 0.41 + 7.8 * (1.0 - std::exp(-yp / 11.0) - yp / 11.0 * std::exp(-yp / 3.0)));
    };
    double mean = 0.0;
    for (int j = 0; j < m_.ny; ++j) mean += reichardt(m_.yc_of(j)) * m_.dy_of(j);
    mean /= m_.ly;
    const double scale = mean > 0 ? ub / mean : 1.0;
    set_profile([&](double y) { return scale * reichardt(y); });
    std::uint64_t state = seed * 6364136223846793005ull + 1442695040888963407ull;
    auto rnd = [&]() {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0) - 0.5;
    };
    // A slab draws the numbers of its own planes: skip those of the planes before it (two per
    // cell of a plane), so every rank count gives the serial field.
    for (std::int64_t n = 0, skip = 2 * static_cast<std::int64_t>(slab_.k_begin) * m_.nx * m_.ny; n < skip; ++n) rnd();
    const double A = amplitude * ub, twopi = 2.0 * std::numbers::pi;
    const double nz_streak = std::max(1.0, std::round(m_.lz * u_tau / (150.0 * nu)));  // lambda_z+ ~ 150
    const double nx_wave = std::max(1.0, std::round(m_.lx * u_tau / (600.0 * nu)));   // lambda_x+ ~ 600
    const double b1 = twopi * nz_streak / m_.lz, b2 = twopi * std::max(1.0, std::round(nz_streak / 4.0)) / m_.lz;
    const double a1 = twopi * nx_wave / m_.lx, a2 = twopi / m_.lx;
    // stream function of the vortices, psi(x, y, z), m^2/s; g(y) = (1 - eta^2)^2 keeps v = w = 0 at walls
    auto psi = [&](double x, double y, double z) {
      const double eta = y / h - 1.0, g = (1.0 - eta * eta) * (1.0 - eta * eta);
      const double near = std::exp(-std::min(y, m_.ly - y) * u_tau / (40.0 * nu));  // near-wall pairs
      return A * g * (near * std::sin(b1 * z + 0.6 * std::sin(a1 * x)) / b1 + 0.5 * std::sin(b2 * z + 0.4 * std::sin(a2 * x)) / b2);
    };
    for (int k = 0; k < m_.nz; ++k)
      for (int j = 0; j <= m_.ny; ++j)
        for (int i = 0; i < m_.nx; ++i) {
          const int kg = k + slab_.k_begin;  // the global plane
          const double xc = (i + 0.5) * m_.dx, zc = (kg + 0.5) * m_.dz, zk = kg * m_.dz;
          if (j > 0 && j < m_.ny) {
            const double yf = grid_.yf(j);
            v_(i, j, k) = (psi(xc, yf, zk + m_.dz) - psi(xc, yf, zk)) * m_.idz;
          }
          if (j < m_.ny) {
            const double y = m_.yc_of(j), eta = y / h - 1.0, damp = 1.0 - eta * eta;
            w_(i, j, k) = -(psi(xc, grid_.yf(j + 1), zk) - psi(xc, grid_.yf(j), zk)) * m_.idy[j + 1];
            const double xu = i * m_.dx;
            u_(i, j, k) += A * damp * (std::cos(b1 * zc) * std::sin(a1 * xu) + 0.5 * std::sin(b2 * zc) * std::cos(a2 * xu) +
                                       0.2 * rnd());
            w_(i, j, k) += 0.1 * A * damp * rnd();
          }
        }
    project();
  }

  /// Sets u = profile(y), v = w = 0.
  template <class F>
  void set_profile(F&& profile) {
    u_.fill(0.0);
    v_.fill(0.0);
    w_.fill(0.0);
    for (int k = 0; k < m_.nz; ++k)
      for (int j = 0; j < m_.ny; ++j)
        for (int i = 0; i < m_.nx; ++i) u_(i, j, k) = profile(m_.yc_of(j));
    refresh();
  }

  /// Adds one sample of the current field to the running statistics.
  void sample_statistics() {
    if (!ready_) refresh();
    if constexpr (distributed) stats_.sample(m_, u_, v_, w_, comm_, slab_.nz_total);
    else stats_.sample(m_, u_, v_, w_);
  }
  const Statistics& statistics() const { return stats_; }  ///< the running averages
  Statistics& statistics() { return stats_; }              ///< the running averages (reset, restore)
  /// Averaged profiles in SI units (lower half), with tau_w, u_tau, Re_tau.
  Statistics::Profile profile() const { return stats_.profile(m_, props_.viscosity); }

  /// Instantaneous plane-averaged kinematic wall shear stress of both walls, m^2/s^2.
  double wall_shear_stress() const { return wall_stress(true, true); }
  /// The same for one wall (a bed below a smooth lid: the two differ), m^2/s^2, positive for
  /// flow in +x at that wall.
  double wall_shear_stress(ChannelWall wall) const {
    return wall_stress(wall == ChannelWall::bottom, wall == ChannelWall::top);
  }

  /// Wall time per phase (rhs, update, pressure, sgs).
  const PhaseTimers& timers() const { return timers_; }
  PhaseTimers& timers() { return timers_; }  ///< wall time per phase (writable: reset)

  /// Writes the fluid state under `prefix` (Writer: io::CheckpointWriter, or any type with
  /// its put overloads); a run restored with load continues bit-identically for the same
  /// thread count. io::save_checkpoint(path, flow) writes it to a file of its own.
  template <class Writer>
  void save(Writer& wr, const std::string& prefix = "fluid/") const {
    wr.put(prefix + "kind", std::string("lesdem::fluid::ChannelFlow"));
    wr.put(prefix + "nx", std::int64_t{m_.nx});
    wr.put(prefix + "ny", std::int64_t{m_.ny});
    wr.put(prefix + "nz", std::int64_t{m_.nz});
    if constexpr (distributed) {  // a slab's checkpoint: which planes of how many, at how many ranks
      wr.put(prefix + "slab/nz_total", std::int64_t{slab_.nz_total});
      wr.put(prefix + "slab/k_begin", std::int64_t{slab_.k_begin});
      wr.put(prefix + "slab/ranks", std::int64_t{comm_.size()});
    }
    wr.put(prefix + "lx", m_.lx);
    wr.put(prefix + "ly", m_.ly);
    wr.put(prefix + "lz", m_.lz);
    wr.put(prefix + "yf", grid_.y_faces());
    wr.put(prefix + "time", time_);
    wr.put(prefix + "steps", std::int64_t{steps_});
    wr.put(prefix + "f_drive", f_drive_);
    wr.put(prefix + "target_ub", target_ub_);
    wr.put(prefix + "target_set", std::int64_t{target_set_ ? 1 : 0});
    wr.put(prefix + "u", u_.span());
    wr.put(prefix + "v", v_.span());
    wr.put(prefix + "w", w_.span());
    wr.put(prefix + "p", p_.span());
    wr.put(prefix + "stats/sums", stats_.sums());
    wr.put(prefix + "stats/samples", std::int64_t{stats_.samples()});
    if constexpr (volume_averaged) va_.save(wr, prefix + "va/");
    // the averaged projection starts its iterations from the last increment: a restart needs it
    if constexpr (volume_averaged && implicit_y) wr.put(prefix + "phi", phi_.span());
  }

  /// Restores a state written by save (Reader: io::CheckpointReader). Throws lesdem::Error
  /// for a missing record or one written for another grid; the state is untouched then. A
  /// volume-averaged flow restored from a single-phase state starts at eps = 1.
  template <class Reader>
  void load(const Reader& rd, const std::string& prefix = "fluid/") {
    std::string where;
    if constexpr (requires { rd.path(); }) where = " in " + std::string(rd.path());
    rd.expect_string(prefix + "kind", "lesdem::fluid::ChannelFlow");
    auto need = [&](const char* name, std::int64_t want) {
      const auto got = rd.get_int64(prefix + name);
      if (got != want)
        throw Error("checkpoint " + prefix + name + where, std::to_string(got), std::to_string(want) + " (this flow's grid)");
    };
    need("nx", m_.nx);
    need("ny", m_.ny);
    need("nz", m_.nz);
    if constexpr (distributed) {
      need("slab/ranks", comm_.size());
      need("slab/nz_total", slab_.nz_total);
      need("slab/k_begin", slab_.k_begin);
    }
    const auto yf = rd.template get_vector<double>(prefix + "yf");
    if (yf != grid_.y_faces() || rd.get_double(prefix + "lx") != m_.lx || rd.get_double(prefix + "lz") != m_.lz)
      throw Error("checkpoint grid" + where, "different coordinates", "the grid of this flow");
    Field u = u_, v = v_, w = w_, p = p_;
    rd.read_into(prefix + "u", u.span());
    rd.read_into(prefix + "v", v.span());
    rd.read_into(prefix + "w", w.span());
    rd.read_into(prefix + "p", p.span());
    Statistics st(m_.ny);
    rd.read_into(prefix + "stats/sums", std::span<double>(st.sums()));
    st.set_samples(rd.get_int64(prefix + "stats/samples"));
    const double time = rd.get_double(prefix + "time");
    const auto steps = rd.get_int64(prefix + "steps");
    const double f_drive = rd.get_double(prefix + "f_drive"), target_ub = rd.get_double(prefix + "target_ub");
    const bool target_set = rd.get_int64(prefix + "target_set") != 0;
    if constexpr (volume_averaged) {
      // a single-phase state (e.g. a spin-up written by the incompressible solver) starts at eps = 1
      detail::VolumeAveraging<Comm> va(m_, va_.options(), comm_, slab_);
      if (rd.contains(prefix + "va/eps")) va.load(m_, rd, prefix + "va/");
      Field phi(m_.nx, m_.ny, m_.nz, Staggering::centre);
      if constexpr (implicit_y)
        if (rd.contains(prefix + "phi")) rd.read_into(prefix + "phi", phi.span());
      va_ = std::move(va);
      phi_ = std::move(phi);
    }
    time_ = time, steps_ = steps, f_drive_ = f_drive, target_ub_ = target_ub, target_set_ = target_set;
    u_ = std::move(u), v_ = std::move(v), w_ = std::move(w), p_ = std::move(p);
    stats_ = std::move(st);
    refresh();
  }

  /// Recomputes nu_t at cell centres from the current velocity (ghosts must be valid).
  void compute_nu_t() requires has_nu_t {
    double u_tau = 0.0;
    if constexpr (Sgs::needs_u_tau) u_tau = std::sqrt(std::abs(wall_shear_stress()));
    const double* U = u_.data(); const double* V = v_.data(); const double* W = w_.data();
    double* N = nut_.data();
    const auto sj = u_.stride_j(), sk = u_.stride_k();
    const double hx = 0.5 * m_.idx, hz = 0.5 * m_.idz, nu = props_.viscosity;
    const Sgs model = sgs_;
    ops::for_rows("lesdem::fluid::sgs", m_, 0, m_.ny, [&](int j, int k) {
      const double iy = m_.idy[j + 1], i2y = 1.0 / (m_.yc[j + 2] - m_.yc[j]);
      sgs::SgsCell cell{std::cbrt(m_.dx * m_.dy[j + 1] * m_.dz), grid_.wall_distance(j), u_tau, nu};
      const std::ptrdiff_t c0 = u_.index(0, j, k);
      for (int i = 0; i < m_.nx; ++i) {
        const std::ptrdiff_t c = c0 + i;
        auto ub = [&](std::ptrdiff_t q) { return 0.5 * (U[q] + U[q + 1]); };
        auto vb = [&](std::ptrdiff_t q) { return 0.5 * (V[q] + V[q + sj]); };
        auto wb = [&](std::ptrdiff_t q) { return 0.5 * (W[q] + W[q + sk]); };
        sgs::VelocityGradient g{{{(U[c + 1] - U[c]) * m_.idx, (ub(c + sj) - ub(c - sj)) * i2y, (ub(c + sk) - ub(c - sk)) * hz},
                                 {(vb(c + 1) - vb(c - 1)) * hx, (V[c + sj] - V[c]) * iy, (vb(c + sk) - vb(c - sk)) * hz},
                                 {(wb(c + 1) - wb(c - 1)) * hx, (wb(c + sj) - wb(c - sj)) * i2y, (W[c + sk] - W[c]) * m_.idz}}};
        N[c] = model.nu_t(g, cell);
      }
    });
    // ghosts: periodic images; minus the interior at walls (edge averages vanish there)
    const int ny = m_.ny;
    detail::loop("lesdem::fluid::sgs_wall", m_.nz, work(), [&](std::ptrdiff_t kk) {
      const int k = static_cast<int>(kk);
      for (int i = 0; i < m_.nx; ++i) {
        nut_(i, -1, k) = -nut_(i, 0, k);
        nut_(i, ny, k) = -nut_(i, ny - 1, k);
      }
    });
    fluid::exchange_periodic(nut_, slab_, comm_);
  }

 private:
  double max_abs(const Field& d) const {
    return detail::reduce("lesdem::fluid::maxabs", m_.ny, work(), 0.0, [&](std::ptrdiff_t jj) {
      double a = 0.0;
      for (int k = 0; k < m_.nz; ++k)
        for (int i = 0; i < m_.nx; ++i) a = std::max(a, std::abs(d(i, static_cast<int>(jj), k)));
      return a;
    }, max2);
  }
  double kinetic_energy_of(const Field& a, const Field& b, const Field& c) const {
    const double dv = m_.dx * m_.dz;
    return 0.5 * dv * comm_.sum(detail::reduce("lesdem::fluid::ke", m_.ny, work(), 0.0, [&](std::ptrdiff_t jj) {
      const int j = static_cast<int>(jj);
      double s = 0.0, sv = 0.0;
      for (int k = 0; k < m_.nz; ++k)
        for (int i = 0; i < m_.nx; ++i) {
          s += a(i, j, k) * a(i, j, k) + c(i, j, k) * c(i, j, k);
          if (j > 0) sv += b(i, j, k) * b(i, j, k);
        }
      return s * m_.dy_of(j) + sv * m_.dyc_of(j);
    }));
  }

  // The metrics of this rank's planes: the whole grid's, with nz the slab's (dz and lz stay
  // the whole grid's, so every rank's stencils are the serial ones).
  static Metrics slab_metrics(const Grid& g, const ZSlab& s) {
    Metrics m(g);
    m.nz = s.nz;
    return m;
  }
  static poisson_type make_poisson(const Grid& g, const Comm& comm) {
    if constexpr (distributed) return poisson_type(g, comm);
    else return poisson_type(g);
  }
  // Wall ghosts, then the periodic images (over the slabs with MPI).
  void update_ghosts(Field& f) const { fluid::update_ghosts(f, slab_, comm_); }

  std::ptrdiff_t work() const { return static_cast<std::ptrdiff_t>(m_.nx) * m_.ny * m_.nz; }
  static double max2(double a, double b) { return a < b ? b : a; }
  // u += dt_g H + dt_z H_old (+ fx on u), v on j = 1..ny-1; then H_old = H.
  void predictor(double dtg, double dtz, double fx) {
    double* U = u_.data(); double* V = v_.data(); double* W = w_.data();
    const double* HU = hu_.data(); const double* HV = hv_.data(); const double* HW = hw_.data();
    double* OU = ou_.data(); double* OV = ov_.data(); double* OW = ow_.data();
    const bool first = dtz == 0.0;
    ops::for_rows("lesdem::fluid::predictor", m_, 0, m_.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = u_.index(0, j, k);
      if (first) {
        for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
          U[c] += dtg * HU[c] + fx;
          W[c] += dtg * HW[c];
          OU[c] = HU[c];
          OW[c] = HW[c];
        }
        if (j > 0)
          for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
            V[c] += dtg * HV[c];
            OV[c] = HV[c];
          }
      } else {
        for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
          U[c] += dtg * HU[c] + dtz * OU[c] + fx;
          W[c] += dtg * HW[c] + dtz * OW[c];
          OU[c] = HU[c];
          OW[c] = HW[c];
        }
        if (j > 0)
          for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
            V[c] += dtg * HV[c] + dtz * OV[c];
            OV[c] = HV[c];
          }
      }
    });
  }
  // H <- dt_g H + dt_z H_old (+ fx on u): the explicit increment; H_old <- H.
  void increment(double dtg, double dtz, double fx) {
    double* HU = hu_.data(); double* HV = hv_.data(); double* HW = hw_.data();
    double* OU = ou_.data(); double* OV = ov_.data(); double* OW = ow_.data();
    ops::for_rows("lesdem::fluid::increment", m_, 0, m_.ny, [&](int j, int k) {
      const std::ptrdiff_t c0 = u_.index(0, j, k);
      for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
        const double hu = HU[c], hw = HW[c];
        HU[c] = dtg * hu + dtz * OU[c] + fx;
        HW[c] = dtg * hw + dtz * OW[c];
        OU[c] = hu;
        OW[c] = hw;
      }
      if (j > 0)
        for (std::ptrdiff_t c = c0; c < c0 + m_.nx; ++c) {
          const double hv = HV[c];
          HV[c] = dtg * hv + dtz * OV[c];
          OV[c] = hv;
        }
    });
  }
  // Shifts u uniformly to the target bulk velocity; returns the shift, m/s.
  double shift_to_target_flow_rate() {
    const double du = target_ub_ - bulk_velocity();
    add_uniform_u(du);
    return du;
  }
  void add_uniform_u(double du) {
    ops::for_rows("lesdem::fluid::flow_rate", m_, 0, m_.ny, [&](int j, int k) {
      double* U = &u_(0, j, k);
      for (int i = 0; i < m_.nx; ++i) U[i] += du;
    });
  }

  // nu du/dy at the chosen walls, plane-averaged (the grid is symmetric: both first cells at yc(0)).
  double wall_stress(bool bottom, bool top) const {
    const double s = detail::reduce("lesdem::fluid::tau_w", m_.nz, work(), 0.0, [&](std::ptrdiff_t kk) {
      const int k = static_cast<int>(kk);
      double a = 0.0;
      if (bottom && top)
        for (int i = 0; i < m_.nx; ++i) a += u_(i, 0, k) + u_(i, m_.ny - 1, k);
      else
        for (int i = 0; i < m_.nx; ++i) a += u_(i, bottom ? 0 : m_.ny - 1, k);
      return a;
    });
    return props_.viscosity * comm_.sum(s) / ((bottom && top ? 2.0 : 1.0) * m_.nx * slab_.nz_total) / grid_.yc(0);
  }

  Grid grid_;
  FluidProperties props_;
  [[no_unique_address]] Sgs sgs_;
  Forcing forcing_;
  [[no_unique_address]] Comm comm_;
  ZSlab slab_;
  Metrics m_;
  poisson_type poisson_;
  Field u_, v_, w_, p_;
  Field hu_, hv_, hw_, ou_, ov_, ow_;
  [[no_unique_address]] nu_t_storage nut_{};
  [[no_unique_address]] averaging_storage va_{};
  Statistics stats_;
  std::vector<double> scratch_;
  Field phi_{m_.nx, m_.ny, m_.nz, Staggering::centre};  // pressure increment (Crank-Nicolson)
  PhaseTimers timers_;
  std::size_t t_rhs_ = timers_.id("rhs"), t_update_ = timers_.id("update"), t_pressure_ = timers_.id("pressure"),
              t_sgs_ = timers_.id("sgs");
  double time_ = 0.0, f_drive_ = 0.0, target_ub_ = 0.0;
  long long steps_ = 0;
  bool target_set_ = false, ready_ = false;
  mutable double last_dt_adv_ = 0.0, last_dt_vis_ = 0.0;
};

}  // namespace lesdem::fluid
