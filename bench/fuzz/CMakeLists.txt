# SPDX-License-Identifier: MIT
# libFuzzer harnesses of the readers (LESDEM_FUZZ=ON, clang only): the checkpoint reader, the
# command line and the DNS profile reader, each built with -fsanitize=fuzzer,address,undefined.
# scripts/fuzz configures build/fuzz with clang, builds them and runs each for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LESDEM_FUZZ=ON needs clang (libFuzzer): CXX=clang++ cmake -DLESDEM_FUZZ=ON ...")
endif()
foreach(h IN ITEMS checkpoint command_line numeric_table)
  add_executable(lesdem_fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(lesdem_fuzz_${h} PRIVATE lesdem::lesdem)
  target_include_directories(lesdem_fuzz_${h} PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
  target_compile_options(lesdem_fuzz_${h} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(lesdem_fuzz_${h} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
