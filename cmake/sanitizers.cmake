# MYOCTL_SANITIZE=ON: build everything (library, bindings, tests, benchmark
# module) with AddressSanitizer + UndefinedBehaviorSanitizer, and give every
# ctest test the environment an ASan build needs (`make test-sanitize`).
#
# -fno-sanitize-recover=all: a UBSan finding aborts the test instead of
# printing and continuing, so it fails ctest. -O1 -fno-omit-frame-pointer:
# usable stack traces at a bearable speed (set by the caller's
# CMAKE_BUILD_TYPE=RelWithDebInfo flags being overridden below).
option(MYOCTL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (make test-sanitize)" OFF)

# The sanitizers' settings, also used by the sanitized core tests of the fuzz
# build (fuzz/CMakeLists.txt, make test-sanitize-cpp).
set(MYOCTL_SANITIZER_DIR ${PROJECT_SOURCE_DIR}/tests/sanitizers)
# ASAN_OPTIONS, for every test:
#   detect_leaks=0             leaks are checked in the GoogleTest run only
#                              (MYOCTL_GTEST_*_OPTIONS below);
#                              CPython and numpy keep interned objects and
#                              arenas alive at exit by design.
#   allocator_may_return_null  a huge request makes `new` throw bad_alloc
#                              (a Python MemoryError), as without ASan,
#                              instead of ASan aborting the process.
#   detect_odr_violation=0     CPython's extension modules and libpython
#                              share symbols by design.
#   abort_on_error, halt_on_error: a finding fails the test.
set(MYOCTL_ASAN_OPTIONS "detect_leaks=0:allocator_may_return_null=1:detect_odr_violation=0:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1")
set(MYOCTL_UBSAN_OPTIONS "print_stacktrace=1:halt_on_error=1:suppressions=${MYOCTL_SANITIZER_DIR}/ubsan.supp")
# The GoogleTest binary is sanitized throughout, so it also checks leaks,
# with the third-party libraries' own leaks suppressed by library. It gets
# these compiled in (tests/cpp/support/sanitizer_options.cpp).
set(MYOCTL_GTEST_ASAN_OPTIONS "${MYOCTL_ASAN_OPTIONS}:detect_leaks=1")
set(MYOCTL_GTEST_LSAN_OPTIONS "suppressions=${MYOCTL_SANITIZER_DIR}/lsan.supp:print_suppressions=0")

if(MYOCTL_SANITIZE)
  # GCC: the Python tests preload its libasan.so (clang links a static
  # runtime into executables and leaves a shared library's ASan symbols
  # undefined, which -z defs rejects). The clang sanitized build is the fuzz
  # build's (fuzz/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "MYOCTL_SANITIZE needs GCC, got ${CMAKE_CXX_COMPILER_ID} "
                        "(clang: make fuzz / make test-sanitize-cpp)")
  endif()
  set(MYOCTL_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer -O1 -g1)
  add_compile_options(${MYOCTL_SANITIZE_FLAGS})
  add_link_options(-fsanitize=address,undefined)

  # The Python tests load the ASan-built extension into an unsanitized
  # CPython: the ASan runtime has to be the first library in the process,
  # so it is preloaded (found from the compiler, not a hard-coded path).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE MYOCTL_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${MYOCTL_ASAN_RUNTIME}" OR NOT EXISTS "${MYOCTL_ASAN_RUNTIME}")
    message(FATAL_ERROR "MYOCTL_SANITIZE: ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so gave '${MYOCTL_ASAN_RUNTIME}'")
  endif()
  # libstdc++ is preloaded too: CPython does not link it, and ASan's
  # __cxa_throw interceptor finds the real one only when it is loaded at
  # start-up (otherwise the first C++ exception aborts with
  # "CHECK failed: ... real___cxa_throw != 0").
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
    OUTPUT_VARIABLE MYOCTL_STDCXX_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(MYOCTL_STDCXX_RUNTIME "${MYOCTL_STDCXX_RUNTIME}" REALPATH)
  set(MYOCTL_SANITIZE_ENV
    "LD_PRELOAD=${MYOCTL_ASAN_RUNTIME}:${MYOCTL_STDCXX_RUNTIME}"
    "ASAN_OPTIONS=${MYOCTL_ASAN_OPTIONS}"
    "UBSAN_OPTIONS=${MYOCTL_UBSAN_OPTIONS}"
    "MYOCTL_SANITIZE=1")
  message(STATUS "myoctl: ASan + UBSan build, tests preload ${MYOCTL_ASAN_RUNTIME}")
else()
  set(MYOCTL_SANITIZE_ENV "")
endif()
