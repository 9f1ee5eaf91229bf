# SPDX-License-Identifier: MIT
# The bed-load example end to end (smoke preset): pour, hold, release, measure; summary keys
# with sane values; bad input refused.
if(TARGET lesdem-bedload)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/bedload_smoke)
  add_test(NAME example.bedload.smoke COMMAND lesdem-bedload --preset smoke --out ${_out} --threads 1 --quiet)
  add_test(NAME example.bedload.outputs COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bedload_smoke.cmake)
  set_tests_properties(example.bedload.smoke example.bedload.outputs PROPERTIES LABELS bedload)
  set_tests_properties(example.bedload.outputs PROPERTIES DEPENDS example.bedload.smoke)
  add_test(NAME example.bedload.bad_input COMMAND lesdem-bedload --preset smoke --set bed_depth=1 --out ${_out}_bad --quiet)
  set_tests_properties(example.bedload.bad_input PROPERTIES LABELS bedload WILL_FAIL TRUE)
endif()
