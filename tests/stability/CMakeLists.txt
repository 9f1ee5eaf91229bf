# SPDX-License-Identifier: MIT
# Hard cases that must stay bounded, conserve what they should and never produce NaN.
lesdem_add_test_area(lesdem_tests_stability stability test_stability.cpp test_memory.cpp)
