# SPDX-License-Identifier: MIT
# Examples: each folder builds one program lesdem-<name> with the common CLI.
function(lesdem_add_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lesdem::lesdem lesdem_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
  target_compile_definitions(${name} PRIVATE LESDEM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
endfunction()

foreach(ex IN ITEMS pile channel settling barchan bedload tutorial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${ex}/CMakeLists.txt)
    add_subdirectory(${ex})
  endif()
endforeach()
