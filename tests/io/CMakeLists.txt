# SPDX-License-Identifier: MIT
# The readers and writers: atomic files, JSON and CSV, the command line, the DNS profile reader.
lesdem_add_test_area(lesdem_tests_io io test_io.cpp)
target_include_directories(lesdem_tests_io PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
