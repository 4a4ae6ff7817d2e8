# Issue 12: writes into a run database with damaged pages exited 0 (SQLite notices damaged pages
# only when a statement reads them). The writing commands check the file first: annotate and
# import exit 3 (database error), say it is damaged, and leave the file as it was.
set(work "${WORK}/cli-damaged-db")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
set(db "${work}/runs.db")

execute_process(COMMAND "${CLI}" import --db "${db}" "${DATA}/goodPd.csv"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import into a new database: exit ${rc}\n${err}")
endif()
file(SIZE "${db}" size)
math(EXPR pages "${size} / 4096")
if(pages LESS 6)
  message(FATAL_ERROR "expected a database of several pages, found ${size} bytes")
endif()
# Overwrite every page after the third with random bytes (page 1 keeps the header and schema).
math(EXPR damaged "${pages} - 3")
execute_process(COMMAND dd if=/dev/urandom "of=${db}" bs=4096 seek=3 "count=${damaged}"
                        conv=notrunc status=none RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dd failed (${rc})")
endif()
file(SHA256 "${db}" before)

foreach(command "annotate;--db;${db};1;--text;first write;--time;0.1"
                "annotate;--db;${db};1;--notes;second write"
                "import;--db;${db};${DATA}/goodPd.csv")
  execute_process(COMMAND "${CLI}" ${command} OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 3)
    message(FATAL_ERROR "rigbench-cli ${command} on a damaged database: exit ${rc}, expected 3\n"
                        "${out}\n${err}")
  endif()
  string(FIND "${err}" "the file is damaged" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "rigbench-cli ${command}: the message does not say the file is damaged:\n${err}")
  endif()
endforeach()
file(SHA256 "${db}" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "the refused writes changed the damaged database")
endif()
