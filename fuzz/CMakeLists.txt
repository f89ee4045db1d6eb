# libFuzzer targets (issue 13), built by -DMYOCTL_BUILD_FUZZERS=ON with clang
# (`make fuzz` configures build-fuzz/ and runs them); never installed.
#
# The areas that save and load archives (core, gp, reservoir, ds,
# bodyscheme) are compiled here, instrumented with AddressSanitizer,
# UndefinedBehaviorSanitizer and libFuzzer's coverage, into a static library
# of their own; the sim, vision and control areas, which archive nothing, into
# a second one with the sanitizers only; the sanitized GoogleTest suites
# (`make test-sanitize-cpp`) and bindings (`make test-sanitize-properties`)
# link both.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MYOCTL_BUILD_FUZZERS needs clang and libFuzzer (Debian: clang, libclang-rt-14-dev): "
                      "configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

include(${PROJECT_SOURCE_DIR}/cpp/src/core/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/gp/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/reservoir/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/ds/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/bodyscheme/sources.cmake)
# The body scheme needs only the vision area's Pose.
set(MYOCTL_FUZZ_LIBRARY_SOURCES ${MYOCTL_CORE_SOURCES} ${MYOCTL_GP_SOURCES} ${MYOCTL_RESERVOIR_SOURCES}
  ${MYOCTL_DS_SOURCES} ${MYOCTL_BODYSCHEME_SOURCES} src/vision/pose.cpp)
list(TRANSFORM MYOCTL_FUZZ_LIBRARY_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/cpp/)

