// SPDX-License-Identifier: MIT
// A handful of named scenes (OpenLB's BGKdynamics aliases), not every combination: the
// reference paper's barchan scene and its pure-LES and pure-DEM halves. A user's own scene
// is a type alias like these. The barchan and bed-load examples both run PaperBarchan (and
// its rebinds, e.g. `PaperBarchan::with_force<coupling::force::SaffmanMeiLift>`).
#pragma once
#include "lesdem/coupling.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/fluid.hpp"
#include "lesdem/stepper/coupled_stepper.hpp"

namespace lesdem::presets {

/// The paper's grid: two-sided geometric grading in y, uniform periodic x and z.
using PaperGrid = grid::ChannelGrid<grid::GeometricStretching>;
/// The paper's LES: WALE, bulk velocity held (as the experiments do).
using PaperFluid = fluid::ChannelFlow<PaperGrid, fluid::sgs::Wale, fluid::forcing::ConstantFlowRate>;
/// The paper's grains: Hertz-Mindlin with tangential history and rotation, and a constant
/// rolling torque. The paper names no rolling resistance; without one its 40,000 spheres
/// poured as a column spread into a 3.9 mm mound instead of a cone (DESIGN.md section 5), and
/// the examples' mu_r = 0.05 keeps the pile's shape (examples/barchan/README.md).
using PaperGrains = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque>;
/// The paper's fluid forces (Alvarez & Franklin 2020, Sec. II).
using PaperForces = coupling::Forces<coupling::force::Drag<coupling::drag::Gidaspow>, coupling::force::PressureGradient,
                                     coupling::force::ViscousStress, coupling::force::AddedMass>;
/// Two-way, with the grid-independent kernel void fraction (wall cells ~10x thinner than grains).
using PaperCoupling = coupling::TwoWay<coupling::voidfraction::Kernel, PaperForces>;
/// The barchan scene of the paper.
using PaperBarchan = CoupledStepper<PaperFluid, PaperGrains, PaperCoupling>;
/// The same scene on a communicator: PaperBarchanOn<parallel::Mpi> runs it over MPI z slabs
/// (PaperBarchanOn<parallel::Serial> is PaperBarchan).
template <class Comm>
using PaperBarchanOn = PaperBarchan::with_comm<Comm>;
/// The same scene with the coupling choices CFDEMcoupling's defaults make (the paper's
/// tools): the divided void fraction (29 sample points) clamped at 0.1, the drag against
/// a fluid velocity held over each coupling interval, and the added mass's fluid-acceleration
/// part only. Its parameters are cfdem_coupling(); the paper's LIGGGHTS input has no rolling
/// resistance either (the examples set mu_r = 0 with this scene).
using CfdemCoupling = coupling::TwoWay<coupling::voidfraction::Divided, PaperForces>;
/// The barchan scene with CFDEMcoupling's coupling choices.
using PaperBarchanCfdem = CoupledStepper<PaperFluid, PaperGrains, CfdemCoupling>;
/// The parameters of CFDEMcoupling's defaults for CfdemCoupling.
inline CfdemCoupling cfdem_coupling() {
  CfdemCoupling c;
  c.min_void_fraction = 0.1;  // CFDEM's alphaMin
  c.drag_response = coupling::DragResponse::held;  // implForceDEM: U_f frozen for the interval
  c.forces.get<coupling::force::AddedMass>().grain_acceleration = false;  // virtualMassForce, splitUrelCalculation
  return c;
}
/// Its halves.
using PaperLes = CoupledStepper<PaperFluid, NoGrains, NoCoupling>;
using PaperDem = CoupledStepper<NoFluid, PaperGrains, NoCoupling>;

}  // namespace lesdem::presets
