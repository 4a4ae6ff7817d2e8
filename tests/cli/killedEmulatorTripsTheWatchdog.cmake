# A rig-emulator killed (SIGKILL) mid-run: the communication watchdog (SupervisorLimits
# watchdogTimeout, 50 ms) trips, the outcome says tripped with reason communication_lost, exit
# code 6. Stated bound: the safe state follows the kill within 0.2 s (50 ms watchdog plus this
# VM's wake-up latency, p99.9 2-3 ms, plus the helper's fork of `kill`).
set(work "${WORK}/cli-emulator-kill")
file(REMOVE_RECURSE "${work}")

execute_process(COMMAND bash "${HELPER}" "${work}" 1.0 "${EMULATOR}" --
                        "${CLI}" run --backend emulator --rig-address @ADDRESS@ --no-record
                        --controller pid --duration 30
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 6)
  message(FATAL_ERROR "killed emulator: exit ${rc}, expected 6 (tripped)\n${out}\n${err}")
endif()
string(FIND "${out}" "outcome      tripped: communication_lost" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the outcome does not name the watchdog:\n${out}")
endif()
string(REGEX MATCH "last frame at unix ([0-9.]+) s, safe state at unix ([0-9.]+) s" _ "${out}")
set(lastFrame "${CMAKE_MATCH_1}")
set(safeState "${CMAKE_MATCH_2}")
file(READ "${work}/kill-time" killed)
string(STRIP "${killed}" killed)
if(NOT lastFrame OR NOT safeState OR NOT killed)
  message(FATAL_ERROR "times missing: kill '${killed}', output:\n${out}")
endif()
execute_process(COMMAND awk "BEGIN { printf \"%.6f %.6f\", ${safeState} - ${killed}, ${safeState} - ${lastFrame} }"
                OUTPUT_VARIABLE delays)
separate_arguments(delays)
list(GET delays 0 tripAfterKill)
list(GET delays 1 tripAfterLastFrame)
message(STATUS "safe state ${tripAfterKill} s after the kill, ${tripAfterLastFrame} s after the last frame")
execute_process(COMMAND awk "BEGIN { exit !(${tripAfterKill} > 0 && ${tripAfterKill} < 0.2 && ${tripAfterLastFrame} >= 0.05) }"
                RESULT_VARIABLE bad)
if(bad)
  message(FATAL_ERROR "trip ${tripAfterKill} s after the kill (bound 0.2 s), ${tripAfterLastFrame} s "
                      "after the last frame (watchdog 0.05 s)\n${out}")
endif()