# -fno-sanitize-recover: an undefined-behaviour report stops the run like a
# crash, so the fuzzer records it.
set(MYOCTL_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_library(myoctl_fuzz_models STATIC ${MYOCTL_FUZZ_LIBRARY_SOURCES}
  ${PROJECT_SOURCE_DIR}/tests/cpp/support/archived_classes.cpp)
target_include_directories(myoctl_fuzz_models PUBLIC ${PROJECT_SOURCE_DIR}/cpp/include)
target_compile_definitions(myoctl_fuzz_models PRIVATE MYOCTL_VERSION="${PROJECT_VERSION}")
# Line tables, not full debug information: the sanitizers' and the fuzzer's
# reports name file and line either way, and full -g made each file compile
# about 10 % slower.
target_compile_options(myoctl_fuzz_models PUBLIC ${MYOCTL_SANITIZE}
  PRIVATE -fsanitize=fuzzer-no-link -fopenmp-simd -gline-tables-only)
target_link_options(myoctl_fuzz_models PUBLIC ${MYOCTL_SANITIZE})
target_link_libraries(myoctl_fuzz_models PUBLIC Eigen3::Eigen ${MYOCTL_NLOPT_TARGET} ZLIB::ZLIB Threads::Threads)

# Loads each input as an archive of every archived class.
add_executable(fuzz_archive_load fuzz_archive_load.cpp)
target_compile_options(fuzz_archive_load PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_archive_load PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_archive_load PRIVATE myoctl_fuzz_models)

# Writes the seed corpus: one small archive of every archived class.
add_executable(fuzz_archive_seeds fuzz_archive_seeds.cpp)
target_link_libraries(fuzz_archive_seeds PRIVATE myoctl_fuzz_models)

# The sim, vision (but its Pose, above) and control areas: the rest of the
# library, with the main build's third-party libraries.
include(${PROJECT_SOURCE_DIR}/cpp/src/sim/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/vision/sources.cmake)
include(${PROJECT_SOURCE_DIR}/cpp/src/control/sources.cmake)
set(MYOCTL_SANITIZED_REST_SOURCES ${MYOCTL_SIM_SOURCES} ${MYOCTL_VISION_SOURCES} ${MYOCTL_CONTROL_SOURCES})
list(REMOVE_ITEM MYOCTL_SANITIZED_REST_SOURCES src/vision/pose.cpp)
list(TRANSFORM MYOCTL_SANITIZED_REST_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/cpp/)
add_library(myoctl_sanitized_rest STATIC ${MYOCTL_SANITIZED_REST_SOURCES})
target_compile_definitions(myoctl_sanitized_rest PRIVATE MYOCTL_MODELS_RELDIR="${MYOCTL_MODELS_RELDIR}")
target_compile_options(myoctl_sanitized_rest PRIVATE -gline-tables-only)
target_link_libraries(myoctl_sanitized_rest
  PUBLIC myoctl_fuzz_models mujoco::mujoco
  PRIVATE ${OpenCV_LIBS} apriltag::apriltag PkgConfig::EGL PkgConfig::OSMESA ${CMAKE_DL_LIBS})

# Every GoogleTest suite, linked against the two instrumented libraries: the
# C++ half of `make test-sanitize` that fits in CI (`make test-sanitize-cpp`;
# the whole suite, with the Python tests through sanitized bindings, is `make
# test-sanitize`). Leak checking is on.
find_package(GTest REQUIRED)
set(MYOCTL_CPP_TESTS)
set(MYOCTL_TEST_SOURCES_ONLY ON)
foreach(area core sim gp reservoir control vision bodyscheme ds)
  include(${PROJECT_SOURCE_DIR}/tests/cpp/${area}/tests.cmake)
endforeach()
list(TRANSFORM MYOCTL_CPP_TESTS PREPEND ${PROJECT_SOURCE_DIR}/tests/)
add_executable(myoctl_sanitized_tests ${MYOCTL_CPP_TESTS}
  ${PROJECT_SOURCE_DIR}/tests/cpp/support/count_allocations.cpp
  ${PROJECT_SOURCE_DIR}/tests/cpp/support/sanitizer_options.cpp)
target_compile_definitions(myoctl_sanitized_tests PRIVATE
  MYOCTL_ASAN_DEFAULT_OPTIONS="${MYOCTL_GTEST_ASAN_OPTIONS}"
  MYOCTL_LSAN_DEFAULT_OPTIONS="${MYOCTL_GTEST_LSAN_OPTIONS}"
  MYOCTL_UBSAN_DEFAULT_OPTIONS="${MYOCTL_UBSAN_OPTIONS}")
# Line tables only, as the library (17 % faster to compile than -g here);
# -O1, not -O0: at -O0 the suite ran over five times slower.
target_compile_options(myoctl_sanitized_tests PRIVATE -O1 -gline-tables-only)
include(${PROJECT_SOURCE_DIR}/cmake/test_precompiled_headers.cmake)
myoctl_precompile_test_headers(myoctl_sanitized_tests)
target_link_libraries(myoctl_sanitized_tests PRIVATE myoctl_sanitized_rest GTest::gtest_main)
# As libmyoctl: the GL libraries are opened at run time (vision/gl_library.cpp;
# they are linked for their headers), and one linked into the program would
# put EGL in the global symbol scope, where the OSMesa backend refuses it.
target_link_options(myoctl_sanitized_tests PRIVATE -Wl,--as-needed)

# The bindings against the same two libraries: myoctl._core under ASan +
# UBSan, for the property tests of every bound entry point
# (`make test-sanitize-properties`). Configured
# when the fuzz build is given a Python with pybind11 (the Makefile does).
# Like the GCC build's (cmake/sanitizers.cmake), the module leaves its
# sanitizer symbols to the runtime that the tests preload into an
# unsanitized CPython (clang's shared one here).
option(MYOCTL_FUZZ_PYTHON "Build the sanitized bindings in the fuzz build (needs pybind11)" OFF)
if(MYOCTL_FUZZ_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  set_target_properties(myoctl_fuzz_models myoctl_sanitized_rest PROPERTIES POSITION_INDEPENDENT_CODE ON)
  include(${PROJECT_SOURCE_DIR}/bindings/sources.cmake)
  list(TRANSFORM MYOCTL_BINDING_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/bindings/)
  # NO_EXTRAS: no LTO and no stripping (the reports need the line tables).
  pybind11_add_module(myoctl_sanitized_core MODULE NO_EXTRAS ${MYOCTL_BINDING_SOURCES})
  target_link_libraries(myoctl_sanitized_core PRIVATE myoctl_sanitized_rest)
  target_compile_options(myoctl_sanitized_core PRIVATE -O1 -gline-tables-only)
  set_target_properties(myoctl_sanitized_core PROPERTIES OUTPUT_NAME _core
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/myoctl)
  add_custom_target(myoctl_sanitized_python_tree
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/python/myoctl ${PROJECT_BINARY_DIR}/python/myoctl
    COMMENT "Assembling the sanitized Python package in the fuzz build tree")
  add_dependencies(myoctl_sanitized_core myoctl_sanitized_python_tree)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
    OUTPUT_VARIABLE MYOCTL_CLANG_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
    OUTPUT_VARIABLE MYOCTL_CLANG_STDCXX_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(MYOCTL_CLANG_STDCXX_RUNTIME "${MYOCTL_CLANG_STDCXX_RUNTIME}" REALPATH)
  if(NOT EXISTS "${MYOCTL_CLANG_ASAN_RUNTIME}" OR NOT EXISTS "${MYOCTL_CLANG_STDCXX_RUNTIME}")
    message(FATAL_ERROR "MYOCTL_FUZZ_PYTHON: no ASan runtime ('${MYOCTL_CLANG_ASAN_RUNTIME}') or libstdc++ "
                        "('${MYOCTL_CLANG_STDCXX_RUNTIME}') from ${CMAKE_CXX_COMPILER}")
  endif()
  # The environment of the sanitized pytest run, one VAR=value per line, for
  # the Makefile (`env $(cat ...)`): as MYOCTL_SANITIZE_ENV with clang's runtime.
  file(WRITE ${PROJECT_BINARY_DIR}/sanitized_python.env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python\n"
    "MYOCTL_MODELS_DIR=${PROJECT_SOURCE_DIR}/models\n"
    "LD_PRELOAD=${MYOCTL_CLANG_ASAN_RUNTIME}:${MYOCTL_CLANG_STDCXX_RUNTIME}\n"
    "ASAN_OPTIONS=${MYOCTL_ASAN_OPTIONS}\n"
    "UBSAN_OPTIONS=${MYOCTL_UBSAN_OPTIONS}\n"
    "MYOCTL_SANITIZE=1\n")
endif()
