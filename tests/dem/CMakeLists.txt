# SPDX-License-Identifier: MIT
lesdem_add_test_area(lesdem_tests_dem dem test_contact.cpp test_system.cpp test_checkpoint.cpp test_coulomb_limit.cpp
  test_parameter_sweep.cpp test_sleeping.cpp)
if(TARGET lesdem-pile)
  add_test(NAME dem.pile_smoke COMMAND lesdem-pile --preset smoke --out ${CMAKE_CURRENT_BINARY_DIR}/pile_smoke --quiet)
  set_tests_properties(dem.pile_smoke PROPERTIES LABELS dem)
  # Every --set key through the bad-value classes of its row (tests/common/sweep_keys.sh,
  # --check: validated and built, the first batch of the pour or the bench's bed placed,
  # nothing run or written): the pour's keys (pile.keys) and the bench's (pile_bench.keys).
  add_test(NAME example.pile.bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-pile>
                   ${CMAKE_CURRENT_SOURCE_DIR}/pile.keys --preset smoke)
  add_test(NAME example.pile.bench_bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-pile>
                   ${CMAKE_CURRENT_SOURCE_DIR}/pile_bench.keys --preset bench)
  set_tests_properties(example.pile.bad_input_sweep example.pile.bench_bad_input_sweep PROPERTIES LABELS dem)
endif()
# The checksum of a whole run, compiled without multiply-add fusion so that the stored digest
# depends on the arithmetic written, not on where a refactor leaves a line or on the SIMD width.
lesdem_add_test_area(lesdem_tests_dem_checksum dem test_system_checksum.cpp)
target_compile_options(lesdem_tests_dem_checksum PRIVATE -ffp-contract=off)
