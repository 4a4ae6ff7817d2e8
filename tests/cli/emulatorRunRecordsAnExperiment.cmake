# rigbench-cli run --backend emulator against a real rig-emulator over loopback: the experiment
# completes on the wall clock, prints the link statistics and is recorded with backend emulator.
set(work "${WORK}/cli-emulator-run")
file(REMOVE_RECURSE "${work}")
set(db "${work}/runs.db")

execute_process(COMMAND bash "${HELPER}" "${work}" 0 "${EMULATOR}" --seed 3 --
                        "${CLI}" run --backend emulator --rig-address @ADDRESS@ --db "${db}"
                        --controller pid --duration 2.5 --tag emulator
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run on the emulator exited with ${rc}\n${out}\n${err}")
endif()
foreach(expected "outcome      completed" "ticks        " "wake-ups" "recorded     run 1"
                 "link         " "frames received" "out-of-order")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "run output lacks '${expected}':\n${out}")
  endif()
endforeach()
# A wall-clock run: jitter measured, not "as fast as possible".
string(FIND "${out}" "as fast as possible" fast)
if(NOT fast EQUAL -1)
  message(FATAL_ERROR "a run on the emulator must use the wall clock:\n${out}")
endif()
# Most ticks had a fresh frame and were recorded. A tick without one records nothing: the
# emulator's and the loop's clocks run free, so a frame that arrives just after a tick (wake-up
# jitter) is used at the next one. Measured 90-97 % of the ticks with four runs in parallel; the
# bound leaves room for a loaded machine.
string(REGEX MATCH "recorded     run 1 \\(([0-9]+) frames\\)" _ "${out}")
set(frames "${CMAKE_MATCH_1}")
if(frames LESS 1750)
  message(FATAL_ERROR "only ${frames} of about 2500 frames recorded:\n${out}")
endif()

execute_process(COMMAND "${CLI}" show --db "${db}" 1 --json OUTPUT_VARIABLE show RESULT_VARIABLE rc)
string(JSON status GET "${show}" status)
string(JSON backend GET "${show}" backend)
if(NOT status STREQUAL "completed" OR NOT backend STREQUAL "emulator")
  message(FATAL_ERROR "stored run: status ${status}, backend ${backend}")
endif()
# The emulator stopped cleanly on SIGINT and served exactly two sessions: the handshake before
# arming (the rig's state, as the workbench's Arm reads it: app::RunSession, one run path), then
# the run's.
file(READ "${work}/emulator.err" emulatorLog)
string(FIND "${emulatorLog}" " 2 sessions" at)
if(at EQUAL -1)
  message(FATAL_ERROR "emulator log: ${emulatorLog}")
endif()

# Nobody answering at the address: refused with the clear message, exit code 7.
execute_process(COMMAND "${CLI}" run --backend emulator --rig-address 127.0.0.1:9 --no-record
                        --duration 2.5
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
string(FIND "${out}" "no rig-emulator answered at 127.0.0.1:9 within 500 ms" at)
if(NOT rc EQUAL 7 OR at EQUAL -1)
  message(FATAL_ERROR "run without an emulator: exit ${rc} (expected 7)\n${out}\n${err}")
endif()
