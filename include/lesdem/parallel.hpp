// SPDX-License-Identifier: MIT
// Umbrella for lesdem/parallel: the communicator policies of distributed runs (Serial by
// default; Mpi only in a build configured with LESDEM_WITH_MPI). The on-node loops
// (parallel_for, OpenMP) are lesdem/core/parallel.hpp.
#pragma once
#include "lesdem/parallel/communicator.hpp"
#include "lesdem/parallel/gather.hpp"
#include "lesdem/parallel/mpi.hpp"
#include "lesdem/parallel/serial.hpp"
