# The command line end to end: its JSON must carry oracle-values.md's numbers (X3, X4, X7).
if(TARGET rigbench-cli)
  add_test(NAME Cli.DesignJsonMatchesOracleValues
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/designJsonMatchesOracle.cmake")
  add_test(NAME Cli.DesignRefusesANegativeInertiaWithExitCode2
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/designRefusesBadInput.cmake")
endif()
if(TARGET rigbench-cli AND TARGET rigbench_db)
  add_test(NAME Cli.DatabaseCommandsImportExportAnnotateDelete
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/../data/db -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/databaseCommandsRoundTrip.cmake")
  add_test(NAME Cli.WritesIntoADamagedDatabaseExit3AndLeaveItAsItWas
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/../data/db -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/damagedDatabaseRefusesWrites.cmake")
endif()
if(TARGET rigbench-cli AND TARGET rigbench_sim AND TARGET rigbench_widgets)
  add_test(NAME Cli.ReproduceWritesReportResultsAndFigures
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/reproduceWritesReport.cmake")
  set_tests_properties(Cli.ReproduceWritesReportResultsAndFigures PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600 LABELS "long")
  # The as-built set (docs/model.md section 7): its misses and its count, asserted by value.
  add_test(NAME Cli.ReproduceAsBuiltKeepsEveryNominalPassAndReportsBothSideBySide
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DRESOURCES=${CMAKE_SOURCE_DIR}/resources "-DAS_BUILT_MISSES=A11;J4;J5;J7;J8"
                   -DAS_BUILT_PASSED=24 "-DAS_BUILT_VALUES=A10=6.9:7.3;A11=0.0025:0.0027;A12=11.5:12.1;A13=0.093:0.097"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/reproduceAsBuilt.cmake")
  set_tests_properties(Cli.ReproduceAsBuiltKeepsEveryNominalPassAndReportsBothSideBySide PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600 LABELS "long")
  add_test(NAME Cli.ReproduceFitTargetsWritesTheFittedFileAndRefusesBadInput
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DRESOURCES=${CMAKE_SOURCE_DIR}/resources
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/reproduceFit.cmake")
  set_tests_properties(Cli.ReproduceFitTargetsWritesTheFittedFileAndRefusesBadInput PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600 LABELS "long")
endif()
if(TARGET rigbench-cli AND TARGET rigbench_sim)
  add_test(NAME Cli.IdentifyWritesResponsesArxCoefficientsAndSensorCalibration
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/identifyWritesResultFiles.cmake")
  set_tests_properties(Cli.IdentifyWritesResponsesArxCoefficientsAndSensorCalibration PROPERTIES
                       TIMEOUT 120)
endif()
if(TARGET rigbench-cli AND TARGET rigbench_session)
  add_test(NAME Cli.RunIsStampedWithTheSourceRevisionAndRunsWithTheCalibrationInUse
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DREVISION=${RIGBENCH_SOURCE_REVISION}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/runStampedWithRevisionAndCalibration.cmake")
  set_tests_properties(Cli.RunIsStampedWithTheSourceRevisionAndRunsWithTheCalibrationInUse
                       PROPERTIES TIMEOUT 180)
  add_test(NAME Cli.RunRecordsASimulatedExperimentAndRefusesABrokenConfig
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/runRecordsAnExperiment.cmake")
  add_test(NAME Cli.OptionsRefuseNanNegativeEmptyAndUnparsableValuesNamingTheOption
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/../data/experiment
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/optionsRefuseBadValues.cmake")
  add_test(NAME Cli.RunRefusesAFailingDesignUnlessOverriddenAndRecordsTheOverride
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/runRefusesAFailingDesign.cmake")
  add_test(NAME Cli.RunUsesTheStandardConditionsAndStartsAtTheTrajectoryStart
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/runStartsAtTheTrajectoryStart.cmake")
  add_test(NAME Cli.RunGivesTheControllerTheRigFilesNumbers
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -DRESOURCES=${CMAKE_SOURCE_DIR}/resources
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/runGivesTheControllerTheRigFilesNumbers.cmake")
  add_test(NAME Cli.CalibrateKinematicsStoresUsesComparesAndExportsCalibrations
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/calibrationCommands.cmake")
  add_test(NAME Cli.IdentifyRecordedStoresModelsAndExportsCsvAndArx
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/identifyRecordedStoresAndExports.cmake")
  set_tests_properties(Cli.IdentifyRecordedStoresModelsAndExportsCsvAndArx PROPERTIES TIMEOUT 120)
endif()
# One default-path rule: RIGBENCH_PARAMETERS honoured by every command that reads the rig file
# (and by the rig-emulator, where it is built).
if(TARGET rigbench-cli AND TARGET rigbench_session)
  if(TARGET rig-emulator)
    set(_emulator_arg -DEMULATOR=$<TARGET_FILE:rig-emulator>)
  else()
    set(_emulator_arg "")
  endif()
  add_test(NAME Cli.EveryCommandHonoursRigbenchParameters
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> ${_emulator_arg}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR} -DRESOURCES=${CMAKE_SOURCE_DIR}/resources
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/everyCommandHonoursRigbenchParameters.cmake")
  set_tests_properties(Cli.EveryCommandHonoursRigbenchParameters PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)
endif()
# End to end over loopback with the real rig-emulator (started by withEmulator.sh on a port the
# kernel picks, so these run in parallel; the helper never leaves an emulator running).
if(TARGET rigbench-cli AND TARGET rigbench_session AND TARGET rig-emulator)
  foreach(script emulatorRunRecordsAnExperiment emulatorRunCountsInjectedFaults
                 killedEmulatorTripsTheWatchdog emulatorIdentifyJointRecordsARun)
    add_test(NAME Cli.${script}
             COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                     -DEMULATOR=$<TARGET_FILE:rig-emulator>
                     -DHELPER=${CMAKE_CURRENT_SOURCE_DIR}/withEmulator.sh
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/${script}.cmake")
    set_tests_properties(Cli.${script} PROPERTIES TIMEOUT 120)
  endforeach()
  # A 12 s chirp on the wall clock (18 s in all).
  set_tests_properties(Cli.emulatorIdentifyJointRecordsARun PROPERTIES LABELS "long")
endif()
# The sim-to-real diagnosis end to end (docs/diagnosis.md): three short simulated runs.
if(TARGET rigbench-cli AND TARGET rigbench_sim_diagnosis)
  add_test(NAME Cli.DiagnoseWritesVerdictReportAndAugmentedModel
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/diagnoseWritesVerdictReportAndModel.cmake")
  set_tests_properties(Cli.DiagnoseWritesVerdictReportAndAugmentedModel PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
endif()
# The blind suite's seeded subset through `rigbench-cli diagnose` (issue 11), once the diagnose
# command exists.
if(TARGET rigbench-cli AND TARGET rigbench-blind-generate
   AND EXISTS "${PROJECT_SOURCE_DIR}/app/cli/diagnoseCommand.cpp")
  add_test(NAME Cli.BlindSuiteSubsetVerdictsMatchTheHiddenTruth
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rigbench-cli>
                   -DGENERATE=$<TARGET_FILE:rigbench-blind-generate>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/blindSuiteDiagnose.cmake")
  set_tests_properties(Cli.BlindSuiteSubsetVerdictsMatchTheHiddenTruth PROPERTIES
                       TIMEOUT 900 LABELS "long")
endif()
