// SPDX-License-Identifier: MIT
// Umbrella for lesdem/dem: grain storage, contact laws, rolling resistance, neighbour list,
// walls and outflow, the System integrator, time-step helpers and insertion.
#pragma once
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/contact/linear_spring_dashpot.hpp"
#include "lesdem/dem/contact/tangential_spring.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/external.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/insertion/random_fill.hpp"
#include "lesdem/dem/neighbor_list.hpp"
#include "lesdem/dem/particles.hpp"
#include "lesdem/dem/rolling/constant_torque.hpp"
#include "lesdem/dem/rolling/none.hpp"
#include "lesdem/dem/rotation.hpp"
#include "lesdem/dem/gather_grains.hpp"
#include "lesdem/dem/slab_exchange.hpp"
#include "lesdem/dem/slab_histories.hpp"
#include "lesdem/dem/system.hpp"
#include "lesdem/dem/time_step.hpp"
