// SPDX-License-Identifier: MIT
// The examples' process entry under MPI: an MPI build starts MPI around the run (under mpirun
// or as a singleton), so that every part is gone before MPI_Finalize; the exit status is the
// worst over the ranks. Without MPI it is run(argc, argv).
#pragma once
#if defined(LESDEM_HAS_MPI)
#include <mpi.h>
#endif

namespace lesdem::examples {

/// Runs run(argc, argv) between MPI_Init and MPI_Finalize in an MPI build; returns the worst
/// status over the ranks.
template <class Run>
int mpi_main(int argc, char** argv, Run&& run) {
#if defined(LESDEM_HAS_MPI)
  MPI_Init(&argc, &argv);
  int status = run(argc, argv), worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
#else
  return run(argc, argv);
#endif
}

}  // namespace lesdem::examples
