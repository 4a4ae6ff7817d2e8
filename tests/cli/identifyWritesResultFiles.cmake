# rigbench-cli identify actuator|joint|sensors --out DIR writes the response CSVs, the ARX
# coefficients as JSON and the sensor calibration with uncertainties; a bad subject exits non-zero.
set(out "${WORK}/identify")
file(REMOVE_RECURSE "${out}")
foreach(what actuator joint sensors)
  execute_process(COMMAND "${CLI}" identify ${what} --out "${out}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE stdout ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "identify ${what} exited with ${rc}: ${err}")
  endif()
endforeach()
foreach(f actuator_arx.json actuator_summary.json actuator_response.csv actuator_h1.csv
          forceloop_response.csv joint_response.csv joint_summary.json sensors.json)
  if(NOT EXISTS "${out}/${f}")
    message(FATAL_ERROR "identify wrote no ${f}")
  endif()
endforeach()
# ARX: na + nb coefficients, and a held-out fit.
file(READ "${out}/actuator_arx.json" arx)
string(JSON na GET "${arx}" na)
string(JSON nb GET "${arx}" nb)
string(JSON la LENGTH "${arx}" a)
string(JSON lb LENGTH "${arx}" b)
if(NOT la EQUAL na OR NOT lb EQUAL nb)
  message(FATAL_ERROR "actuator_arx.json: na ${na} with ${la} a's, nb ${nb} with ${lb} b's")
endif()
string(JSON fit GET "${arx}" fit_percent_validation)
if(fit LESS 80)
  message(FATAL_ERROR "ARX held-out fit ${fit} % below 80 %")
endif()
# CSV headers.
file(STRINGS "${out}/joint_response.csv" lines LIMIT_COUNT 1)
if(NOT lines STREQUAL "frequency_hz,gain_db,phase_deg,coherence,ideal_db,ideal_deg")
  message(FATAL_ERROR "joint_response.csv header: ${lines}")
endif()
# Sensors: each value within 3 uncertainties (+1 % for k_s, whose test loads the cell) of the
# simulated rig's truth.
file(READ "${out}/sensors.json" s)
foreach(key lvdt_gain lvdt_offset load_cell_offset load_cell_stiffness valve_current_trim)
  string(JSON v GET "${s}" ${key} value)
  string(JSON u GET "${s}" ${key} uncertainty)
  string(JSON t GET "${s}" truth ${key})
  # CMake has no floating-point math: compare with awk.
  execute_process(COMMAND awk "BEGIN { d = ${v} - (${t}); if (d < 0) d = -d; exit !(d <= 3 * ${u} + 0.01 * (${t} < 0 ? -(${t}) : ${t}) * (\"${key}\" == \"load_cell_stiffness\")) }"
                  RESULT_VARIABLE bad)
  if(NOT bad EQUAL 0)
    message(FATAL_ERROR "sensors.json ${key} = ${v} +- ${u}, truth ${t}")
  endif()
endforeach()
execute_process(COMMAND "${CLI}" identify wheel RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "identify wheel succeeded")
endif()
