# SPDX-License-Identifier: MIT
# After `lesdem-barchan --preset smoke --out OUT`: summary.json holds the README's keys with
# sane values, every output exists, --resume continues the run, and a truncated checkpoint
# is refused with an error naming the file; the volume-averaged equations run end to end.
# Runs the smoke preset with extra arguments; a failure names `what` and prints stderr.
function(run_smoke what)
  execute_process(COMMAND ${EXE} --preset smoke --threads 1 --quiet ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed: ${err}")
  endif()
endfunction()
# The number a summary.json text gives for `key` (empty if none), into `out`.
function(summary_number out json key)
  string(REGEX MATCH "\"${key}\": ([0-9.e+-]+)" _ "${json}")
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
file(READ ${OUT}/summary.json s)
foreach(key preset grains_initial grains_final t_c celerity L_eq_over_Ldrag W_eq_over_Ldrag
            Lh_eq_over_Ldrag horns_detected wall_seconds seconds_per_simulated_second dem_rebuilds)
  string(FIND "${s}" "\"${key}\":" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "summary.json lacks key ${key}")
  endif()
endforeach()
string(REGEX MATCH "\"grains_initial\": ([0-9]+)" _ "${s}")
if(NOT CMAKE_MATCH_1 EQUAL 300)
  message(FATAL_ERROR "grains_initial = ${CMAKE_MATCH_1}, expected the 300 poured")
endif()
string(REGEX MATCH "\"grains_final\": ([0-9]+)" _ "${s}")
if(CMAKE_MATCH_1 GREATER 300 OR CMAKE_MATCH_1 LESS 250)
  message(FATAL_ERROR "grains_final = ${CMAKE_MATCH_1}: grains entered or the pile blew away")
endif()
string(REGEX MATCH "\"pile_height_mm\": ([0-9.e+-]+)" _ "${s}")
if(CMAKE_MATCH_1 LESS 0.8 OR CMAKE_MATCH_1 GREATER 3.0)
  message(FATAL_ERROR "settled pile height ${CMAKE_MATCH_1} mm: expected a low cone (~1.5 mm for R = 5 mm)")
endif()
# Fixed-bed mode: the heavy grains do not move (less than 2 % of a diameter).
string(REGEX MATCH "\"fixed_bed_max_grain_displacement_m\": ([0-9.e+-]+)" _ "${s}")
if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER 1e-5)
  message(FATAL_ERROR "fixed bed moved by ${CMAKE_MATCH_1} m (expected < 1e-5 m)")
endif()
foreach(f fixed_bed_profiles.csv report.md dune.csv dune_normalised.csv flux.csv timeseries.csv tracked_grain_force.csv horn_grains.csv
          force_pdf_x.csv pile_profile.csv grains.pvd bed.pvd fluid.pvd grains_0.vtp bed_0.vti fluid_0.vtr
          bed_pile.vti bed_final.vti spinup.bin pile.bin state.bin fluid.bin)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing output ${OUT}/${f}")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT}_resumed ${OUT}_damaged)
# --resume continues the stopped run to a later end time.
run_smoke("--resume" --resume ${OUT} --out ${OUT}_resumed --set t_end=0.05)
file(READ ${OUT}_resumed/summary.json r)
summary_number(t_sim "${r}" simulated_time)
if(t_sim LESS 0.0499)
  message(FATAL_ERROR "resumed run ended at ${t_sim} s, expected 0.05 s")
endif()
summary_number(n0 "${r}" grains_initial)
if(NOT n0 EQUAL 300)
  message(FATAL_ERROR "resumed run lost the initial pile (grains_initial = ${n0})")
endif()
# The resumed run is bit-identical to an uninterrupted one (same thread count): its last
# fluid state, bed and dune series equal, byte for byte, those of a straight run to the same end.
file(REMOVE_RECURSE ${OUT}_straight)
run_smoke("straight run to 0.05 s" --out ${OUT}_straight --set t_end=0.05 --set spinup_from=)
foreach(f fluid.bin bed_final.vti dune.csv)  # final fluid state, final bed, dune series
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}_resumed/${f} ${OUT}_straight/${f} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "resumed run differs from the uninterrupted run (${f})")
  endif()
