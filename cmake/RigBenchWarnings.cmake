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
