# SPDX-License-Identifier: MIT
lesdem_add_test_area(lesdem_tests_dem dem test_contact.cpp test_system.cpp test_checkpoint.cpp test_coulomb_limit.cpp
  test_parameter_sweep.cpp)
if(TARGET lesdem-pile)
  add_test(NAME dem.pile_smoke COMMAND lesdem-pile --preset smoke --out ${CMAKE_CURRENT_BINARY_DIR}/pile_smoke --quiet)
  set_tests_properties(dem.pile_smoke PROPERTIES LABELS dem)
endif()
# The checksum of a whole run, compiled without multiply-add fusion so that the stored digest
# depends on the arithmetic written, not on where a refactor leaves a line or on the SIMD width.
lesdem_add_test_area(lesdem_tests_dem_checksum dem test_system_checksum.cpp)
target_compile_options(lesdem_tests_dem_checksum PRIVATE -ffp-contract=off)
