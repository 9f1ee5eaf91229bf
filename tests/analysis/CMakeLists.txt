# SPDX-License-Identifier: MIT
# Analysis area: the io archive/VTK writers and the dune analysis (bed height, geometry,
# tracking, fluxes, horn-grain statistics). Two translation units keep the compile lean.
lesdem_add_test_area(lesdem_tests_analysis analysis
  test_io_files.cpp test_dune_analysis.cpp test_bed_load.cpp test_grain_measures.cpp test_parameter_sweep.cpp)

# The Python plotting helpers read the C++ side's VTK output back exactly and draw every
# kind of plot (skipped with a message when matplotlib is missing).
if(EXISTS /usr/bin/python3)
  set(_export_dir ${CMAKE_CURRENT_BINARY_DIR}/export)
  add_test(NAME analysis.export COMMAND ${CMAKE_COMMAND} -E env LESDEM_EXPORT_DIR=${_export_dir}
           $<TARGET_FILE:lesdem_tests_analysis> "[export]")
  set_tests_properties(analysis.export PROPERTIES LABELS analysis FIXTURES_SETUP analysis_export)
  add_test(NAME analysis.plot_lib_selftest
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/plot_lib.py selftest
                   ${CMAKE_CURRENT_BINARY_DIR}/plot_selftest ${_export_dir})
  set_tests_properties(analysis.plot_lib_selftest PROPERTIES LABELS analysis FIXTURES_REQUIRED analysis_export)
endif()
