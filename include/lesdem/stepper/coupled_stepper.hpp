// SPDX-License-Identifier: MIT
// CoupledStepper<Fluid, Grains, Coupling>: the library's central type. One step() is one
// coupling interval: the fluid step dt_f = n dt_dem, during which the DEM sub-cycles n
// times with the fluid forces of the interval, then (TwoWay) the fluid advances with the
// grains' reaction. NoFluid / NoGrains / NoCoupling leave their part out entirely: no
// storage (empty members), no loop, no branch — a pure LES or a pure DEM through the
// stepper is the bare solver.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/core/type_name.hpp"
#include "lesdem/coupling/coupler.hpp"
#include "lesdem/coupling/coupling.hpp"
#include "lesdem/coupling/slab_coupler.hpp"
#include "lesdem/parallel/serial.hpp"

namespace lesdem {

/// Null scene parts (empty types).
struct NoFluid {};
struct NoGrains {};
struct NoCoupling {};

/// Time-step settings of a coupled run.
struct StepperConfig {
  double dem_dt = 5e-6;    ///< DEM step, s (> 0); also the step of a pure DEM
  double fluid_dt = 0.0;   ///< fixed fluid step, s; 0 = adaptive from cfl
  double cfl = 0.5;        ///< CFL number of the adaptive fluid step, accepted (0, 1]: scales the advective limit only (fluid stable_dt(cfl)), never the viscous one
  double max_fluid_dt = 1.0;  ///< upper bound of the adaptive step, s
};

namespace detail {
struct EmptyPart {};
// A fluid on a communicator other than parallel::Serial runs in z slabs.
template <class Fluid>
constexpr bool runs_in_slabs() {
  if constexpr (requires { typename Fluid::comm_type; }) return !std::is_same_v<typename Fluid::comm_type, parallel::Serial>;
  else return false;
}
// Over slabs the grains take the fluid's communicator.
template <class Fluid, class Grains>
constexpr bool same_comm() {
  if constexpr (runs_in_slabs<Fluid>() && requires { typename Grains::comm_type; })
    return std::is_same_v<typename Fluid::comm_type, typename Grains::comm_type>;
  else
    return !runs_in_slabs<Fluid>() || std::is_same_v<Grains, NoGrains>;
}
template <class Coupling, class Fluid, class Grains>
struct engine_of {
  using type = std::conditional_t<runs_in_slabs<Fluid>(), coupling::SlabCoupler<Coupling, Fluid, Grains>, coupling::Coupler<Coupling, Fluid, Grains>>;
};
template <class Fluid, class Grains>
struct engine_of<NoCoupling, Fluid, Grains> {
  using type = EmptyPart;
};
template <class C>
constexpr bool is_coupling() {
  if constexpr (requires { typename C::category; }) return std::is_same_v<typename C::category, coupling::coupling_tag>;
  else return false;
}
/// A part given either as a value or as a callable that makes it. Solvers that own FFT
/// plans or large buffers need not be movable: their maker's prvalue is constructed in place.
template <class Part, class Arg>
Part make_part(Arg&& a) {
  if constexpr (std::is_invocable_r_v<Part, Arg>) return std::forward<Arg>(a)();
  else return Part(std::forward<Arg>(a));
}
}  // namespace detail

namespace detail {
// Rebinding one policy slot of a composed part (OpenLB's exchange_*): the grains' contact
// law, the fluid's SGS model, its equations. A slot is named by its position in the part's
// template arguments, whatever their number, so a part that gains a trailing parameter (a
// communicator policy) keeps its rebinds. Unmatched parts (NoFluid, NoGrains) have nothing to
// rebind.
template <std::size_t Slot, class Part, class New>
struct replace_argument;
template <std::size_t Slot, template <class...> class P, class... A, class New>
struct replace_argument<Slot, P<A...>, New> {
  static_assert(Slot < sizeof...(A), "lesdem: rebinding a policy slot the part does not have");
  template <std::size_t... I>
  static auto rebound(std::index_sequence<I...>) -> P<std::conditional_t<I == Slot, New, std::tuple_element_t<I, std::tuple<A...>>>...>;
  using type = decltype(rebound(std::index_sequence_for<A...>{}));
};
inline constexpr std::size_t contact_slot = 0;    ///< dem::System<Contact, Rolling, Rotation, ...>
inline constexpr std::size_t sgs_slot = 1;        ///< fluid::ChannelFlow<Grid, Sgs, Forcing, Time, Poisson, Equations, ...>
inline constexpr std::size_t equations_slot = 5;  ///< the same ChannelFlow
inline constexpr std::size_t grains_comm_slot = 3;  ///< dem::System<Contact, Rolling, Rotation, Comm>
inline constexpr std::size_t fluid_comm_slot = 6;   ///< fluid::ChannelFlow<..., Equations, Comm>
// A slot of a composed part rebound; a part without arguments (NoFluid, NoGrains) kept.
template <std::size_t Slot, class Part, class New>
struct rebind_if_composed {
  using type = Part;
};
template <std::size_t Slot, template <class...> class P, class... A, class New>
struct rebind_if_composed<Slot, P<A...>, New> : replace_argument<Slot, P<A...>, New> {};
template <class Grains, class Contact>
using rebind_contact = replace_argument<contact_slot, Grains, Contact>;
template <class Fluid, class Sgs>
using rebind_sgs = replace_argument<sgs_slot, Fluid, Sgs>;
template <class Fluid, class Equations>
using rebind_equations = replace_argument<equations_slot, Fluid, Equations>;
// Looked up through a trait so that a scene without a coupling still instantiates.
template <class Coupling, class Force>
struct add_force {
  using type = typename Coupling::template with_force<Force>;
};
}  // namespace detail

/// \tparam Fluid    a fluid solver (fluid::ChannelFlow<...>) or NoFluid
/// \tparam Grains   a DEM system (dem::System<...>) or NoGrains
/// \tparam Coupling coupling::OneWay<...>, coupling::TwoWay<...> or NoCoupling
template <class Fluid, class Grains, class Coupling = NoCoupling>
class CoupledStepper {
 public:
  static constexpr bool has_fluid = !std::is_same_v<Fluid, NoFluid>;           ///< Fluid is not NoFluid
  static constexpr bool has_grains = !std::is_same_v<Grains, NoGrains>;        ///< Grains is not NoGrains
  static constexpr bool has_coupling = !std::is_same_v<Coupling, NoCoupling>;  ///< Coupling is not NoCoupling
  static_assert(has_fluid || has_grains, "lesdem::CoupledStepper: a scene needs a fluid, grains, or both");
  static_assert(!has_coupling || (has_fluid && has_grains),
                "lesdem::CoupledStepper<Fluid, Grains, Coupling>: a coupling needs both a fluid and grains "
                "(use NoCoupling for a pure LES or a pure DEM)");
  static_assert(!has_coupling || detail::is_coupling<Coupling>(),
                "lesdem::CoupledStepper<Fluid, Grains, Coupling>: Coupling must be coupling::OneWay<...>, "
                "coupling::TwoWay<...> or NoCoupling");

