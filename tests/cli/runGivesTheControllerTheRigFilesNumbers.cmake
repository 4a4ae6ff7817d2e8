# One parameter source: rigbench-cli run reads --params once, and the controller is built with the
# file's numbers (geometry, stall forces, load cells, design-check inertia) as the simulator is.
# Before, the controller kept the compiled-in Table 3.1 geometry, 900 / -700 N and 0.71 kg m^2
# whatever the file said. An experiment file's own values still win over the rig's.
set(work "${WORK}/cli-run-rig-numbers")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")

file(READ "${RESOURCES}/rig.toml" rig)
foreach(pair "k1 = 0.2230|k1 = 0.2240" "inertia = 0.71|inertia = 0.75"
             "max_push_force = 900.0|max_push_force = 880.0"
             "sensorStiffness = 3.7592e6|sensorStiffness = 3.8e6")
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  string(FIND "${rig}" "${from}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "rig.toml has no '${from}'")
  endif()
  string(REPLACE "${from}" "${to}" rig "${rig}")
endforeach()
file(WRITE "${work}/rig-b.toml" "${rig}")

function(expect_number text label expected)
  string(JSON value GET "${text}" ${ARGN})
  if(NOT value EQUAL expected)
    message(FATAL_ERROR "${label} is ${value}, the rig file says ${expected}")
  endif()
endfunction()

execute_process(COMMAND "${CLI}" run --no-record --params "${work}/rig-b.toml" --duration 2.5
                        --write-config "${work}/effective.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the run on rig-b.toml exited with ${rc}\n${out}\n${err}")
endif()
if(NOT out MATCHES "outcome      completed")
  message(FATAL_ERROR "the run on rig-b.toml did not complete:\n${out}\n${err}")
endif()
file(READ "${work}/effective.json" text)
expect_number("${text}" "law.geometry.k1" 0.224 law geometry k1)
expect_number("${text}" "law.forceClip.maxPushForce" 880 law forceClip maxPushForce)
expect_number("${text}" "law.velocityEstimator.loadCellStiffness[0]" 3800000
              law velocityEstimator loadCellStiffness 0)
expect_number("${text}" "checks.plantInertia" 0.75 checks plantInertia)

# An experiment file that states a geometry keeps it; what it leaves out comes from the rig.
string(JSON text REMOVE "${text}" checks)
string(JSON text SET "${text}" law geometry k1 0.2235)
file(WRITE "${work}/partial.json" "${text}")
execute_process(COMMAND "${CLI}" run --no-record --params "${work}/rig-b.toml"
                        --config "${work}/partial.json" --write-config "${work}/partial-effective.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the run of partial.json exited with ${rc}\n${out}\n${err}")
endif()
file(READ "${work}/partial-effective.json" text)
expect_number("${text}" "law.geometry.k1 of the experiment file" 0.2235 law geometry k1)
expect_number("${text}" "checks.plantInertia" 0.75 checks plantInertia)

# A rig file that cannot be used refuses the run, naming the file, on every backend.
execute_process(COMMAND "${CLI}" run --no-record --backend emulator --params "${work}/absent.toml"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 2 OR NOT err MATCHES "absent.toml")
  message(FATAL_ERROR "a missing rig file: exit ${rc} (expected 2 naming the file)\n${err}")
endif()

# The move is checked against the rig file's actuators at arm, as the workbench's designer
# checks it: 0.3 rad at 2 Hz asks the pistons for more than rig-b.toml's 0.035 m/s. Refused,
# exit 7, with the reason; before, the command line ran what the workbench refused.
file(READ "${work}/effective.json" text)
string(JSON text SET "${text}" trajectory
       "{\"kind\": \"sinusoid\", \"offset\": 0.3, \"amplitude\": 0.3, \"frequencyHz\": 2.0, \"phase\": 0.0, \"duration\": 2.0}")
file(WRITE "${work}/fast.json" "${text}")
execute_process(COMMAND "${CLI}" run --no-record --params "${work}/rig-b.toml"
                        --config "${work}/fast.json"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 7 OR NOT out MATCHES "arm refused: the trajectory is infeasible on the rig of")
  message(FATAL_ERROR "a move beyond the actuators: exit ${rc} (expected 7, refused)\n${out}\n${err}")
endif()
