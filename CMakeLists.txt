cmake_minimum_required(VERSION 3.22)
project(RigBench VERSION 0.1.0 LANGUAGES CXX)

# Layers, one library per folder; dependencies point one way:
#   core  <-  sim, hw, db  <-  widgets  <-  app
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIGBENCH_WERROR "Treat warnings as errors (on in CI)" OFF)
set(RIGBENCH_SANITIZERS "" CACHE STRING
    "Semicolon list of sanitizers: address;undefined or thread")
option(RIGBENCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RIGBENCH_BUILD_BENCH "Build the benchmarks in bench/" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RigBenchWarnings)
include(RigBenchSanitizers)
include(RigBenchVersion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus QUIET)
if(NOT tomlplusplus_FOUND)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
  add_library(tomlplusplus::tomlplusplus ALIAS PkgConfig::TOMLPP)
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

enable_testing()

# The one parameter file of the rig's model; tests and tools find it here.
set(RIGBENCH_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")
set(RIGBENCH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared")

add_subdirectory(core)
foreach(layer sim hw db widgets)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt")
    add_subdirectory(${layer})
  endif()
endforeach()
add_subdirectory(app)

if(RIGBENCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RIGBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
