// SPDX-License-Identifier: MIT
// The scene advisor: the dimensionless groups of a grain-laden flow configuration and
// plain-language advice on which effects matter and which numerical choices are unsafe.
// Definitions follow PHYSICS.md and the reference paper (Alvarez & Franklin 2020).
// advise(scene, u*) reads the flags from the scene's type (which forces, which spreading)
// and the sizes from its state (grains, fluid, grid, steps), so no caller copies them.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/core/constants.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/coupling/drag/schiller_naumann.hpp"
#include "lesdem/coupling/drag/terminal_velocity.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/force/saffman_mei_lift.hpp"
#include "lesdem/dem/field.hpp"

namespace lesdem {

/// What the advisor needs to know about a scene (SI units). Zero means "not given".
struct SceneDescription {
  double grain_diameter = 5e-4;       ///< d, m
  double grain_density = 2500.0;      ///< rho_p, kg/m^3
  double fluid_density = 1000.0;      ///< rho_f, kg/m^3
  double viscosity = 1e-6;            ///< nu, m^2/s
  double gravity = constants::standard_gravity;  ///< |g|, m/s^2
  double friction_velocity = 0.0;     ///< u*, m/s (0: no flow)
  double min_cell_size = 0.0;         ///< smallest cell dimension near the bed, m
  double max_cell_size = 0.0;         ///< largest cell dimension, m
  double fluid_dt = 0.0;              ///< fluid time step, s
  double dem_dt = 0.0;                ///< DEM time step, s
  bool grid_bound_void_fraction = false;  ///< true for Centre / Divided spreading
  bool has_added_mass = false;       ///< set when the scene's forces include AddedMass
  bool has_lift = false;             ///< set when the scene's forces include SaffmanMeiLift
  /// false when the scene couples grains to the fluid without PressureGradient (describe_scene
  /// reads it from the type); true by default, so a hand-written description is not warned.
  bool has_pressure_gradient = true;
};

/// The groups and the advice.
struct SceneAdvice {
  double density_ratio = 0;       ///< s = rho_p / rho_f
  double galileo = 0;             ///< Ga = sqrt((s-1) g d^3) / nu
  double shields = 0;             ///< theta = u*^2 / ((s-1) g d)
  double impact_number = 0;       ///< Im = Ga sqrt(s + 1/2)
  double drag_length = 0;         ///< L_drag = s d, m
  double response_time = 0;       ///< tau_p = rho_p d^2 / (18 mu), s (Stokes)
  double settling_velocity = 0;   ///< terminal speed under Schiller-Naumann, m/s
  double settling_reynolds = 0;   ///< w_s d / nu
  double stokes_number = 0;       ///< tau_p / (nu / u*^2): response time in viscous wall units
  double diameter_over_min_cell = 0;  ///< d / smallest cell
  double response_time_over_dt = 0;   ///< tau_p / fluid dt (< 1: stiff drag)
  std::vector<std::string> notes;     ///< which effects matter
  std::vector<std::string> warnings;  ///< unsafe choices

