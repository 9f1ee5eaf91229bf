# SPDX-License-Identifier: MIT
# Timings over MPI ranks (only with LESDEM_WITH_MPI): one process per rank, so plain
# programs run under mpirun by scripts/scaling rather than Google Benchmark kernels. Each
# also runs once at tiny size as a ctest (label mpi) so it never rots.
add_executable(lesdem_scaling_dem scaling_dem.cpp)
target_link_libraries(lesdem_scaling_dem PRIVATE lesdem::lesdem lesdem_warnings)
if(LESDEM_BUILD_TESTS)
  add_test(NAME mpi.scaling_dem
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lesdem_scaling_dem> --grains 1000 --steps 20 ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.scaling_dem PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

add_executable(lesdem_scaling_barchan scaling_barchan.cpp)
target_link_libraries(lesdem_scaling_barchan PRIVATE lesdem::lesdem lesdem_warnings)
if(LESDEM_BUILD_TESTS)
  add_test(NAME mpi.scaling_barchan
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:lesdem_scaling_barchan> --case reduced --warm-up 1 --intervals 1 ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi.scaling_barchan PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
endif()
