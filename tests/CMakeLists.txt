# SPDX-License-Identifier: MIT
# One test executable per area; Catch2's main is compiled once into a small library.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(lesdem_catch_main STATIC catch_main.cpp)
target_link_libraries(lesdem_catch_main PUBLIC Catch2::Catch2)

# lesdem_add_test_area(NAME LABEL src...) : one executable, its cases discovered by ctest.
function(lesdem_add_test_area name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lesdem::lesdem lesdem_warnings lesdem_catch_main)
  target_compile_options(${name} PRIVATE -Werror)
  target_compile_definitions(${name} PRIVATE LESDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # common/ helpers
  if(LESDEM_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  catch_discover_tests(${name} PROPERTIES LABELS ${label})
  set_property(GLOBAL APPEND PROPERTY LESDEM_TEST_AREAS ${name})  # lesdem_unit_tests below
endfunction()

lesdem_add_test_area(lesdem_tests_core core
  core/test_error.cpp core/test_parallel.cpp core/test_progress.cpp)

# Every area listed must exist: a missing one is an error, never a silently smaller suite.
foreach(area IN ITEMS io grid fluid dem coupling stepper analysis stability failtest barchan bedload tutorial)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    message(FATAL_ERROR "lesdem tests: area '${area}' listed in tests/CMakeLists.txt has no ${area}/CMakeLists.txt")
  endif()
  add_subdirectory(${area})
endforeach()

# Every test area, as one target (CI builds it under the sanitizers): make builds the goals of
# one `--target a b c` list one after another, each of them (one unity translation unit) on
# one core; the dependencies of a single target are built in parallel.
get_property(_lesdem_areas GLOBAL PROPERTY LESDEM_TEST_AREAS)
add_custom_target(lesdem_unit_tests)
add_dependencies(lesdem_unit_tests ${_lesdem_areas})

add_subdirectory(consumer)
if(LESDEM_WITH_MPI)
  add_subdirectory(mpi)  # the distributed tests, label mpi (scripts/test-mpi)
endif()

# The tree speaks of the project, not of when it was done: no working-day labels, session
# numbers, dated headings or issue numbers in docs, comments or file names (what it looks for,
# and what it leaves alone: scripts/check_docs_labels).
if(EXISTS /usr/bin/python3)
  add_test(NAME docs.labels COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_docs_labels ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.labels PROPERTIES LABELS docs)
endif()
