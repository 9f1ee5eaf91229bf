# SPDX-License-Identifier: MIT
# Google Benchmark kernels, one executable per area: BM_<area>_<kernel>. Each also runs
# once at tiny size as a ctest (when tests are on) so it never rots.
# lesdem_add_bench(NAME SMOKE regex SOURCES src...): SMOKE selects the small cases ctest runs.
function(lesdem_add_bench name)
  cmake_parse_arguments(B "" "SMOKE" "SOURCES" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE lesdem::lesdem lesdem_warnings benchmark::benchmark)
  if(LESDEM_BUILD_TESTS)
    add_test(NAME bench.${name} COMMAND ${name} --benchmark_min_time=0.001 "--benchmark_filter=${B_SMOKE}")
    set_tests_properties(bench.${name} PROPERTIES LABELS bench)
  endif()
endfunction()

lesdem_add_bench(lesdem_bench_core SMOKE "/1024$" SOURCES core/bench_parallel.cpp)

# Every area listed must exist: a missing one is an error, never a silently smaller set.
foreach(area IN ITEMS fluid dem coupling)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    message(FATAL_ERROR "lesdem bench: area '${area}' listed in bench/CMakeLists.txt has no ${area}/CMakeLists.txt")
  endif()
  add_subdirectory(${area})
endforeach()
