find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per folder of tests/; one test file per unit inside it.
#   rigbench_test_suite(<exe> <folder under tests/> <libraries...> [EXTRA <sources...>])
function(rigbench_test_suite name folder)
  cmake_parse_arguments(ARG "" "" "EXTRA" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*Test.cpp")
  if(NOT _sources)
    return()
  endif()
  add_executable(${name} ${_sources} ${ARG_EXTRA})
  target_link_libraries(${name} PRIVATE rigbench_warnings ${ARG_UNPARSED_ARGUMENTS}
                        GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE
    RIGBENCH_SHARED_DIR="${RIGBENCH_SHARED_DIR}"
    RIGBENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

# core: one suite per part, linked against that part only.
file(GLOB _core_parts LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/core"
     "${CMAKE_CURRENT_SOURCE_DIR}/core/*")
foreach(part ${_core_parts})
  if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/core/${part}" AND TARGET rigbench_core_${part})
    rigbench_test_suite(core_${part}_tests core/${part} rigbench_core_${part})
  endif()
endforeach()

# Allocation-free proofs: a test-only global operator new that counts, in its own executable,
# linked against every layer that has real-time code.
set(_realtime_libs rigbench_core)
foreach(layer sim hw db)
  if(TARGET rigbench_${layer})
    list(APPEND _realtime_libs rigbench_${layer})
  endif()
endforeach()
rigbench_test_suite(realtime_tests realtime ${_realtime_libs} EXTRA support/allocationCounter.cpp)
# Eigen's run-time heap check in the tests' own translation units (the Eigen code they
# instantiate): AllocationCounter forbids Eigen heap use while it counts, and with assertions on
# (the sanitizer build) such an allocation stops at its line. The libraries are not rebuilt with
# it (that would make every build tree cold); their Eigen heap use is caught by the malloc hook.
if(TARGET realtime_tests)
  target_compile_definitions(realtime_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()

foreach(layer sim hw db widgets app)
  if(TARGET rigbench_${layer})
    rigbench_test_suite(${layer}_tests ${layer} rigbench_${layer})
  endif()
endforeach()
# diagnosis: the blind suite of the sim-to-real diagnosis (and the diagnosis engine's tests, with
# its library, when present).
set(_diagnosis_libs "")
foreach(lib rigbench_blind_suite rigbench_sim_diagnosis rigbench_core_diagnosis)
  if(TARGET ${lib})
    list(APPEND _diagnosis_libs ${lib})
  endif()
endforeach()
if(_diagnosis_libs)
  rigbench_test_suite(diagnosis_tests diagnosis ${_diagnosis_libs})
endif()
# The rig-emulator's card logic (app/emulator), in-process against hw::NetworkedRig.
if(TARGET rigbench_emulator)
  rigbench_test_suite(emulator_tests emulator rigbench_emulator)
endif()

# Widget tests write their screenshots (QWidget::grab) under the build tree, to be looked at.
if(TARGET widgets_tests)
  target_compile_definitions(widgets_tests PRIVATE
    RIGBENCH_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/screenshots")
endif()

# Fuzz targets (tests/fuzz/<parser>Fuzz.cpp, one LLVMFuzzerTestOneInput each). Every build has a
# corpus replayer per target, and ctest runs the parser's corpus of bad files through it (under
# the sanitizers in the sanitize build). With -DRIGBENCH_FUZZ=ON (clang) the libFuzzer binary
# <name>_fuzz is built too; scripts/fuzz.sh runs each for a bounded time.
#   rigbench_fuzz_target(<name> <corpus dir under tests/data> <libraries...>)
function(rigbench_fuzz_target name corpus)
  add_executable(${name}_replay fuzz/${name}Fuzz.cpp fuzz/corpusReplayMain.cpp)
  target_link_libraries(${name}_replay PRIVATE rigbench_warnings ${ARGN})
  add_test(NAME Fuzz.${name}ReplaysItsCorpus
           COMMAND ${name}_replay "${CMAKE_CURRENT_SOURCE_DIR}/data/${corpus}")
  set_tests_properties(Fuzz.${name}ReplaysItsCorpus PROPERTIES LABELS fuzz)
  if(RIGBENCH_FUZZ)
    add_executable(${name}_fuzz fuzz/${name}Fuzz.cpp)
    target_link_libraries(${name}_fuzz PRIVATE rigbench_warnings ${ARGN})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()
if(TARGET rigbench_db)
  rigbench_fuzz_target(rigLogCsv db rigbench_db)
endif()
if(TARGET rigbench_sim)
  rigbench_fuzz_target(rigFile params rigbench_sim)
endif()
if(TARGET rigbench_hw)
  rigbench_fuzz_target(experimentJson experiment rigbench_hw)
  rigbench_fuzz_target(rigLinkPacket link rigbench_hw)
endif()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt")
  add_subdirectory(cli)
endif()

# Item models are checked with QAbstractItemModelTester (QtTest); the app tests take screenshots.
if(TARGET widgets_tests OR TARGET app_tests)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
endif()
if(TARGET widgets_tests)
  target_link_libraries(widgets_tests PRIVATE Qt5::Test)
endif()
if(TARGET app_tests)
  target_link_libraries(app_tests PRIVATE Qt5::Test)
  target_compile_definitions(app_tests PRIVATE
    RIGBENCH_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/screenshots")
endif()
# The workbench's move to start is tried end to end on a rig-emulator run in-process, its arm at
# rest away from the trajectory's start.
if(TARGET app_tests AND TARGET rigbench_emulator)
  target_link_libraries(app_tests PRIVATE rigbench_emulator)
  target_compile_definitions(app_tests PRIVATE RIGBENCH_TEST_EMULATOR=1)
endif()

# hw_tests compare the runtime on the simulated backend with the offline simulator
# (tests/hw/lockstepMatchesOfflineTest.cpp), so they link the sim layer too.
if(TARGET hw_tests AND TARGET rigbench_sim)
  target_link_libraries(hw_tests PRIVATE rigbench_sim)
endif()
# The calibration's derivative test checks against Ceres' automatic differentiation.
if(TARGET core_calibration_tests)
  find_package(Ceres REQUIRED)
  target_link_libraries(core_calibration_tests PRIVATE Ceres::ceres)
endif()
# session: experiments and procedures run on a backend and recorded (app/session).
if(TARGET rigbench_session)
  rigbench_test_suite(session_tests session rigbench_session)
endif()
# session procedures on an in-process rig-emulator (the rig link with its command modes).
if(TARGET session_tests AND TARGET rigbench_emulator)
  target_link_libraries(session_tests PRIVATE rigbench_emulator)
endif()
