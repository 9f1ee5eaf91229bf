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
  # Every --set key through the bad-value classes of its row in channel.keys (--check: the grid
  # and the flow built, nothing run or written).
  add_test(NAME example.channel.bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-channel>
                   ${CMAKE_CURRENT_SOURCE_DIR}/channel.keys --preset smoke)
  set_tests_properties(example.channel.bad_input_sweep PROPERTIES LABELS fluid)
  # Fault injection (tests/kill_and_resume.sh): a longer smoke channel (~4,800 steps, three VTK
  # snapshots), checkpointing at every step (dt ~ 0.02 s), killed with SIGKILL eight times at
  # random moments (every other one aimed inside a checkpoint write), resumed each time from it;
  # the final checkpoint (flow, statistics, time series), the profiles, the series and the
  # snapshots equal an uninterrupted run's byte for byte.
  add_test(NAME example.channel.kill_and_resume
           COMMAND ${PROJECT_SOURCE_DIR}/tests/kill_and_resume.sh --exe $<TARGET_FILE:lesdem-channel> --work ${_out}_killed
                   --kills 8 --delay 100:1200 --state checkpoint.bin
                   --compare "checkpoint.bin profiles.csv timeseries.csv channel.pvd channel_0.vtr channel_1.vtr channel_2.vtr"
                   --checkpointing "--set checkpoint_every=0.001" --aim
                   -- --preset smoke --threads 1 --quiet --set t_average=60 --set vtk_snapshots=3)
  set_tests_properties(example.channel.kill_and_resume PROPERTIES LABELS fluid)
endif()
