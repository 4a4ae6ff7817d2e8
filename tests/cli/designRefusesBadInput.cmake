# A negative inertia is refused with exit code 2 and a message naming the option.
execute_process(COMMAND "${CLI}" design --inertia -0.5
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "rigbench-cli design --inertia -0.5 succeeded; expected a refusal")
endif()
string(FIND "${err}" "--inertia" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the refusal does not name --inertia: ${err}")
endif()
# An unstable robust pole is refused by the design, with the field in the message.
execute_process(COMMAND "${CLI}" design --pid-robust-pole 3
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "--pid-robust-pole 3: exit code ${rc}, expected 2 (${err})")
endif()
string(FIND "${err}" "robustPoles" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the refusal does not name the robust poles: ${err}")
endif()
