// SPDX-License-Identifier: MIT
// describe(sim, os): the resolved scene at start-up — the type of each part (so a user
// sees exactly which policies were composed), the grid, the time steps and the grain count.
// Type names come from the compiler (core/type_name.hpp), so no policy needs boilerplate.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

#include "lesdem/core/type_name.hpp"

namespace lesdem {

/// Prints the scene's parts, grid and time steps. Over MPI ranks every rank calls it (the grain
/// count is a sum over them); the ranks that do not print pass a stream that discards.
template <class Sim>
void describe(const Sim& sim, std::ostream& os) {
  os << "lesdem scene\n";
  if constexpr (Sim::has_fluid) {
    const auto& g = sim.fluid().grid();
    os << "  fluid    " << type_name<typename Sim::fluid_type>() << "\n"
       << "           grid " << g.nx() << " x " << g.ny() << " x " << g.nz() << " over " << g.lx() << " x " << g.ly()
       << " x " << g.lz() << " m, dy first/centre " << g.dy(0) << " / " << g.dy(g.ny() / 2) << " m\n"
       << "           rho_f = " << sim.fluid().properties().density << " kg/m3, nu = " << sim.fluid().properties().viscosity
       << " m2/s\n";
  } else {
    os << "  fluid    none\n";
  }
  if constexpr (Sim::has_grains) {  // the count over every rank of a split scene: collective, so every rank calls describe
    const auto& gr = sim.grains();
    const long long n = gr.comm().sum(static_cast<std::int64_t>(gr.size()));
    os << "  grains   " << type_name<typename Sim::grains_type>() << "\n           " << n << " grains";
    if (gr.comm().size() > 1) os << " over " << gr.comm().size() << " ranks";
    os << "\n";
  } else
    os << "  grains   none\n";
  if constexpr (Sim::has_coupling) os << "  coupling " << type_name<typename Sim::coupling_type>() << "\n";
  else os << "  coupling none\n";
  const auto& c = sim.config();
  os << "  steps    dem_dt = " << c.dem_dt << " s, fluid_dt = ";
  if (c.fluid_dt > 0) os << c.fluid_dt << " s (fixed)";
  else os << "adaptive (CFL " << c.cfl << ")";
  os << "\n";
}

}  // namespace lesdem
