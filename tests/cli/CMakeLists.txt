# The command line end to end: its JSON must carry oracle-values.md's numbers (X3, X4, X7).
if(TARGET rigbench-cli)
  add_test(NAME Cli.DesignJsonMatchesOracleValues
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/designJsonMatchesOracle.cmake")
  add_test(NAME Cli.DesignRefusesANegativeInertiaWithExitCode2
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/designRefusesBadInput.cmake")
endif()
