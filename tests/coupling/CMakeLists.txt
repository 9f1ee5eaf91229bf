# SPDX-License-Identifier: MIT
lesdem_add_test_area(lesdem_tests_coupling coupling test_drag.cpp test_advisor.cpp test_voidfraction.cpp test_grain_weights.cpp
  test_coupled.cpp test_sampler_columns.cpp
  test_parameter_sweep.cpp)

if(TARGET lesdem-settling)
  add_test(NAME example.settling.smoke
           COMMAND lesdem-settling --preset smoke --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/settling_smoke)
  set_tests_properties(example.settling.smoke PROPERTIES LABELS "coupling;examples")
  add_test(NAME example.settling.bad_input COMMAND lesdem-settling --preset nosuch --quiet)
  set_tests_properties(example.settling.bad_input PROPERTIES WILL_FAIL TRUE LABELS "coupling;examples")
  # Refused by name with the accepted range (exit 2), not run on a fallback or narrowed:
  # KEY=VALUE|PRESET|the message expected.
  foreach(_case IN ITEMS "grains=-5|single|invalid grains = -5 \\(accepted: an integer in \\[0, 1000000\\]\\)"
                         "grains=99999999999|single|invalid grains = 99999999999 \\(accepted: an integer in"
                         "grains=100000|suspension|invalid grains = 100000 \\(accepted: \\[0, [0-9]+\\]"
                         "diameter=nan|single|invalid diameter = nan"
                         "dt_dem=0|single|invalid dt_dem = 0 \\(accepted: \\[1e-09, 0.001\\]\\)")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _kv)
    list(GET _parts 1 _preset)
    list(GET _parts 2 _regex)
    string(REGEX REPLACE "=.*" "" _key "${_kv}")
    string(REGEX REPLACE "^[^=]*=" "" _val "${_kv}")
    set(_name example.settling.refuses.${_key}_${_val})
    add_test(NAME ${_name} COMMAND lesdem-settling --preset ${_preset} --set ${_kv} --quiet
                                   --out ${CMAKE_CURRENT_BINARY_DIR}/settling_refused)
    set_tests_properties(${_name} PROPERTIES PASS_REGULAR_EXPRESSION "${_regex}" TIMEOUT 30 LABELS "coupling;examples")
  endforeach()
  # Every --set key through the bad-value classes of its row in settling.keys (--check: the
  # smoke preset's three cases validated and built, nothing run or written).
  add_test(NAME example.settling.bad_input_sweep
           COMMAND ${PROJECT_SOURCE_DIR}/tests/common/sweep_keys.sh $<TARGET_FILE:lesdem-settling>
                   ${CMAKE_CURRENT_SOURCE_DIR}/settling.keys --preset smoke)
  set_tests_properties(example.settling.bad_input_sweep PROPERTIES LABELS "coupling;examples")
endif()

# The README's composition example is compiled (and run) as written: it cannot rot.
file(READ ${PROJECT_SOURCE_DIR}/README.md _lesdem_readme)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md)
string(REGEX MATCH "```cpp\n(#include <lesdem/lesdem.hpp>[^`]*)```" _lesdem_match "${_lesdem_readme}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md: the composition example (```cpp block starting with #include <lesdem/lesdem.hpp>) is missing")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.cpp
  "// Generated from README.md at configure time.\n${CMAKE_MATCH_1}\n"
  "static_assert(Barchan::has_fluid && Barchan::has_grains && Barchan::has_coupling);\n"
  "int main() { return 0; }\n")
add_executable(lesdem_readme_snippet ${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.cpp)
target_link_libraries(lesdem_readme_snippet PRIVATE lesdem::lesdem lesdem_warnings)
target_compile_options(lesdem_readme_snippet PRIVATE -Werror -Wno-unused-local-typedefs)
add_test(NAME readme.composition_example COMMAND lesdem_readme_snippet)
set_tests_properties(readme.composition_example PROPERTIES LABELS coupling)