endforeach()
# A spin-up continued from its checkpoint counts the earlier sessions' wall time (kept in
# spinup.bin.wall): a run that extends OUT's spin-up, its sidecar set to 1000 s, reports >= 1000 s.
if(NOT EXISTS ${OUT}/spinup.bin.wall)
  message(FATAL_ERROR "missing output ${OUT}/spinup.bin.wall")
endif()
file(REMOVE_RECURSE ${OUT}_longer)
file(MAKE_DIRECTORY ${OUT}_longer)
file(COPY ${OUT}/spinup.bin DESTINATION ${OUT}_longer)
file(WRITE ${OUT}_longer/spinup.bin.wall "1000\n")
run_smoke("continuing the spin-up" --out ${OUT}_longer --set t_spinup=0.04 --set spinup_from=)
file(READ ${OUT}_longer/summary.json l)
string(REGEX MATCH "\"spinup_wall_seconds\": ([0-9.e+-]+)" _ "${l}")
if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 LESS 1000)
  message(FATAL_ERROR "continued spin-up reports ${CMAKE_MATCH_1} wall s, expected >= 1000 (the earlier sessions' 1000 s + its own)")
endif()
# A truncated checkpoint is refused, naming the file; nothing is written.
file(MAKE_DIRECTORY ${OUT}_damaged)
foreach(f spinup.bin pile.bin fluid.bin)
  file(COPY ${OUT}/${f} DESTINATION ${OUT}_damaged)
endforeach()
execute_process(COMMAND /usr/bin/python3 -c "import sys;d=open(sys.argv[1],'rb').read();open(sys.argv[2],'wb').write(d[:len(d)//2])"
                        ${OUT}/state.bin ${OUT}_damaged/state.bin RESULT_VARIABLE prc)
if(NOT prc EQUAL 0)
  message(FATAL_ERROR "could not write the truncated checkpoint")
endif()
execute_process(COMMAND ${EXE} --preset smoke --resume ${OUT}_damaged --out ${OUT}_damaged/run --threads 1 --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE o)
if(rc EQUAL 0)
  message(FATAL_ERROR "a truncated state.bin was accepted")
