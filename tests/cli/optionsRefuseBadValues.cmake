# Issue 12: options that were silently replaced or ignored are refused, naming the option.
#   --duration nan, --preload nan, --fa -1, --db "": CLI11's validation exit (105);
#   list --from garbage: bad input (2); an experiment file's backend is honoured, not replaced by
#   the simulator (a file asking for backend "nonesuch" is refused, exit 2).
set(work "${WORK}/cli-bad-options")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(db "${work}/runs.db")

function(expect_refusal code option)
  execute_process(COMMAND "${CLI}" ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL ${code})
    message(FATAL_ERROR "rigbench-cli ${ARGN}: exit ${rc}, expected ${code}\n${out}\n${err}")
  endif()
  string(FIND "${err}" "${option}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "rigbench-cli ${ARGN}: the refusal does not name ${option}:\n${err}")
  endif()
endfunction()

expect_refusal(105 "--duration" run --no-record --duration nan)
expect_refusal(105 "--duration" run --no-record --duration inf)
expect_refusal(105 "--preload" run --no-record --preload nan)
expect_refusal(105 "--fa" run --no-record --fa -1)
expect_refusal(105 "--inertia-estimate" run --no-record --inertia-estimate nan)
# An empty argument cannot pass through a CMake list (ARGN drops it): these two call directly.
foreach(command run list)
  execute_process(COMMAND "${CLI}" ${command} --db "" OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  string(FIND "${err}" "--db: must not be empty" at)
  if(NOT rc EQUAL 105 OR at EQUAL -1)
    message(FATAL_ERROR "rigbench-cli ${command} --db '': exit ${rc}, expected 105 naming --db\n${err}")
  endif()
endforeach()
expect_refusal(2 "--from 'garbage'" list --db "${db}" --from garbage)
expect_refusal(2 "--to 'yesterday'" list --db "${db}" --to yesterday)
expect_refusal(2 "nonesuch" run --no-record --config "${DATA}/bad/backendUnknown.json")
expect_refusal(2 "--config /dev/zero: not a regular file" run --no-record --config /dev/zero)
if(EXISTS "${db}")
  message(FATAL_ERROR "a refused command created the database ${db}")
endif()

# A good --from still lists (exit 0).
execute_process(COMMAND "${CLI}" list --db "${db}" --from 2026-12-01 OUTPUT_VARIABLE out
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "list --from 2026-12-01: exit ${rc}\n${err}")
endif()
