// SPDX-License-Identifier: MIT
// The coupling and contact choices the bed examples (barchan, bedload) take on the command
// line, so that each of CFDEMcoupling's defaults can be switched on alone or all together:
//   scene = paper | cfdem          the defaults: this project's choices, or CFDEM's
//                                  (presets::PaperBarchanCfdem: divided eps >= 0.1, held drag,
//                                  added mass's fluid part; the bedload example also drops
//                                  the rolling resistance, which the barchan's pile needs to pour)
//   void_fraction = kernel | centre | divided   (bedload: the method; barchan: by scene)
//   min_void_fraction, drag_response = parcel | held, added_mass = full | fluid,
//   drag_velocity = interpolated | cells, coulomb_limit = spring | total
// Each key overrides what its scene sets. The choices are runtime parameters of the scene's
// policies except the void-fraction method, which is a type (the examples instantiate one
// scene per method they offer).
#pragma once
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/dem/contact/tangential_spring.hpp"
#include "lesdem/io/command_line.hpp"
#include "lesdem/presets.hpp"

namespace lesdem::examples {

/// One run's coupling and contact choices (see the file comment).
struct CouplingChoices {
  std::string scene = "paper";          ///< paper | cfdem: which defaults the other keys override
  std::string void_fraction = "kernel";  ///< kernel | centre | divided
  double min_void_fraction = 0.3;        ///< eps clamp, [1e-3, 1)
  std::string drag_response = "parcel";  ///< parcel | held (coupling::DragResponse)
  std::string added_mass = "full";       ///< full | fluid (AddedMass::grain_acceleration)
  std::string drag_velocity = "interpolated";  ///< interpolated | cells (coupling::DragVelocity)
  std::string coulomb_limit = "spring";  ///< spring | total (dem::contact::CoulombLimit)

  /// CFDEMcoupling's defaults (presets::cfdem_coupling).
  static CouplingChoices cfdem() {
    CouplingChoices c;
    c.scene = "cfdem", c.void_fraction = "divided", c.min_void_fraction = 0.1, c.drag_response = "held";
    c.added_mass = "fluid";
    return c;
  }

  /// Reads the keys (`scene` first: it picks the defaults); throws lesdem::Error naming a bad
  /// key's value and the accepted ones. `void_fraction_key`: whether this example lets the
  /// method be chosen apart from the scene.
  static CouplingChoices read(const io::CommandLine& cl, bool void_fraction_key) {
    const std::string scene = cl.get_string("scene", "paper");
    if (scene != "paper" && scene != "cfdem") throw Error("--set scene", scene, "paper, cfdem");
    CouplingChoices c = scene == "cfdem" ? cfdem() : CouplingChoices{};
    auto one_of = [&](const char* key, std::string& v, const char* a, const char* b, const char* d = nullptr) {
      v = cl.get_string(key, v);
      if (v != a && v != b && (d == nullptr || v != d))
        throw Error(std::string("--set ") + key, v, std::string(a) + ", " + b + (d ? std::string(", ") + d : ""));
    };
    if (void_fraction_key) one_of("void_fraction", c.void_fraction, "kernel", "centre", "divided");
    c.min_void_fraction = cl.get("min_void_fraction", c.min_void_fraction);
    require_in_range("min_void_fraction", c.min_void_fraction, 1e-3, 1.0, {true, false});  // 1e-3: below, 1/eps overflows the drag
    one_of("drag_response", c.drag_response, "parcel", "held");
    one_of("added_mass", c.added_mass, "full", "fluid");
    one_of("drag_velocity", c.drag_velocity, "interpolated", "cells");
    one_of("coulomb_limit", c.coulomb_limit, "spring", "total");
    return c;
  }

  /// The scene's coupling policy with these choices.
  template <class Policy>
  Policy coupling() const {
    Policy c;
    c.min_void_fraction = min_void_fraction;
    c.drag_response = drag_response == "held" ? coupling::DragResponse::held : coupling::DragResponse::parcel;
    c.drag_velocity = drag_velocity == "cells" ? coupling::DragVelocity::cells : coupling::DragVelocity::interpolated;
    using Forces = typename Policy::forces_type;
    if constexpr (Forces::template has<coupling::force::AddedMass>)
      c.forces.template get<coupling::force::AddedMass>().grain_acceleration = added_mass == "full";
    return c;
  }
  /// The contact law's Coulomb limit.
  dem::contact::CoulombLimit limit() const {
    return coulomb_limit == "total" ? dem::contact::CoulombLimit::total : dem::contact::CoulombLimit::spring;
  }
  /// A one-line description for summaries and reports.
  std::string describe() const {
    return "scene " + scene + ", void fraction " + void_fraction + " (min " + lesdem::detail::to_text(min_void_fraction) +
           "), drag response " + drag_response + ", drag velocity " + drag_velocity + ", added mass " + added_mass + ", Coulomb limit " + coulomb_limit;
  }
};

}  // namespace lesdem::examples
