# Sanitizer builds as an option: -DRIGBENCH_SANITIZERS="address;undefined" or "thread".
if(RIGBENCH_SANITIZERS)
  if("thread" IN_LIST RIGBENCH_SANITIZERS AND "address" IN_LIST RIGBENCH_SANITIZERS)
    message(FATAL_ERROR "RIGBENCH_SANITIZERS: 'thread' cannot be combined with 'address'")
  endif()
  list(JOIN RIGBENCH_SANITIZERS "," _rb_san)
  message(STATUS "RigBench: building with -fsanitize=${_rb_san}")
  add_compile_options(-fsanitize=${_rb_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC's flow-based uninitialised-use warnings report false positives on sanitizer-instrumented
  # code (e.g. odeint's runge_kutta4 scratch members, written before they are read); they stay
  # warnings here and errors in the normal build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=uninitialized -Wno-error=maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${_rb_san})
endif()

# Coverage-guided fuzzing of the parsers (tests/fuzz, scripts/fuzz.sh): clang's libFuzzer.
# Every target is instrumented for coverage; the fuzz executables link libFuzzer's main.
option(RIGBENCH_FUZZ "Build the parsers' libFuzzer targets (clang only; see scripts/fuzz.sh)" OFF)
if(RIGBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RIGBENCH_FUZZ needs clang (libFuzzer); CMAKE_CXX_COMPILER is "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
