# SPDX-License-Identifier: MIT
lesdem_add_bench(lesdem_bench_fluid SMOKE "/16/" SOURCES bench_fluid.cpp)
# Accuracy vs cost study (not a benchmark): resolution x SGS model and explicit vs
# Crank-Nicolson on the Re_tau = 180 channel against MKM; markdown + fluid_accuracy.csv/json,
# run by scripts/accuracy-cost. Shares the DNS comparison with lesdem-channel.
add_executable(lesdem_study_fluid_accuracy study_fluid_accuracy.cpp)
target_link_libraries(lesdem_study_fluid_accuracy PRIVATE lesdem::lesdem lesdem_warnings)
target_include_directories(lesdem_study_fluid_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_definitions(lesdem_study_fluid_accuracy PRIVATE LESDEM_CHANNEL_DNS_DIR="${PROJECT_SOURCE_DIR}/data/channel_dns")
if(LESDEM_BUILD_TESTS)
  # Smoke: the quick study cut to 0.1 + 0.1 delta/u_tau (seconds); fails when a case fails.
  add_test(NAME bench.lesdem_study_fluid_accuracy COMMAND lesdem_study_fluid_accuracy quick 0.1 0.1
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.lesdem_study_fluid_accuracy PROPERTIES LABELS bench)
endif()
