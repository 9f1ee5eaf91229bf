# SPDX-License-Identifier: MIT
# The bed-load example end to end (smoke preset): pour, hold, release, measure; summary keys
# with sane values; bad input refused.
if(TARGET lesdem-bedload)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/bedload_smoke)
  add_test(NAME example.bedload.smoke COMMAND lesdem-bedload --preset smoke --out ${_out} --threads 1 --quiet)
  add_test(NAME example.bedload.outputs COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bedload_smoke.cmake)
  set_tests_properties(example.bedload.smoke example.bedload.outputs PROPERTIES LABELS bedload)
  set_tests_properties(example.bedload.outputs PROPERTIES DEPENDS example.bedload.smoke)
  # The same scene with the Saffman-Mei lift added (Scene::with_force): it runs end to end.
  add_test(NAME example.bedload.smoke_lift
           COMMAND lesdem-bedload --preset smoke --out ${_out}_lift --threads 1 --quiet --set forces=paper+lift)
  add_test(NAME example.bedload.outputs_lift
           COMMAND ${CMAKE_COMMAND} -DOUT=${_out}_lift -DFORCES=paper+lift -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bedload_smoke.cmake)
  set_tests_properties(example.bedload.smoke_lift example.bedload.outputs_lift PROPERTIES LABELS bedload)
  set_tests_properties(example.bedload.outputs_lift PROPERTIES DEPENDS example.bedload.smoke_lift)
  # CFDEMcoupling's coupling choices together (presets::PaperBarchanCfdem), and the centre
  # void fraction with the strict Coulomb limit: each scene type the example offers runs.
  add_test(NAME example.bedload.smoke_cfdem
           COMMAND lesdem-bedload --preset smoke --out ${_out}_cfdem --threads 1 --quiet --set scene=cfdem)
  add_test(NAME example.bedload.outputs_cfdem
           COMMAND ${CMAKE_COMMAND} -DOUT=${_out}_cfdem -DSCENE=cfdem -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bedload_smoke.cmake)
  add_test(NAME example.bedload.smoke_centre
           COMMAND lesdem-bedload --preset smoke --out ${_out}_centre --threads 1 --quiet --set void_fraction=centre
                   --set min_void_fraction=0.1 --set coulomb_limit=total)
  add_test(NAME example.bedload.outputs_centre
           COMMAND ${CMAKE_COMMAND} -DOUT=${_out}_centre -DVOID_FRACTION=centre -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bedload_smoke.cmake)
  set_tests_properties(example.bedload.smoke_cfdem example.bedload.outputs_cfdem example.bedload.smoke_centre
                       example.bedload.outputs_centre PROPERTIES LABELS bedload)
  set_tests_properties(example.bedload.outputs_cfdem PROPERTIES DEPENDS example.bedload.smoke_cfdem)
  set_tests_properties(example.bedload.outputs_centre PROPERTIES DEPENDS example.bedload.smoke_centre)
  # Every --set key through the bad-value classes of its row in bedload.keys (--check).
  add_test(NAME example.bedload.bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-bedload>
                   ${CMAKE_CURRENT_SOURCE_DIR}/bedload.keys --preset smoke)
  set_tests_properties(example.bedload.bad_input_sweep PROPERTIES LABELS bedload)
  add_test(NAME example.bedload.bad_scene COMMAND lesdem-bedload --preset smoke --set scene=cfd --out ${_out}_bad --quiet)
  set_tests_properties(example.bedload.bad_scene PROPERTIES LABELS bedload WILL_FAIL TRUE)
  add_test(NAME example.bedload.bad_forces COMMAND lesdem-bedload --preset smoke --set forces=lift --out ${_out}_bad --quiet)
  set_tests_properties(example.bedload.bad_forces PROPERTIES LABELS bedload WILL_FAIL TRUE)
  add_test(NAME example.bedload.bad_input COMMAND lesdem-bedload --preset smoke --set bed_depth=1 --out ${_out}_bad --quiet)
  set_tests_properties(example.bedload.bad_input PROPERTIES LABELS bedload WILL_FAIL TRUE)
endif()
