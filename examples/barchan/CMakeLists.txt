# SPDX-License-Identifier: MIT
lesdem_add_example(lesdem-barchan main.cpp)
target_compile_definitions(lesdem-barchan PRIVATE
  LESDEM_BARCHAN_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_barchan.py"
  LESDEM_FLOW_SEED_DIR="${PROJECT_SOURCE_DIR}/data/flow_seeds")
