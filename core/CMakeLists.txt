# core: the mathematics. C++17 and Eigen; toml++ (header-only) reads the parameter file. No Qt.
# One static library per sub-folder, so each part builds and tests on its own; rigbench_core
# bundles them all.
#   folder      depends on (comma-separated: a ";" would split the entry)
set(RIGBENCH_CORE_PARTS
  "kinematics:"
  "allocation:kinematics"
  "trajectory:kinematics,allocation"
  "filters:"
  "lti:"
  "design:lti"
  "control:kinematics,allocation,trajectory,filters,design"
  "params:kinematics,trajectory"
  "calibration:kinematics"
  "diagnosis:"
  "identification:lti,diagnosis")

add_library(rigbench_core_common INTERFACE)
target_include_directories(rigbench_core_common INTERFACE "${PROJECT_SOURCE_DIR}")
target_link_libraries(rigbench_core_common INTERFACE Eigen3::Eigen)
target_compile_definitions(rigbench_core_common INTERFACE
  RIGBENCH_RESOURCE_DIR="${RIGBENCH_RESOURCE_DIR}")

add_library(rigbench_core INTERFACE)
target_link_libraries(rigbench_core INTERFACE rigbench_core_common)

foreach(entry ${RIGBENCH_CORE_PARTS})
  string(REPLACE ":" ";" fields "${entry}")
  list(GET fields 0 part)
  file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/*.cpp")
  if(NOT _sources)
    continue()
  endif()
  add_library(rigbench_core_${part} STATIC ${_sources})
  rigbench_target(rigbench_core_${part})
  rigbench_conversion_warnings(rigbench_core_${part})
  target_link_libraries(rigbench_core_${part} PUBLIC rigbench_core_common)
  string(FIND "${entry}" ":" colon)
  math(EXPR start "${colon} + 1")
  string(SUBSTRING "${entry}" ${start} -1 deps)
  string(REPLACE "," ";" deps "${deps}")
  foreach(dep ${deps})
    if(TARGET rigbench_core_${dep})
      target_link_libraries(rigbench_core_${part} PUBLIC rigbench_core_${dep})
    endif()
  endforeach()
  target_link_libraries(rigbench_core INTERFACE rigbench_core_${part})
endforeach()

if(TARGET rigbench_core_params)
  target_link_libraries(rigbench_core_params PRIVATE tomlplusplus::tomlplusplus)
endif()

# diagnosis: spectra by FFTW (pkg-config), chi-square tails by Boost.Math (headers).
if(TARGET rigbench_core_diagnosis)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
  find_package(Boost 1.74 REQUIRED)
  target_link_libraries(rigbench_core_diagnosis PRIVATE PkgConfig::FFTW3 Boost::headers)
endif()

# calibration: Levenberg-Marquardt by Ceres.
if(TARGET rigbench_core_calibration)
  find_package(Ceres REQUIRED)
  target_link_libraries(rigbench_core_calibration PRIVATE Ceres::ceres)
endif()
