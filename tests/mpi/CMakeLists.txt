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

# lesdem-channel itself under mpirun (the mpi preset builds the examples): summaries at 1, 2
# and 4 ranks, a per-rank restart, a resume at another rank count refused.
if(TARGET lesdem-channel)
  add_test(NAME mpi.channel_example
           COMMAND ${PROJECT_SOURCE_DIR}/tests/mpi/check_channel_ranks.sh $<TARGET_FILE:lesdem-channel>
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_PREFLAGS})
  set_tests_properties(mpi.channel_example PROPERTIES LABELS mpi TIMEOUT 600)
endif()

# lesdem-pile's settled-bed benchmark under mpirun: the same bed at 1, 2 and 4 ranks.
if(TARGET lesdem-pile)
  add_test(NAME mpi.pile_example
           COMMAND ${PROJECT_SOURCE_DIR}/tests/mpi/check_pile_ranks.sh $<TARGET_FILE:lesdem-pile>
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_PREFLAGS})
  set_tests_properties(mpi.pile_example PROPERTIES LABELS mpi TIMEOUT 600)
endif()