  /// The groups, notes and warnings as printable text.
  std::string str() const {
    std::ostringstream os;
    os.precision(3);
    os << "scene advisor: s = " << density_ratio << ", Ga = " << galileo << ", Im = " << impact_number
       << ", theta = " << shields << ", L_drag = " << drag_length << " m, tau_p = " << response_time
       << " s, w_s = " << settling_velocity << " m/s (Re = " << settling_reynolds << ")";
    if (stokes_number > 0) os << ", St+ = " << stokes_number;
    if (diameter_over_min_cell > 0) os << ", d/Delta_min = " << diameter_over_min_cell;
    os << '\n';
    for (const auto& n : notes) os << "  note: " << n << '\n';
    for (const auto& w : warnings) os << "  WARNING: " << w << '\n';
    return os.str();
  }
};

/// Computes the groups of a scene and advises. Throws lesdem::Error on invalid input.
inline SceneAdvice advise(const SceneDescription& sc) {
  require_positive("grain_diameter", sc.grain_diameter);
  require_positive("grain_density", sc.grain_density);
  require_positive("fluid_density", sc.fluid_density);
  require_positive("viscosity", sc.viscosity);
  require_non_negative("gravity", sc.gravity);
  require_non_negative("friction_velocity", sc.friction_velocity);
  require_non_negative("min_cell_size", sc.min_cell_size);  // 0 = not known
  require_non_negative("max_cell_size", sc.max_cell_size);
  require_non_negative("fluid_dt", sc.fluid_dt);
  require_non_negative("dem_dt", sc.dem_dt);
  SceneAdvice a;
  const double d = sc.grain_diameter, s = sc.grain_density / sc.fluid_density;
  const double rg = (s - 1.0) * sc.gravity;  // reduced gravity
  a.density_ratio = s;
  a.galileo = std::sqrt(std::abs(rg) * d * d * d) / sc.viscosity;
  a.impact_number = a.galileo * std::sqrt(s + 0.5);
  a.shields = rg > 0 ? sc.friction_velocity * sc.friction_velocity / (rg * d) : 0.0;
  a.drag_length = s * d;
  a.response_time = sc.grain_density * d * d / (18.0 * sc.fluid_density * sc.viscosity);
  if (s > 1.0 && sc.gravity > 0) {
    a.settling_velocity = coupling::drag::terminal_velocity(coupling::drag::SchillerNaumann{}, d, sc.grain_density,
                                                            sc.fluid_density, sc.viscosity, sc.gravity);
    a.settling_reynolds = a.settling_velocity * d / sc.viscosity;
  }
  if (sc.friction_velocity > 0)
    a.stokes_number = a.response_time * sc.friction_velocity * sc.friction_velocity / sc.viscosity;
  if (sc.min_cell_size > 0) a.diameter_over_min_cell = d / sc.min_cell_size;
  if (sc.fluid_dt > 0) a.response_time_over_dt = a.response_time / sc.fluid_dt;

  // Which effects matter.
  if (s < 10.0) {
    a.notes.push_back("s = rho_p/rho_f < 10: pressure-gradient (buoyancy) and added-mass forces are not negligible");
    if (!sc.has_added_mass) a.warnings.push_back("the scene has no AddedMass force although s < 10");
  } else {
    a.notes.push_back("s >= 10: drag and gravity dominate; added mass and pressure gradient are small corrections");
  }
  if (!sc.has_pressure_gradient) {
    std::ostringstream w;
    w.precision(3);
    w << "the scene has no coupling::force::PressureGradient: its grains feel their full weight in the fluid, "
         "without buoyancy";
    if (s > 1.0) w << " (the submerged weight overstated " << s / (s - 1.0) << "x at s = " << s << ")";
    w << "; add force::PressureGradient to the scene's Forces";
    a.warnings.push_back(w.str());
  }
  if (a.shields > 0) {
    if (a.shields < 0.03) a.notes.push_back("theta below ~0.03: little or no bedload expected (below threshold)");
    else a.notes.push_back("theta above threshold (~0.03): bedload transport expected");
    if (a.settling_velocity > 0 && sc.friction_velocity / a.settling_velocity > 1.0)
      a.notes.push_back("u*/w_s > 1: suspension expected, resolve the outer flow");
  }
  if (a.settling_reynolds > 1.0 && sc.has_lift)
    a.notes.push_back("lift: Saffman-Mei lift is valid for moderate particle Reynolds numbers");
  if (a.diameter_over_min_cell > 1.0 && sc.grid_bound_void_fraction)
    a.warnings.push_back("grains larger than the smallest cells with a grid-bound void fraction (Centre/Divided): "
                         "void fraction collapses in thin wall cells; use voidfraction::Kernel");
  if (sc.fluid_dt > 0 && a.response_time_over_dt < 1.0)
    a.notes.push_back("drag response time shorter than the fluid step: implicit drag is required (it is the default)");
  if (sc.fluid_dt > 0 && sc.dem_dt > 0 && sc.dem_dt > sc.fluid_dt)
    a.warnings.push_back("DEM step larger than the fluid step: sub-cycling ratio < 1");
  return a;
}

/// The description of a built scene (a CoupledStepper with grains): grain diameter and
/// density are the means over its grains, |g| the grains' gravity, the fluid's density and
/// viscosity and the smallest and largest cell dimensions from its fluid and grid, the steps
/// from its configuration (fluid_dt only when fixed), and the flags from its type: AddedMass
/// or SaffmanMeiLift in its forces, a grid-bound void fraction (Centre, Divided). The
/// friction velocity (m/s, >= 0) is the flow's, which the state does not know before it runs.
/// Throws lesdem::Error for a scene without grains or with none added yet.
template <class Sim>
SceneDescription describe_scene(const Sim& sim, double friction_velocity) {
  static_assert(Sim::has_grains, "lesdem::describe_scene / advise(scene): the advisor describes grains in a flow; "
                                 "this scene has no grains");
  SceneDescription sc;
  const auto& gr = sim.grains();
  const auto& pa = gr.particles();
  // The grains this rank owns (its ghosts follow them), summed over the ranks of a split scene.
  const std::size_t owned = gr.size();
  double d_sum = 0.0, rho_sum = 0.0;
  for (std::size_t i = 0; i < owned; ++i) {
    const double r = pa.template get<dem::field::Radius>(i);
    d_sum += 2.0 * r;
    rho_sum += pa.template get<dem::field::Mass>(i) / (4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  const auto count = gr.comm().sum(static_cast<std::int64_t>(owned));
  if (count == 0) throw Error("advise(scene): grains in the scene", "0", "at least 1 (add the grains first)");
  d_sum = gr.comm().sum(d_sum), rho_sum = gr.comm().sum(rho_sum);
  const double n = static_cast<double>(count);
  sc.grain_diameter = d_sum / n;
  sc.grain_density = rho_sum / n;
  sc.gravity = gr.gravity().norm();
  sc.friction_velocity = friction_velocity;
  sc.dem_dt = sim.config().dem_dt;
  if constexpr (Sim::has_fluid) {
    const auto& f = sim.fluid();
    sc.fluid_density = f.properties().density;
    sc.viscosity = f.properties().viscosity;
    const auto& g = f.grid();
    double lo = std::min(g.dx(), g.dz()), hi = std::max(g.dx(), g.dz());
    for (int j = 0; j < g.ny(); ++j) lo = std::min(lo, g.dy(j)), hi = std::max(hi, g.dy(j));
    sc.min_cell_size = lo, sc.max_cell_size = hi;
    sc.fluid_dt = sim.config().fluid_dt;
  }
  if constexpr (Sim::has_coupling) {
    using C = typename Sim::coupling_type;
    sc.grid_bound_void_fraction = C::void_fraction_type::grid_bound;
    sc.has_added_mass = C::forces_type::template has<coupling::force::AddedMass>;
    sc.has_lift = C::forces_type::template has<coupling::force::SaffmanMeiLift>;
    sc.has_pressure_gradient = C::forces_type::template has<coupling::force::PressureGradient>;
  }
  return sc;
}

/// The advice for a built scene: advise(describe_scene(sim, friction_velocity)).
template <class Sim>
  requires requires(const Sim& s) { s.grains(); s.config(); }
SceneAdvice advise(const Sim& sim, double friction_velocity) {
  return advise(describe_scene(sim, friction_velocity));
}

}  // namespace lesdem