  using fluid_type = Fluid;        ///< the fluid part
  using grains_type = Grains;      ///< the grain part
  using coupling_type = Coupling;  ///< the coupling policy
  /// coupling::Coupler<Coupling, Fluid, Grains> (coupling::SlabCoupler for a fluid over MPI
  /// z slabs), or an empty placeholder with NoCoupling.
  using engine_type = typename detail::engine_of<Coupling, Fluid, Grains>::type;
  /// True when the fluid (and so the grains and the coupling) run in z slabs over MPI ranks.
  static constexpr bool in_slabs = has_fluid && detail::runs_in_slabs<Fluid>();
  static_assert(detail::same_comm<Fluid, Grains>(),
                "lesdem::CoupledStepper<Fluid, Grains, ...>: over MPI the fluid and the grains take the same Comm "
                "(dem::System<..., Comm> and fluid::ChannelFlow<..., Comm>)");

  /// The same scene with one policy changed: `Barchan::with_contact<LinearSpringDashpot>`,
  /// `Barchan::with_sgs<fluid::sgs::Smagorinsky>`, `Barchan::with_coupling<OneWay<...>>`.
  template <class Contact>
  using with_contact = CoupledStepper<Fluid, typename detail::rebind_contact<Grains, Contact>::type, Coupling>;
  /// The same scene with another subgrid model.
  template <class Sgs>
  using with_sgs = CoupledStepper<typename detail::rebind_sgs<Fluid, Sgs>::type, Grains, Coupling>;
  /// The same scene with other fluid equations (`with_equations<fluid::equations::VolumeAveraged>`).
  template <class Equations>
  using with_equations = CoupledStepper<typename detail::rebind_equations<Fluid, Equations>::type, Grains, Coupling>;
  /// The same scene with another coupling policy.
  template <class NewCoupling>
  using with_coupling = CoupledStepper<Fluid, Grains, NewCoupling>;
  /// The same scene on another communicator: `with_comm<parallel::Mpi>` splits the fluid, the
  /// grains and the coupling over MPI z slabs (the fluid's and the grains' Comm rebound together).
  template <class Comm>
  using with_comm = CoupledStepper<typename detail::rebind_if_composed<detail::fluid_comm_slot, Fluid, Comm>::type,
                                   typename detail::rebind_if_composed<detail::grains_comm_slot, Grains, Comm>::type, Coupling>;
  /// The same scene with one more fluid force (`with_force<coupling::force::SaffmanMeiLift>`);
  /// a force already listed is a compile error.
  template <class Force>
  using with_force = CoupledStepper<Fluid, Grains, typename detail::add_force<Coupling, Force>::type>;

