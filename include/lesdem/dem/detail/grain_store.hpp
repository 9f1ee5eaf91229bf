// SPDX-License-Identifier: MIT
// The per-grain columns a System stores: omega, torque and inertia only with rotation.
#pragma once
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/particles.hpp"

namespace lesdem::dem::detail {
template <bool Rotation>
struct grain_store {
  using type = Particles<field::Position, field::Velocity, field::Force, field::Omega, field::Torque,
                         field::Radius, field::Mass, field::Inertia, field::Material, field::GlobalId>;
};
template <>
struct grain_store<false> {
  using type = Particles<field::Position, field::Velocity, field::Force, field::Radius, field::Mass,
                         field::Material, field::GlobalId>;
};
}  // namespace lesdem::dem::detail
