# SPDX-License-Identifier: MIT
# Checks that lesdem-channel's summary.json holds the keys the example documents.
file(READ ${SUMMARY} s)
foreach(key preset cells steps simulated_time seconds_per_step re_tau u_bulk dns_compare
            u_plus_rel_l2 urms_peak_rel uv_peak_rel)
  string(FIND "${s}" "\"${key}\":" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks key ${key}")
  endif()
endforeach()
string(REGEX MATCH "\"u_bulk\": ([0-9.e+-]+)" _ "${s}")
if(NOT CMAKE_MATCH_1 MATCHES "^0\\.29399|^0\\.294")
  message(FATAL_ERROR "u_bulk = ${CMAKE_MATCH_1}, expected the held 0.294")
endif()
