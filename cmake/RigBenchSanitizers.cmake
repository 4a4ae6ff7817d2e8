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
