# app: the command line (and, later, the main window).
file(GLOB RIGBENCH_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
if(RIGBENCH_CLI_SOURCES)
  add_executable(rigbench-cli ${RIGBENCH_CLI_SOURCES})
  rigbench_target(rigbench-cli)
  target_link_libraries(rigbench-cli PRIVATE rigbench_core CLI11::CLI11 nlohmann_json::nlohmann_json)
  foreach(layer sim hw db widgets)
    if(TARGET rigbench_${layer})
      target_link_libraries(rigbench-cli PRIVATE rigbench_${layer})
    endif()
  endforeach()
endif()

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
  target_link_libraries(rigbench_app PUBLIC rigbench_widgets rigbench_hw rigbench_sim rigbench_db
                        Qt5::Widgets)
  add_executable(rigbench gui/main.cpp)
  rigbench_target(rigbench)
  target_link_libraries(rigbench PRIVATE rigbench_app)
endif()
