# rigbench-cli reproduce --fit-targets: fits one number to one target with a tiny budget, writes
# the fitted file and a report with the fit section; bad --fit input is refused naming the option.
set(out "${WORK}/reproduceFit")
file(REMOVE_RECURSE "${out}")
execute_process(COMMAND "${CLI}" reproduce --out "${out}" --no-figures --no-baseline
                        --params "${RESOURCES}/rig-as-built.toml" --fit-targets A3
                        --fit actuator.asBuilt.loopDelay=0:0.0008 --fit-budget 3
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --fit-targets exited with ${rc}: ${err}")
endif()
if(NOT EXISTS "${out}/fitted.toml")
  message(FATAL_ERROR "no fitted.toml written")
endif()
file(READ "${out}/fitted.toml" fitted)
string(FIND "${fitted}" "loopDelay" at)
if(at EQUAL -1)
  message(FATAL_ERROR "fitted.toml lacks the fitted key")
endif()
file(READ "${out}/report.md" report)
foreach(required "## Target fit" "actuator.asBuilt.loopDelay" "Fitted to 1 targets (A3)")
  string(FIND "${report}" "${required}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "report.md lacks '${required}'")
  endif()
endforeach()
execute_process(COMMAND "${CLI}" reproduce --out "${out}/bad" --no-figures --fit-targets A3
                        --fit actuator.asBuilt.loopDelay=0.001:0
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--fit actuator.asBuilt.loopDelay=0.001:0: needs finite low < high")
  message(FATAL_ERROR "a reversed range was not refused clearly (${rc}): ${err}")
endif()
execute_process(COMMAND "${CLI}" reproduce --out "${out}/bad" --no-figures --fit-targets A99
                        --params "${RESOURCES}/rig-as-built.toml" --fit actuator.asBuilt.loopDelay=0:0.001
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "unknown target A99")
  message(FATAL_ERROR "an unknown target was not refused clearly (${rc}): ${err}")
endif()
