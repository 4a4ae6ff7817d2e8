# The software version and the source revision every run is stamped with (app/session/
# softwareVersion.h). The revision is `git describe --always --dirty --tags` of the source tree
# at configure time, "unknown" outside a git checkout (a source tarball) or without git. CMake
# configures again when HEAD moves (a commit, a checkout), so the stamp follows the tree.
set(RIGBENCH_SOURCE_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    OUTPUT_VARIABLE _revision
    ERROR_QUIET
    RESULT_VARIABLE _result
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_result EQUAL 0 AND NOT _revision STREQUAL "")
    set(RIGBENCH_SOURCE_REVISION "${_revision}")
    # Configure again when HEAD moves: logs/HEAD changes with every commit and checkout.
    execute_process(
      COMMAND "${GIT_EXECUTABLE}" rev-parse --path-format=absolute --git-path logs/HEAD
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
      OUTPUT_VARIABLE _headLog
      ERROR_QUIET
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(_headLog AND EXISTS "${_headLog}")
      set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                   "${_headLog}")
    endif()
  endif()
endif()
set(RIGBENCH_VERSION_HEADER_DIR "${PROJECT_BINARY_DIR}/generated")
# configure_file writes only when the text changes: a new revision rebuilds one source file.
configure_file("${CMAKE_CURRENT_LIST_DIR}/buildRevision.h.in"
               "${RIGBENCH_VERSION_HEADER_DIR}/rigbench/buildRevision.h" @ONLY)
message(STATUS "RigBench ${PROJECT_VERSION}, source revision ${RIGBENCH_SOURCE_REVISION}")
