# SPDX-License-Identifier: MIT
lesdem_add_test_area(lesdem_tests_fluid fluid test_fluid_ops.cpp test_channel_flow.cpp test_volume_averaged.cpp
  test_parameter_sweep.cpp test_threaded_loops.cpp)

# The example's smoke preset end to end, then its summary.json keys.
if(TARGET lesdem-channel)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/channel_smoke)
  add_test(NAME example.channel.smoke
           COMMAND lesdem-channel --preset smoke --out ${_out} --threads 1 --quiet)
  add_test(NAME example.channel.summary
           COMMAND ${CMAKE_COMMAND} -DSUMMARY=${_out}/summary.json -P ${CMAKE_CURRENT_SOURCE_DIR}/check_channel_summary.cmake)
  set_tests_properties(example.channel.smoke example.channel.summary PROPERTIES LABELS fluid)
  set_tests_properties(example.channel.summary PROPERTIES DEPENDS example.channel.smoke)
  add_test(NAME example.channel.bad_input COMMAND lesdem-channel --preset smoke --set cfl=1.5 --out ${_out}_bad --quiet)
  set_tests_properties(example.channel.bad_input PROPERTIES LABELS fluid WILL_FAIL TRUE)
endif()
