# rigbench_blind_suite: the blind suite of the sim-to-real diagnosis (issue 11): scenarios with a
# hidden truth made on the simulator inside a chain of the suite's own, written as rig-log CSV
# files, and the scorer of the diagnosis' verdicts. Not part of rigbench_sim: it sits on sim, db
# (the CSV writer) and hw (the experiment JSON the metadata carry).
add_library(rigbench_blind_suite STATIC
  blindBounds.cpp blindRig.cpp blindScenario.cpp blindSuiteWriter.cpp blindScorer.cpp)
rigbench_target(rigbench_blind_suite)
target_link_libraries(rigbench_blind_suite PUBLIC rigbench_sim rigbench_db rigbench_hw
                      nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus)

add_executable(rigbench-blind-generate generateMain.cpp)
rigbench_target(rigbench-blind-generate)
target_link_libraries(rigbench-blind-generate PRIVATE rigbench_blind_suite CLI11::CLI11)
