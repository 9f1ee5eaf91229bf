// SPDX-License-Identifier: MIT
// Catch2's session between MPI_Init and MPI_Finalize. Every rank runs every case (the cases
// are collective); the exit status is the worst over the ranks, so one rank's failure fails
// the mpirun. Cases reduce their errors over the ranks before they check them, so all ranks
// take the same branches and a failed check cannot leave one rank waiting in a collective.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <mpi.h>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int failed = 0;
  {
    Catch::Session session;
    failed = session.run(argc, argv);
  }
  int worst = 0;
  MPI_Allreduce(&failed, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst == 0 ? 0 : 1;
}
