# rigbench-cli run refuses a design whose sampled loop fails the design check (PD with
# Kp = 1e8: unstable at 1 kHz, crossover 3.2 x pi/T) with exit 7 and the reason, recording
# nothing; --override-design-check runs it, the supervisor trips the limit cycle
# (force_saturation, exit 6), and the stored run carries the override in its configuration and
# as an event.
set(work "${WORK}/cli-design-check")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(db "${work}/runs.db")
file(WRITE "${work}/kp1e8.json"
     "{\"schema\": \"rigbench-experiment/1\", \"law\": {\"controller\": {\"kind\": \"pd\", \"pd\": {\"kp\": 1e8}}}}")

execute_process(COMMAND "${CLI}" run --db "${db}" --config "${work}/kp1e8.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 7)
  message(FATAL_ERROR "a failing design: exit ${rc}, expected 7\n${out}\n${err}")
endif()
foreach(expected "outcome      refused" "the design check failed: PD (Kp = 1e+08"
                 "is unstable" "x pi/T, beyond the 0.2 x pi/T = 628 rad/s" "--override-design-check")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the refusal lacks '${expected}':\n${out}")
  endif()
endforeach()
if(EXISTS "${db}")
  execute_process(COMMAND "${CLI}" list --db "${db}" --json OUTPUT_VARIABLE list)
  string(JSON count LENGTH "${list}")
  if(NOT count EQUAL 0)
    message(FATAL_ERROR "a refused design recorded ${count} run(s)")
  endif()
endif()

execute_process(COMMAND "${CLI}" run --db "${db}" --config "${work}/kp1e8.json" --override-design-check
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 6)
  message(FATAL_ERROR "the overridden design: exit ${rc}, expected 6 (tripped)\n${out}\n${err}")
endif()
foreach(expected "outcome      tripped: force_saturation" "design check overridden by the operator")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the overridden run lacks '${expected}':\n${out}")
  endif()
endforeach()
execute_process(COMMAND "${CLI}" show --db "${db}" 1 --json OUTPUT_VARIABLE show RESULT_VARIABLE rc)
string(JSON override GET "${show}" config overrideDesignCheck)
string(JSON event GET "${show}" events 0 text)
if(NOT override STREQUAL "ON" AND NOT override STREQUAL "true")
  message(FATAL_ERROR "the stored configuration does not say overridden: ${override}")
endif()
string(FIND "${event}" "design check overridden by the operator" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the run's first event is not the override: ${event}")
endif()
