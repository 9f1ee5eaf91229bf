# SPDX-License-Identifier: MIT
# The smoke preset with the volume-averaged fluid equations, end to end: it completes and
# says which equations it solved. Usage: cmake -DEXE=... -DOUT=... -P check_barchan_va.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} --preset smoke --out ${OUT} --threads 1 --quiet --set spinup_from= --set equations=volume-averaged
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lesdem-barchan --set equations=volume-averaged failed (exit ${rc})")
endif()
file(READ ${OUT}/summary.json s)
foreach(want "\"equations\": \"volume-averaged\"" "\"completed\": true")
  string(FIND "${s}" "${want}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks ${want}")
  endif()
endforeach()
string(REGEX MATCH "\"grains_final\": ([0-9]+)" m "${s}")
if(NOT CMAKE_MATCH_1 GREATER 0)
  message(FATAL_ERROR "summary.json: grains_final '${CMAKE_MATCH_1}' should be > 0")
endif()
