// SPDX-License-Identifier: MIT
// Umbrella for lesdem/io: atomic files, checkpoints, CSV, JSON, VTK, the examples' command line.
#pragma once
#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/channel_vtk.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/command_line.hpp"
#include "lesdem/io/csv.hpp"
#include "lesdem/io/flow_seed.hpp"
#include "lesdem/io/json.hpp"
#include "lesdem/io/vtk.hpp"