  /// \param fluid, grains each a value, or a callable returning one (for parts that
  ///        cannot be moved, e.g. a fluid owning FFT plans: `[&] { return Fluid(...); }`)
  /// \param coupling the coupling policy and its parameters (validated by the Coupler)
  /// \param cfg time steps; throws lesdem::Error outside the ranges of StepperConfig, or
  ///        when a fixed fluid_dt is below dem_dt
  template <class FluidArg, class GrainsArg>
  CoupledStepper(FluidArg&& fluid, GrainsArg&& grains, Coupling coupling = {}, StepperConfig cfg = {})
      : fluid_(detail::make_part<Fluid>(std::forward<FluidArg>(fluid))),
        grains_(detail::make_part<Grains>(std::forward<GrainsArg>(grains))), cfg_(cfg),
        engine_(make_engine(coupling)) {
    if constexpr (has_grains) require_positive("stepper.dem_dt", cfg_.dem_dt);
    require_non_negative("stepper.fluid_dt", cfg_.fluid_dt);
    require_in_range("stepper.cfl", cfg_.cfl, 0.0, 1.0, {false, true});
    require_positive("stepper.max_fluid_dt", cfg_.max_fluid_dt);
    if constexpr (has_fluid && has_grains)
      if (cfg_.fluid_dt > 0 && cfg_.fluid_dt < cfg_.dem_dt * (1 - 1e-12))
        throw Error("stepper.fluid_dt / dem_dt (sub-cycling ratio)", lesdem::detail::to_text(cfg_.fluid_dt / cfg_.dem_dt), ">= 1");
    if constexpr (has_fluid && has_grains)
      if (cfg_.fluid_dt > 0) require_substeps(cfg_.fluid_dt);
    // Over slabs a grain changes rank only between intervals (the coupler's per-grain state).
    if constexpr (in_slabs && has_coupling) grains_.defer_migration(true);
  }
  CoupledStepper(const CoupledStepper&) = delete;  // the engine refers to its parts
  CoupledStepper& operator=(const CoupledStepper&) = delete;

  Fluid& fluid() requires has_fluid { return fluid_; }                ///< the fluid solver
  const Fluid& fluid() const requires has_fluid { return fluid_; }    ///< the fluid solver
  Grains& grains() requires has_grains { return grains_; }            ///< the DEM system
  const Grains& grains() const requires has_grains { return grains_; }  ///< the DEM system
  engine_type& coupling() requires has_coupling { return engine_; }   ///< the Coupler
  const StepperConfig& config() const { return cfg_; }                ///< the time-step settings
  PhaseTimers& timers() { return timers_; }                           ///< wall time per phase

  /// Simulated time, s (the fluid's when there is one, else the grains').
  double time() const {
    if constexpr (has_fluid) return fluid_.time();
    else return grains_.time();
  }
  long long steps() const { return steps_; }  ///< step() calls so far
  /// DEM steps per fluid step in the last interval.
  int substeps() const { return substeps_; }
  /// The last interval's length, s.
  double last_dt() const { return last_dt_; }

  /// The fluid step the next step() will take (a multiple of dem_dt when grains exist).
  double next_dt() const {
    if constexpr (!has_fluid) {
      return cfg_.dem_dt;
    } else {
      double dt = cfg_.fluid_dt > 0 ? cfg_.fluid_dt : std::min(fluid_.stable_dt(cfg_.cfl), cfg_.max_fluid_dt);
      if constexpr (has_grains) {
        require_substeps(dt);  // before the count is cast to int
        dt = std::max(1, static_cast<int>(std::floor(dt / cfg_.dem_dt * (1 + 1e-12)))) * cfg_.dem_dt;
      }
      return dt;
    }
  }

