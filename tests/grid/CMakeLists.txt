# SPDX-License-Identifier: MIT
lesdem_add_test_area(lesdem_tests_grid grid test_grid.cpp test_parameter_sweep.cpp)
