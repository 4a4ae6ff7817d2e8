# One warnings setting for every target of the project.
add_library(rigbench_warnings INTERFACE)
target_compile_options(rigbench_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${RIGBENCH_WERROR}>:-Werror>)

# Helper: add a library for one folder of the project with the house settings.
function(rigbench_target target)
  target_link_libraries(${target} PRIVATE rigbench_warnings)
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
endfunction()

# -Wconversion (implicit narrowing: double to int or float, wider to narrower integers, signed
# and unsigned) for the folders that are clean under it: core/ and hw/ (checked with GCC 12 over
# every .cpp of both, no finding). sim/, db/, widgets/ and app/ have not been checked yet. Off
# with -DRIGBENCH_WCONVERSION=OFF.
option(RIGBENCH_WCONVERSION "-Wconversion for core/ and hw/" ON)
function(rigbench_conversion_warnings target)
  if(RIGBENCH_WCONVERSION)
    target_compile_options(${target} PRIVATE -Wconversion)
  endif()
endfunction()
