// SPDX-License-Identifier: MIT
// The scene's rebind aliases replace one policy slot by position, whatever the part's number
// of template arguments: a part that gains a trailing parameter (a communicator policy) keeps
// with_contact, with_sgs and with_equations.
#include <catch2/catch.hpp>

#include <type_traits>

#include "lesdem/lesdem.hpp"

namespace {
template <class Contact, class Rolling, class Rotation, class Extra = void>
struct GrainsWithExtraSlot {};
template <class Grid, class Sgs, class Forcing, class Time, class Poisson, class Equations, class Extra = void>
struct FluidWithExtraSlot {};
}  // namespace

TEST_CASE("rebinds replace the named slot of parts with more template arguments and keep the rest", "[stepper][rebind]") {
  namespace d = lesdem::detail;
  using G = GrainsWithExtraSlot<int, char, long, double>;
  STATIC_REQUIRE(std::is_same_v<d::rebind_contact<G, float>::type, GrainsWithExtraSlot<float, char, long, double>>);
  using F = FluidWithExtraSlot<int, char, long, short, unsigned, bool, double>;
  STATIC_REQUIRE(std::is_same_v<d::rebind_sgs<F, float>::type, FluidWithExtraSlot<int, float, long, short, unsigned, bool, double>>);
  STATIC_REQUIRE(std::is_same_v<d::rebind_equations<F, float>::type, FluidWithExtraSlot<int, char, long, short, unsigned, float, double>>);
}

TEST_CASE("the paper scene's rebinds change only the slot named", "[stepper][rebind]") {
  using Paper = lesdem::presets::PaperBarchan;
  using Linear = Paper::with_contact<lesdem::dem::contact::LinearSpringDashpot>;
  STATIC_REQUIRE(std::is_same_v<Linear::grains_type::contact_type, lesdem::dem::contact::LinearSpringDashpot>);
  STATIC_REQUIRE(std::is_same_v<Linear::fluid_type, Paper::fluid_type>);
  using Smag = Paper::with_sgs<lesdem::fluid::sgs::Smagorinsky>;
  STATIC_REQUIRE(std::is_same_v<Smag::grains_type, Paper::grains_type>);
  STATIC_REQUIRE(!std::is_same_v<Smag::fluid_type, Paper::fluid_type>);
  using Averaged = Paper::with_equations<lesdem::fluid::equations::VolumeAveraged>;
  STATIC_REQUIRE(Averaged::fluid_type::volume_averaged);
  STATIC_REQUIRE(!Paper::fluid_type::volume_averaged);
}
