# SPDX-License-Identifier: MIT
# The tutorial area: the page-vs-files check, the Koch-Hill worked example (reference
# values, every DragClosure through the shared checks), and each tutorial program's smoke
# preset run end to end with its outputs checked.
lesdem_add_test_area(lesdem_tests_tutorial tutorial test_tutorial.cpp)

foreach(step IN ITEMS step1-pile step2-one-way step3-two-way step4-koch-hill)
  if(TARGET lesdem-tutorial-${step})
    set(_dir ${CMAKE_CURRENT_BINARY_DIR}/${step})
    set(_fluid ON)
    if(step STREQUAL "step1-pile")
      set(_fluid OFF)
    endif()
    add_test(NAME tutorial.${step}.smoke
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:lesdem-tutorial-${step}> -DDIR=${_dir}
                     -DFLUID=${_fluid} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_tutorial_run.cmake)
    set_tests_properties(tutorial.${step}.smoke PROPERTIES LABELS "tutorial;examples" TIMEOUT 300)
    # Every --set key through the bad-value classes of its row in tutorial.keys (--check: the
    # scene built and the pile laid, nothing run or written).
    add_test(NAME example.tutorial.${step}.bad_input_sweep
             COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-tutorial-${step}>
                     ${CMAKE_CURRENT_SOURCE_DIR}/tutorial.keys --preset smoke)
    set_tests_properties(example.tutorial.${step}.bad_input_sweep PROPERTIES LABELS "tutorial;examples")
  endif()
endforeach()
if(TARGET lesdem-tutorial-step1-pile)
  add_test(NAME tutorial.bad_input COMMAND lesdem-tutorial-step1-pile --preset smoke --quiet --set nosuch=1)
  set_tests_properties(tutorial.bad_input PROPERTIES WILL_FAIL TRUE LABELS "tutorial;examples")
  # Each key through the same validation as the library's: refused by name with the accepted
  # range (exit 2), not a hang (grains=-10, diameter=nan) or a silent run (grains=0, dt_out=0,
  # t_settle=nan). KEY=VALUE|the message expected.
  foreach(_case IN ITEMS "grains=-10|invalid grains = -10 \\(accepted: an integer in \\[1, 100000\\]\\)"
                         "grains=0|invalid grains = 0 \\(accepted: an integer in \\[1, 100000\\]\\)"
                         "grains=99999999999|invalid grains = 99999999999"
                         "grains=90000|invalid grains = 90000 \\(accepted: \\[1, [0-9]+\\] for diameter"
                         "diameter=nan|invalid diameter = nan \\(accepted: a number\\)"
                         "diameter=1|invalid diameter = 1 \\(accepted: \\[1e-05, 0.003\\]\\)"
                         "dt_out=0|invalid dt_out = 0 \\(accepted: \\[1e-06, 10000\\]\\)"
                         "t_settle=nan|invalid t_settle = nan"
                         "t_settle=-1|invalid t_settle = -1 \\(accepted: \\[0, 10000\\]\\)"
                         "nx=0|invalid nx = 0 \\(accepted: an integer in \\[1, 1024\\]\\)")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _kv)
    list(GET _parts 1 _regex)
    string(REGEX REPLACE "=.*" "" _key "${_kv}")
    string(REGEX REPLACE "^[^=]*=" "" _val "${_kv}")
    set(_name tutorial.refuses.${_key}_${_val})
    add_test(NAME ${_name} COMMAND lesdem-tutorial-step1-pile --preset smoke --quiet --set ${_kv}
                                   --out ${CMAKE_CURRENT_BINARY_DIR}/refused)
    set_tests_properties(${_name} PROPERTIES PASS_REGULAR_EXPRESSION "${_regex}" TIMEOUT 30 LABELS "tutorial;examples")
  endforeach()
endif()
