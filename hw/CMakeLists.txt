# hw: the real-time runtime. The control thread (absolute deadlines, jitter statistics), the
# safety supervisor, the telemetry fan-out and experiments (configuration, JSON, results).
find_package(Threads REQUIRED)
file(GLOB _hw_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# The Comedi DAQ card (libcomedi-dev): without it the Comedi device is not built and
# hw::makeComediRig reports "built without comedilib"; the rest of the backend still builds.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COMEDILIB QUIET IMPORTED_TARGET comedilib)
endif()
if(NOT COMEDILIB_FOUND)
  list(FILTER _hw_sources EXCLUDE REGEX "/comediDevice\\.cpp$")
  message(STATUS "hw: comedilib not found, building without the Comedi DAQ device")
endif()
add_library(rigbench_hw STATIC ${_hw_sources})
rigbench_target(rigbench_hw)
rigbench_conversion_warnings(rigbench_hw)
target_link_libraries(rigbench_hw PUBLIC rigbench_core Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
if(COMEDILIB_FOUND)
  target_link_libraries(rigbench_hw PRIVATE PkgConfig::COMEDILIB)
  target_compile_definitions(rigbench_hw PRIVATE RIGBENCH_HAVE_COMEDI)
endif()
