# rigbench-cli identify joint --backend emulator: the chirp runs on the wall clock against a real
# rig-emulator over loopback, is recorded with backend emulator (missed frames bridged), and the
# response is fitted and saved.
set(work "${WORK}/cli-emulator-identify")
file(REMOVE_RECURSE "${work}")
set(db "${work}/runs.db")
execute_process(COMMAND bash "${HELPER}" "${work}" 0 "${EMULATOR}" --seed 3 --
                        "${CLI}" identify joint --backend emulator --rig-address @ADDRESS@
                        --db "${db}" --duration 12 --save
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "identify joint on the emulator exited with ${rc}\n${out}\n${err}")
endif()
foreach(expected "on emulator, run 1" "phase margin: measured" "saved as calibration 1 for rig 'emulator'")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "identify joint on the emulator lacks '${expected}':\n${out}")
  endif()
endforeach()
