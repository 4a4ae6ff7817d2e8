# sim: the simulated rig. Depends on core only (plus Boost.Odeint headers and toml++).
find_package(Boost 1.74 REQUIRED)
file(GLOB _sim_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(rigbench_sim STATIC ${_sim_sources})
rigbench_target(rigbench_sim)
target_link_libraries(rigbench_sim PUBLIC rigbench_core Boost::headers
                      PRIVATE tomlplusplus::tomlplusplus)

# sim/diagnosis: the sim-to-real gap diagnosis (issue 11, docs/diagnosis.md): loading recorded
# runs (rig-log CSV via db/, database runs, experiment JSON via hw/), replay, candidate fitting,
# verdict. It sits above sim, db and hw (like app/session) and uses core/diagnosis's metrics.
file(GLOB _sim_diagnosis_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/*.cpp")
if(_sim_diagnosis_sources)
  find_package(Threads REQUIRED)
  add_library(rigbench_sim_diagnosis STATIC ${_sim_diagnosis_sources})
  rigbench_target(rigbench_sim_diagnosis)
  target_link_libraries(rigbench_sim_diagnosis PUBLIC rigbench_sim rigbench_db rigbench_hw
                        rigbench_core nlohmann_json::nlohmann_json Threads::Threads
                        PRIVATE tomlplusplus::tomlplusplus)
endif()
# The blind suite of the sim-to-real diagnosis: its own library (sim, db, hw), not rigbench_sim.
add_subdirectory(blindSuite)
