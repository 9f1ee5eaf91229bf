# SPDX-License-Identifier: MIT
# The run driver over a scene: watchdogs, every(), describe.
lesdem_add_test_area(lesdem_tests_stepper stepper test_watchdog.cpp test_parameter_sweep.cpp test_rebind.cpp)
