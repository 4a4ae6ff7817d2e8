# rigbench-cli run on the simulated rig: completes, prints the statistics and records the run;
# a broken experiment file is refused with the JSON path of the fault and records nothing.
set(work "${WORK}/cli-run")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(db "${work}/runs.db")

execute_process(COMMAND "${CLI}" run --db "${db}" --controller pid --duration 2.5
                        --write-config "${work}/experiment.json" --tag ci
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run exited with ${rc}\n${out}\n${err}")
endif()
foreach(expected "outcome      completed" "ticks        2500" "overruns" "drops" "recorded     run 1 (2500 frames)")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "run output lacks '${expected}':\n${out}")
  endif()
endforeach()

execute_process(COMMAND "${CLI}" show --db "${db}" 1 --json OUTPUT_VARIABLE show RESULT_VARIABLE rc)
string(JSON outcome GET "${show}" status)
string(JSON samples GET "${show}" sample_count)
string(JSON controller GET "${show}" controller)
string(JSON channels LENGTH "${show}" channels)
if(NOT outcome STREQUAL "completed" OR NOT samples EQUAL 2500 OR NOT controller STREQUAL "pid"
   OR channels LESS 13)
  message(FATAL_ERROR "stored run: ${outcome}, ${samples} samples, ${controller}, ${channels} channels")
endif()

# The written configuration runs again unchanged (lossless JSON).
execute_process(COMMAND "${CLI}" run --db "${db}" --config "${work}/experiment.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "re-running the written configuration exited with ${rc}\n${err}")
endif()

# A misspelt key is refused naming it; nothing is recorded.
file(READ "${work}/experiment.json" text)
string(REPLACE "\"kp\"" "\"kpp\"" broken "${text}")
file(WRITE "${work}/broken.json" "${broken}")
execute_process(COMMAND "${CLI}" run --db "${db}" --config "${work}/broken.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "a broken configuration: exit ${rc}, expected 2\n${err}")
endif()
string(FIND "${err}" "kpp" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the refusal does not name the bad key: ${err}")
endif()
execute_process(COMMAND "${CLI}" list --db "${db}" --json OUTPUT_VARIABLE list)
string(JSON count LENGTH "${list}")
if(NOT count EQUAL 2)
  message(FATAL_ERROR "expected 2 recorded runs, found ${count}")
endif()
