// SPDX-License-Identifier: MIT
// Umbrella for lesdem/core: vectors, constants, errors, parallel loops, timers, progress.
#pragma once
#include "lesdem/core/constants.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/core/type_name.hpp"
#include "lesdem/core/vec3.hpp"
