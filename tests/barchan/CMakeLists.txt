# SPDX-License-Identifier: MIT
# The barchan example's own pieces (pile region, grain-state checkpoint), then the example
# end to end: smoke preset, summary keys and outputs, --resume, and damaged checkpoints refused.
lesdem_add_test_area(lesdem_tests_barchan barchan test_barchan.cpp)
target_include_directories(lesdem_tests_barchan PRIVATE ${PROJECT_SOURCE_DIR}/examples/barchan)

if(TARGET lesdem-barchan)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/barchan_smoke)
  # Start from an empty directory: the example reuses a spin-up field it finds there, and one
  # left by an earlier build would make the straight and resumed runs below differ.
  add_test(NAME example.barchan.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_out})
  set_tests_properties(example.barchan.clean PROPERTIES LABELS barchan FIXTURES_SETUP barchan_clean_out)
  add_test(NAME example.barchan.smoke
           COMMAND lesdem-barchan --preset smoke --out ${_out} --threads 1 --quiet --set spinup_from=)
  add_test(NAME example.barchan.outputs
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:lesdem-barchan> -DOUT=${_out}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_barchan_smoke.cmake)
  set_tests_properties(example.barchan.smoke example.barchan.outputs PROPERTIES LABELS barchan)
  set_tests_properties(example.barchan.smoke PROPERTIES FIXTURES_REQUIRED barchan_clean_out)
  set_tests_properties(example.barchan.outputs PROPERTIES DEPENDS example.barchan.smoke)
  # The scene with CFDEMcoupling's coupling choices runs end to end and says so.
  add_test(NAME example.barchan.smoke_cfdem
           COMMAND lesdem-barchan --preset smoke --out ${_out}_cfdem --threads 1 --set spinup_from= --set scene=cfdem)
  set_tests_properties(example.barchan.smoke_cfdem PROPERTIES LABELS barchan
                       PASS_REGULAR_EXPRESSION "scene cfdem, void fraction divided \\(min 0.1\\), drag response held")
  add_test(NAME example.barchan.bad_scene
           COMMAND lesdem-barchan --preset smoke --set scene=cfdem --set equations=volume-averaged --out ${_out}_bad --quiet)
  set_tests_properties(example.barchan.bad_scene PROPERTIES LABELS barchan WILL_FAIL TRUE)
  # Every --set key through the bad-value classes of its row in barchan.keys (--check: validated
  # and built, nothing run or written); a key without a row fails.
  add_test(NAME example.barchan.bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-barchan>
                   ${CMAKE_CURRENT_SOURCE_DIR}/barchan.keys --preset smoke)
  set_tests_properties(example.barchan.bad_input_sweep PROPERTIES LABELS barchan)
  # Fault injection (tests/kill_and_resume.sh): the smoke barchan, checkpointing every ~0.1 s
  # of wall time, killed with SIGKILL six times at random moments 0.15-1.65 s after its start
  # (its coupled phase, 0.4 s of flow, runs from ~0.25 to ~1.55 s: most kills land in it; its
  # state.bin writes are too short for --aim to catch: none in three aimed kills), resumed
  # each time from its state.bin (a kill before the coupled phase has left one starts again: the example reuses the spin-up
  # field and the pile it finds complete); the final flow, bed and dune series equal an
  # uninterrupted run's byte for byte, the counts through the sections that go with the dune
  # included (their counter and places go through the checkpoint).
  add_test(NAME example.barchan.kill_and_resume
           COMMAND ${PROJECT_SOURCE_DIR}/tests/kill_and_resume.sh --exe $<TARGET_FILE:lesdem-barchan> --work ${_out}_killed
                   --kills 6 --delay 150:1500 --state state.bin --compare "fluid.bin bed_final.vti dune.csv section_flux.csv"
                   --checkpointing "--set checkpoint_minutes=0.0015"
                   -- --preset smoke --threads 1 --quiet --set spinup_from= --set t_end=0.4 --set fixed_bed=0)
  set_tests_properties(example.barchan.kill_and_resume PROPERTIES LABELS barchan)
  add_test(NAME example.barchan.bad_input COMMAND lesdem-barchan --preset smoke --set pile_radius=-1 --out ${_out}_bad --quiet)
  set_tests_properties(example.barchan.bad_input PROPERTIES LABELS barchan WILL_FAIL TRUE)
  add_test(NAME example.barchan.bad_equations COMMAND lesdem-barchan --preset smoke --set equations=averaged --out ${_out}_bad --quiet)
  set_tests_properties(example.barchan.bad_equations PROPERTIES LABELS barchan WILL_FAIL TRUE)
  add_test(NAME example.barchan.bad_forces
           COMMAND lesdem-barchan --preset smoke --set forces=paper+lift --set equations=volume-averaged --out ${_out}_bad --quiet)
  set_tests_properties(example.barchan.bad_forces PROPERTIES LABELS barchan WILL_FAIL TRUE)
endif()
