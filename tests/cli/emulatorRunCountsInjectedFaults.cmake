# Injected packet loss, delay, duplicates and reordering (the emulator's fault injection, seeded):
# the loop keeps running, completes, and the printed link statistics count each kind (> 0).
set(work "${WORK}/cli-emulator-faults")
file(REMOVE_RECURSE "${work}")

execute_process(COMMAND bash "${HELPER}" "${work}" 0 "${EMULATOR}" --drop 0.05 --delay-ms 5
                        --delay-p 0.05 --duplicate 0.05 --reorder 0.05 --fault-seed 7 --
                        "${CLI}" run --backend emulator --rig-address @ADDRESS@ --no-record
                        --controller pid --duration 2.5
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run with injected faults exited with ${rc}\n${out}\n${err}")
endif()
string(FIND "${out}" "outcome      completed" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the run did not complete:\n${out}")
endif()
string(REGEX MATCH "link +([0-9]+) frames received, ([0-9]+) lost, ([0-9]+) late, ([0-9]+) duplicate, ([0-9]+) out-of-order"
       line "${out}")
if(NOT line)
  message(FATAL_ERROR "no link statistics in:\n${out}")
endif()
set(received ${CMAKE_MATCH_1})
set(lost ${CMAKE_MATCH_2})
set(late ${CMAKE_MATCH_3})
set(duplicate ${CMAKE_MATCH_4})
set(outOfOrder ${CMAKE_MATCH_5})
message(STATUS "${line}")
# 2.5 s at 1 kHz: about 125 frames of each kind are injected; ask for a few of each.
foreach(count lost late duplicate outOfOrder)
  if(${count} LESS 5)
    message(FATAL_ERROR "${count} = ${${count}}: the injected faults were not counted\n${out}")
  endif()
endforeach()
if(received LESS 2000)
  message(FATAL_ERROR "only ${received} frames received in 2.5 s:\n${out}")
endif()
