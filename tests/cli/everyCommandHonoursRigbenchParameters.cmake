# One default-path rule (app::rigFilePath: --params, else RIGBENCH_PARAMETERS, else
# resources/rig.toml), honoured by every command that reads the rig file. A table of commands, each
# run with RIGBENCH_PARAMETERS naming a file that is not there: each must refuse naming that file
# (none may fall back to the shipped rig.toml). Then the same variable naming a good file of other
# numbers: `design` designs for that file's inertia (0.75 kg m^2, shipped 0.71). Every command
# fails at its first step, so the whole table takes well under 2 s.
set(work "${WORK}/cli-rigbench-parameters")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(missing "${work}/no-such-rig-from-the-environment.toml")
set(ENV{RIGBENCH_PARAMETERS} "${missing}")

# name|program|arguments (program: cli or emulator; arguments separated by spaces)
set(table
  "run|cli|run --no-record --duration 0.1"
  "calibrate kinematics|cli|calibrate kinematics --db ${work}/runs.db"
  "calibrate sensors|cli|calibrate sensors --db ${work}/runs.db"
  "identify actuator|cli|identify actuator"
  "identify joint|cli|identify joint"
  "identify sensors|cli|identify sensors"
  "identify force-loop|cli|identify force-loop --db ${work}/runs.db"
  "identify joint --db|cli|identify joint --db ${work}/runs.db"
  "diagnose|cli|diagnose --on ${work}/none.csv --out ${work}/diagnose"
  "reproduce|cli|reproduce --out ${work}/reproduce --no-figures"
  "design|cli|design")
if(DEFINED EMULATOR)
  list(APPEND table "rig-emulator|emulator|--port 0")
endif()

foreach(row IN LISTS table)
  string(REPLACE "|" ";" row "${row}")
  list(GET row 0 name)
  list(GET row 1 program)
  list(GET row 2 arguments)
  separate_arguments(arguments UNIX_COMMAND "${arguments}")
  if(program STREQUAL "emulator")
    set(program "${EMULATOR}")
  else()
    set(program "${CLI}")
  endif()
  # A command that ignored the variable would read the shipped file and go on (the emulator
  # would listen for ever): the timeout ends it, and the check below fails.
  execute_process(COMMAND "${program}" ${arguments} OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc TIMEOUT 20)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit 0 with RIGBENCH_PARAMETERS=${missing}\n${out}\n${err}")
  endif()
  string(FIND "${err}" "${missing}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name} (exit ${rc}) does not name RIGBENCH_PARAMETERS' file "
                        "${missing}:\n${out}\n${err}")
  endif()
  message(STATUS "${name}: refused naming the file (exit ${rc})")
endforeach()

# The variable naming a file that can be used: its numbers are the ones used.
file(READ "${RESOURCES}/rig.toml" rig)
string(FIND "${rig}" "inertia = 0.71" at)
if(at EQUAL -1)
  message(FATAL_ERROR "rig.toml has no 'inertia = 0.71'")
endif()
string(REPLACE "inertia = 0.71" "inertia = 0.75" rig "${rig}")
file(WRITE "${work}/rig-b.toml" "${rig}")
set(ENV{RIGBENCH_PARAMETERS} "${work}/rig-b.toml")
execute_process(COMMAND "${CLI}" design --json OUTPUT_VARIABLE out ERROR_VARIABLE err
                RESULT_VARIABLE rc TIMEOUT 20)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "design with RIGBENCH_PARAMETERS=rig-b.toml exited with ${rc}\n${err}")
endif()
string(JSON inertia GET "${out}" inertia)
if(NOT inertia EQUAL 0.75)
  message(FATAL_ERROR "design used inertia ${inertia}; RIGBENCH_PARAMETERS' file says 0.75")
endif()
