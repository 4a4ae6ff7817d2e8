# app: the command line, the workbench window and the session layer they share.

# session: runs an experiment on a backend and records it (hw + sim + db meet here).
file(GLOB RIGBENCH_SESSION_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp")
add_library(rigbench_session STATIC ${RIGBENCH_SESSION_SOURCES})
rigbench_target(rigbench_session)
target_link_libraries(rigbench_session PUBLIC rigbench_hw rigbench_sim rigbench_db)
# The generated rigbench/buildRevision.h (cmake/RigBenchVersion.cmake), read by one source file.
target_include_directories(rigbench_session PRIVATE "${RIGBENCH_VERSION_HEADER_DIR}")

# The diagnosis report (diagnosis.json, report.md and figures) of `rigbench-cli diagnose`, a
# library so that the workbench's diagnosis panel writes the same JSON.
add_library(rigbench_diagnose_report STATIC "${CMAKE_CURRENT_SOURCE_DIR}/cli/diagnoseReport.cpp"
            "${CMAKE_CURRENT_SOURCE_DIR}/cli/textFormat.cpp")
rigbench_target(rigbench_diagnose_report)
target_link_libraries(rigbench_diagnose_report PUBLIC rigbench_sim_diagnosis rigbench_widgets
                      rigbench_core nlohmann_json::nlohmann_json)

# rigbench-cli: the headless face of the workbench.
file(GLOB RIGBENCH_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
list(FILTER RIGBENCH_CLI_SOURCES EXCLUDE REGEX "/cli/(diagnoseReport|textFormat)\\.cpp$")
add_executable(rigbench-cli ${RIGBENCH_CLI_SOURCES})
rigbench_target(rigbench-cli)
target_link_libraries(rigbench-cli PRIVATE rigbench_core rigbench_session rigbench_widgets
                      rigbench_sim_diagnosis rigbench_diagnose_report CLI11::CLI11
                      nlohmann_json::nlohmann_json)

# app/gui: the workbench. Its main window is the library rigbench_app (so that tests/app can
# drive it); `rigbench` is main.cpp on top.
file(GLOB RIGBENCH_GUI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/gui/*.h")
list(FILTER RIGBENCH_GUI_SOURCES EXCLUDE REGEX "/gui/main\\.cpp$")
if(RIGBENCH_GUI_SOURCES AND TARGET rigbench_widgets AND TARGET rigbench_sim AND TARGET rigbench_hw
   AND TARGET rigbench_db)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
  add_library(rigbench_app STATIC ${RIGBENCH_GUI_SOURCES})
  set_target_properties(rigbench_app PROPERTIES AUTOMOC ON)
  rigbench_target(rigbench_app)
  target_link_libraries(rigbench_app PUBLIC rigbench_session rigbench_widgets rigbench_hw
                        rigbench_sim rigbench_db rigbench_sim_diagnosis rigbench_diagnose_report
                        Qt5::Widgets)
  add_executable(rigbench gui/main.cpp)
  rigbench_target(rigbench)
  target_link_libraries(rigbench PRIVATE rigbench_app)
endif()

# rig-emulator: the rig's controller card on the network (docs/protocol.md). Its logic is the
# library rigbench_emulator, so that tests can run an emulator in-process.
if(TARGET rigbench_sim AND TARGET rigbench_hw)
  add_library(rigbench_emulator STATIC "${CMAKE_CURRENT_SOURCE_DIR}/emulator/rigEmulator.cpp")
  rigbench_target(rigbench_emulator)
  target_link_libraries(rigbench_emulator PUBLIC rigbench_hw rigbench_sim)
  add_executable(rig-emulator "${CMAKE_CURRENT_SOURCE_DIR}/emulator/main.cpp")
  rigbench_target(rig-emulator)
  # rigbench_session for app::loadRigModel (the rig file read once, as the CLI and the workbench).
  target_link_libraries(rig-emulator PRIVATE rigbench_emulator rigbench_session CLI11::CLI11)
endif()
