# SPDX-License-Identifier: MIT
# The distributed tests (only with LESDEM_WITH_MPI; scripts/test-mpi): one executable with its
# own main (MPI_Init and MPI_Finalize around Catch's session), run under mpirun at 1, 2 and 4
# ranks (4 oversubscribed on a 2-core machine: correctness, not timing), one thread per rank.
add_executable(lesdem_tests_mpi mpi_main.cpp test_communicator.cpp test_slab_poisson.cpp test_slab_halo.cpp test_slab_channel.cpp test_slab_exchange.cpp test_slab_dem.cpp test_slab_coupling.cpp)
target_link_libraries(lesdem_tests_mpi PRIVATE lesdem::lesdem lesdem_warnings Catch2::Catch2)
target_compile_options(lesdem_tests_mpi PRIVATE -Werror)
target_include_directories(lesdem_tests_mpi PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # common/ helpers
foreach(np IN ITEMS 1 2 4)
  add_test(NAME mpi.ranks_${np}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lesdem_tests_mpi> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.ranks_${np} PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# An example under mpirun, checked by its script (the mpi preset builds the examples):
# lesdem_add_ranks_test(NAME TARGET SCRIPT) runs SCRIPT <the target's file> MPIEXEC PREFLAGS.
function(lesdem_add_ranks_test name target script)
  if(TARGET ${target})
    add_test(NAME ${name}
             COMMAND ${PROJECT_SOURCE_DIR}/tests/mpi/${script} $<TARGET_FILE:${target}> ${MPIEXEC_EXECUTABLE} ${MPIEXEC_PREFLAGS})
    set_tests_properties(${name} PROPERTIES LABELS mpi TIMEOUT 600)
  endif()
endfunction()
# lesdem-channel: summaries at 1, 2 and 4 ranks, a per-rank restart, a resume at another rank
# count refused.
lesdem_add_ranks_test(mpi.channel_example lesdem-channel check_channel_ranks.sh)
# lesdem-pile's settled-bed benchmark: the same bed at 1, 2 and 4 ranks.
lesdem_add_ranks_test(mpi.pile_example lesdem-pile check_pile_ranks.sh)
# lesdem-barchan, every phase: a short smoke run at 1, 2 and 4 ranks, the whole preset at 2, a
# per-rank resume, the refusals.
lesdem_add_ranks_test(mpi.barchan_example lesdem-barchan check_barchan_ranks.sh)
