# hw: the real-time runtime. The control thread (absolute deadlines, jitter statistics), the
# safety supervisor, the telemetry fan-out and experiments (configuration, JSON, results).
find_package(Threads REQUIRED)
file(GLOB _hw_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(rigbench_hw STATIC ${_hw_sources})
rigbench_target(rigbench_hw)
target_link_libraries(rigbench_hw PUBLIC rigbench_core Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json)
