# SPDX-License-Identifier: MIT
# The readers and writers: atomic files, JSON and CSV, the command line.
lesdem_add_test_area(lesdem_tests_io io test_io.cpp)
