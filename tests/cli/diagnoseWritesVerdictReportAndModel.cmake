# rigbench-cli diagnose end to end on three short runs recorded by the simulated rig (lead-lag
# force loops, as the simulated backend runs them): two exported as rig-log CSV files, one held
# out by database id. The model is the simulator itself, so the verdict must be "none"; the JSON
# carries the contract keys, the report and figures are written, augmented.toml loads as a
# parameter file; a run without replay metadata is refused naming the missing key (exit 2).
set(work "${WORK}/cli-diagnose")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(db "${work}/runs.db")

execute_process(COMMAND "${CLI}" run --db "${db}" --controller pd --duration 2.5
                        --write-config "${work}/experiment.json"
                OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run exited with ${rc}\n${err}")
endif()
file(READ "${work}/experiment.json" text)
string(REPLACE "\"forceLoop\": \"proportional\"" "\"forceLoop\": \"lead_lag\"" text "${text}")
file(WRITE "${work}/leadLag.json" "${text}")
foreach(i 2 3 4)
  execute_process(COMMAND "${CLI}" run --db "${db}" --config "${work}/leadLag.json"
                  OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${i} exited with ${rc}\n${err}")
  endif()
endforeach()
foreach(i 2 3)
  execute_process(COMMAND "${CLI}" export --db "${db}" ${i} --format csv --out "${work}/run${i}.csv"
                  OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export ${i} exited with ${rc}\n${err}")
  endif()
endforeach()

execute_process(COMMAND "${CLI}" diagnose --db "${db}" --on "${work}/run2.csv" "${work}/run3.csv"
                        --held-out 4 --effects transport_delay --fit-seconds 1 --jobs 2
                        --out "${work}/out"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "diagnose exited with ${rc}\n${out}\n${err}")
endif()
string(FIND "${err}" "diagnose: fitted transport_delay" at)
if(at EQUAL -1)
  message(FATAL_ERROR "no progress on stderr:\n${err}")
endif()
foreach(f diagnosis.json report.md augmented.toml candidates.png overlay_run2.png
          residual_run2.png spectrum_run2.png)
  if(NOT EXISTS "${work}/out/${f}")
    message(FATAL_ERROR "diagnose did not write ${f}")
  endif()
endforeach()
file(READ "${work}/out/diagnosis.json" json)
string(JSON schema GET "${json}" schema)
string(JSON kind GET "${json}" verdict kind)
string(JSON mode GET "${json}" heldOut mode)
string(JSON candidates LENGTH "${json}" candidates)
string(JSON first GET "${json}" candidates 0 name)
string(JSON confidence GET "${json}" verdict confidence)
if(NOT schema STREQUAL "rigbench-diagnosis/1" OR NOT kind STREQUAL "none"
   OR NOT mode STREQUAL "given" OR candidates LESS 3)
  message(FATAL_ERROR "diagnosis.json: schema ${schema}, verdict ${kind}, held out ${mode}, "
                      "${candidates} candidates\n${json}")
endif()

# The augmented model is a parameter file the simulated rig runs with.
execute_process(COMMAND "${CLI}" run --db "${work}/check.db" --params "${work}/out/augmented.toml"
                        --controller pd --duration 2.5
                OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "augmented.toml is not a usable parameter file (exit ${rc})\n${err}")
endif()

# A run whose metadata cannot be replayed: the experiment keys and the gains removed.
file(STRINGS "${work}/run2.csv" lines)
set(broken "")
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^# (law|forceLoop|gains):")
    string(APPEND broken "${line}\n")
  endif()
endforeach()
file(WRITE "${work}/broken.csv" "${broken}")
execute_process(COMMAND "${CLI}" diagnose --on "${work}/broken.csv" --held-out "${work}/run3.csv"
                        --out "${work}/refused"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "an unreplayable run: exit ${rc}, expected 2\n${err}")
endif()
foreach(expected "broken.csv" "'gains'")
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the refusal does not name ${expected}: ${err}")
  endif()
endforeach()
