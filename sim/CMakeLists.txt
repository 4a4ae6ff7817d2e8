# sim: the simulated rig. Depends on core only (plus Boost.Odeint headers and toml++).
find_package(Boost 1.74 REQUIRED)
file(GLOB _sim_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(rigbench_sim STATIC ${_sim_sources})
rigbench_target(rigbench_sim)
target_link_libraries(rigbench_sim PUBLIC rigbench_core Boost::headers
                      PRIVATE tomlplusplus::tomlplusplus)

# The blind suite of the sim-to-real diagnosis: its own library (sim, db, hw), not rigbench_sim.
add_subdirectory(blindSuite)