  /// One coupling interval (pure DEM: one DEM step; pure LES: one fluid step).
  void step() {
    const double dt = next_dt();
    if constexpr (!has_fluid) {
      grains_.step(dt);
      substeps_ = 1;
    } else if constexpr (!has_grains) {
      fluid_.step(dt);
    } else {
      const int n = static_cast<int>(std::lround(dt / cfg_.dem_dt));
      substeps_ = n;
      if constexpr (has_coupling) {
        {
          auto s = timers_.scope("coupling");
          if constexpr (in_slabs) grains_.migrate_now();
          engine_.begin(fluid_, grains_, dt, cfg_.dem_dt);
          // volume-averaged fluid: it displaces the grains' volume during this step
          if constexpr (coupling::volume_averaged_fluid<Fluid>)
            fluid_.set_void_fraction(engine_.void_fraction().eps, engine_.void_fraction_interval());
        }
        {
          auto s = timers_.scope("dem");
          auto ext = engine_.external();
          for (int k = 0; k < n; ++k) {
            grains_.step(cfg_.dem_dt, ext);
            engine_.after_substep(grains_);
          }
        }
        {
          auto s = timers_.scope("coupling");
          engine_.end(fluid_, grains_);
        }
        auto s = timers_.scope("fluid");
        if constexpr (Coupling::two_way && Coupling::forces_type::any_returns) {
          fluid_.step(dt, engine_.source());
        } else {
          fluid_.step(dt);
        }
      } else {
        for (int k = 0; k < n; ++k) grains_.step(cfg_.dem_dt);
        fluid_.step(dt);
      }
    }
    last_dt_ = dt;
    ++steps_;
  }

  /// Saves the whole scene: its type name, its clock (steps, last interval) and every part
  /// (fluid under "fluid/", grains under "dem.", the coupler under "coupling."), so that a
  /// scene of the same type and configuration restored with load() continues
  /// bit-identically for the same thread count. Writer: io::CheckpointWriter (or any type
  /// with its put overloads); io::save_checkpoint(path, sim) writes a file.
  template <class Writer>
  void save(Writer& w) const {
    w.put("scene/type", type_name<CoupledStepper>());
    w.put("scene/clock", std::vector<std::int64_t>{steps_, substeps_});
    w.put("scene/last_dt", last_dt_);
    if constexpr (has_fluid) fluid_.save(w, "fluid/");
    if constexpr (has_grains) grains_.save(w, "dem.");
    if constexpr (has_coupling) engine_.save(w, "coupling.");
  }
  /// Restores a scene written by save(). A state of another scene type (another policy in
  /// any slot) is refused with a lesdem::Error naming both types before anything is read;
  /// a missing or damaged record throws too, and the scene must then be rebuilt.
  template <class Reader>
  void load(const Reader& r) {
    std::string where;
    if constexpr (requires { r.path(); }) where = " in " + std::string(r.path());
    const std::string want = type_name<CoupledStepper>();
    if (!r.contains("scene/type"))
      throw Error("checkpoint scene type" + where, "(missing: not a whole-scene checkpoint)", "a state written by CoupledStepper::save");
    const std::string got = r.get_string("scene/type");
    if (got != want)
      throw Error("checkpoint scene type" + where, got, want + " (the type of the scene restoring it)");
    const auto clock = r.template get_vector<std::int64_t>("scene/clock");
    if (clock.size() != 2) throw Error("checkpoint record scene/clock" + where, std::to_string(clock.size()) + " values", "2");
    const double last_dt = r.get_double("scene/last_dt");
    if constexpr (has_fluid) fluid_.load(r, "fluid/");
    if constexpr (has_grains) grains_.load(r, "dem.");
    if constexpr (has_coupling) engine_.load(r, "coupling.");
    steps_ = clock[0], substeps_ = static_cast<int>(clock[1]), last_dt_ = last_dt;
  }

  /// Steps until time() >= t_end (the last interval may overshoot by less than one step).
  void run_until(double t_end) {
    while (time() < t_end - 1e-12 * std::max(1.0, std::abs(t_end))) step();
  }

 private:
  /// The most DEM sub-steps per fluid step (their count is an int; more than this is a
  /// DEM step far too small for the fluid step, not a scene).
  static constexpr double max_substeps = 1e7;
  void require_substeps(double dt) const {
    if (!(dt / cfg_.dem_dt <= max_substeps))
      throw Error("stepper.fluid_dt / dem_dt (sub-cycling ratio)", lesdem::detail::to_text(dt / cfg_.dem_dt),
                  "<= 1e7 DEM sub-steps per fluid step");
  }
  engine_type make_engine(const Coupling& c) {
    if constexpr (has_coupling) return engine_type(c, fluid_, grains_);
    else return engine_type{};
  }

  // Not [[no_unique_address]]: guaranteed elision (parts built in place by their maker)
  // does not apply to potentially-overlapping members. An empty NoFluid costs one byte.
  Fluid fluid_;
  Grains grains_;
  StepperConfig cfg_;
  [[no_unique_address]] engine_type engine_;
  PhaseTimers timers_;
  long long steps_ = 0;
  int substeps_ = 0;
  double last_dt_ = 0.0;
};

}  // namespace lesdem
