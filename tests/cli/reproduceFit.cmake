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
# --fit-trim: the fitted file carries the rest trim of its own parameters. A copy of the as-built
# set with a published-model trim (-0.1673 A) comes back with the trim of its 2.55e-5 m underlap
# (restCurrentOffset, -0.16820 A; tests/sim/asBuiltEffectsTest).
file(READ "${RESOURCES}/rig-as-built.toml" asbuilt)
string(REGEX REPLACE "currentOffset = [-0-9.]+" "currentOffset = -0.1673" untrimmed "${asbuilt}")
file(WRITE "${out}/untrimmed.toml" "${untrimmed}")
execute_process(COMMAND "${CLI}" reproduce --out "${out}/trim" --no-figures --no-baseline
                        --params "${out}/untrimmed.toml" --fit-targets A3 --fit-trim
                        --fit actuator.asBuilt.loopDelay=0:0.0008 --fit-budget 2
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce --fit-trim exited with ${rc}: ${err}")
endif()
file(READ "${out}/trim/fitted.toml" fitted)
if(NOT fitted MATCHES "currentOffset = -0.16(82|819)[0-9]*\n")
  message(FATAL_ERROR "--fit-trim did not write the rest trim -0.1682x A: ${fitted}")
endif()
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
