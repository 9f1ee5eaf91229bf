# SPDX-License-Identifier: MIT
lesdem_add_example(lesdem-bedload main.cpp)
target_compile_definitions(lesdem-bedload PRIVATE
  LESDEM_BEDLOAD_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_bedload.py")