endif()
string(FIND "${err}" "state.bin" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the error does not name the damaged file: ${err}")
endif()
if(EXISTS ${OUT}_damaged/run/summary.json)
  message(FATAL_ERROR "a refused resume wrote a summary")
endif()
# A state.bin of the older checkpoint format (version 1) is refused, naming the versions.
file(REMOVE_RECURSE ${OUT}_old)
file(MAKE_DIRECTORY ${OUT}_old)
foreach(f spinup.bin pile.bin)
  file(COPY ${OUT}/${f} DESTINATION ${OUT}_old)
endforeach()
execute_process(COMMAND /usr/bin/python3 -c "import sys;d=bytearray(open(sys.argv[1],'rb').read());d[8]=1;open(sys.argv[2],'wb').write(d)"
                        ${OUT}/state.bin ${OUT}_old/state.bin RESULT_VARIABLE prc)
if(NOT prc EQUAL 0)
  message(FATAL_ERROR "could not write the old-format checkpoint")
endif()
execute_process(COMMAND ${EXE} --preset smoke --resume ${OUT}_old --out ${OUT}_old/run --threads 1 --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "format version 1" OR NOT err MATCHES "format version 2")
  message(FATAL_ERROR "an old-format state.bin was not refused by its version (rc ${rc}): ${err}")
endif()
message(STATUS "barchan smoke outputs, resume and damaged-checkpoint refusal: ok")
# recirculate = 1 makes the grains periodic in x: a pile poured against the outlet keeps every
# grain, while the same pile with the paper's open outlet loses some.
file(REMOVE_RECURSE ${OUT}_recirc ${OUT}_open)
foreach(mode recirc open)
  set(flag 0)
  if(mode STREQUAL recirc)
    set(flag 1)
  endif()
  run_smoke("pile at the outlet, recirculate=${flag}" --out ${OUT}_${mode} --set pile_x=0.034 --set recirculate=${flag}
            --set fixed_bed=0 --set spinup_from=${OUT}/spinup.bin)
  file(READ ${OUT}_${mode}/summary.json m)
  string(REGEX MATCH "\"grains_final\": ([0-9]+)" _ "${m}")
  set(final_${mode} ${CMAKE_MATCH_1})
endforeach()
if(NOT final_recirc EQUAL 300)
  message(FATAL_ERROR "recirculating run ended with ${final_recirc} of 300 grains (none may leave)")
endif()
if(NOT final_open LESS 300)
  message(FATAL_ERROR "open-outlet run kept all ${final_open} grains: the pile at the outlet should lose some")
endif()
# A run resumes with the grains' x boundary it ran with: resuming the recirculating run with
# the open outlet is refused with an error naming the parameter.
execute_process(COMMAND ${EXE} --preset smoke --threads 1 --quiet --resume ${OUT}_recirc --out ${OUT}_recirc_open
                        --set pile_x=0.034 --set recirculate=0 --set t_end=0.05
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "recirculate")
  message(FATAL_ERROR "resuming a recirculating run with recirculate=0 was not refused (rc ${rc}): ${err}")
endif()
# t_hold: the pile is held in place while the imposed field adjusts to it (moves < 2 % of a
# diameter), then released; the run reports the hold.
file(REMOVE_RECURSE ${OUT}_hold)
run_smoke("hold before release" --out ${OUT}_hold --set t_hold=0.01 --set t_end=0.01 --set fixed_bed=0
          --set spinup_from=${OUT}/spinup.bin)
file(READ ${OUT}_hold/summary.json hs)
summary_number(moved "${hs}" hold_max_grain_displacement_m)
if("${moved}" STREQUAL "" OR moved GREATER 1e-5)
  message(FATAL_ERROR "the held pile moved by ${moved} m (expected < 1e-5 m)")
endif()
summary_number(held "${hs}" t_hold)
if(NOT held EQUAL 0.01)
  message(FATAL_ERROR "summary t_hold = ${held}, expected 0.01")
endif()
# The same scene with the volume-averaged fluid equations (pour, couple, fixed bed) from the
# single-phase spin-up: it completes, says which equations it solved, and keeps its pile.
file(REMOVE_RECURSE ${OUT}_va)
run_smoke("volume-averaged equations" --out ${OUT}_va --set equations=volume-averaged --set spinup_from=${OUT}/spinup.bin)
file(READ ${OUT}_va/summary.json vs)
foreach(want "\"equations\": \"volume-averaged\"" "\"completed\": true")
  string(FIND "${vs}" "${want}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "volume-averaged run: summary.json lacks ${want}")
  endif()
endforeach()
summary_number(va_final "${vs}" grains_final)
if("${va_final}" STREQUAL "" OR va_final GREATER 300 OR va_final LESS 250)
  message(FATAL_ERROR "volume-averaged run: grains_final = ${va_final}, expected 250-300 of the 300 poured")
endif()
# A run that reused another's spin-up (spinup_from) has none of its own: it resumes all the same.
file(REMOVE_RECURSE ${OUT}_va_resumed)
run_smoke("resuming a run that reused a spin-up" --resume ${OUT}_va --out ${OUT}_va_resumed --set equations=volume-averaged
          --set spinup_from=${OUT}/spinup.bin --set t_end=0.05)
file(READ ${OUT}_va_resumed/summary.json vr)
summary_number(t_va "${vr}" simulated_time)
if("${t_va}" STREQUAL "" OR t_va LESS 0.0499)
  message(FATAL_ERROR "the resumed volume-averaged run ended at '${t_va}' s, expected 0.05 s")
endif()
# ... and only with the equations it ran with: resuming it single-phase is refused by name.
execute_process(COMMAND ${EXE} --preset smoke --threads 1 --quiet --resume ${OUT}_va --out ${OUT}_va_single
                        --set spinup_from=${OUT}/spinup.bin --set t_end=0.05
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "equations")
  message(FATAL_ERROR "resuming a volume-averaged run with the single-phase equations was not refused (rc ${rc}): ${err}")
endif()
