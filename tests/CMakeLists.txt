# ctest runs the GoogleTest suite, the pytest suite and the C++ example.
find_package(GTest REQUIRED)
include(GoogleTest)

set(MYOCTL_CPP_TESTS
  cpp/support/archived_classes.cpp
  cpp/support/count_allocations.cpp
)
set(MYOCTL_TEST_ENV "MYOCTL_MODELS_DIR=${PROJECT_SOURCE_DIR}/models")
# The environment of every test running Python on the build tree's package.
# Under MYOCTL_SANITIZE it preloads the ASan runtime (MYOCTL_SANITIZE_ENV,
# cmake/sanitizers.cmake); so does every test that runs a program linking the
# sanitized library.
set(MYOCTL_PYTHON_TEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" ${MYOCTL_TEST_ENV} ${MYOCTL_SANITIZE_ENV})
# benchmarks/<name>_bench.py --quick as the ctest <name>_bench_quick, so a
# benchmark cannot rot; it writes into the build tree, never over its
# benchmarks/results/<name>.json.
function(myoctl_add_quick_benchmark name)
  if(MYOCTL_BUILD_PYTHON)
    add_test(NAME ${name}_bench_quick
      COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/benchmarks/${name}_bench.py --quick
              --output ${PROJECT_BINARY_DIR}/benchmarks/${name}_quick.json)
    set_tests_properties(${name}_bench_quick PROPERTIES ENVIRONMENT "${MYOCTL_PYTHON_TEST_ENV}" TIMEOUT 300)
  endif()
endfunction()
include(cpp/core/tests.cmake)
include(cpp/sim/tests.cmake)
include(cpp/gp/tests.cmake)
include(cpp/reservoir/tests.cmake)
include(cpp/control/tests.cmake)
include(cpp/vision/tests.cmake)
include(cpp/bodyscheme/tests.cmake)
include(cpp/ds/tests.cmake)

add_executable(myoctl_tests ${MYOCTL_CPP_TESTS})
target_link_libraries(myoctl_tests PRIVATE myoctl::myoctl GTest::gtest_main)
# The test files at -O1 whatever the build type: the code they test is the
# library's, built at the build type's level; the tests' own code (fixtures,
# references, assertions) compiles about 40 % faster and runs the suite about
# 7 s slower (32.6 s -> 40.1 s for the binary alone here). GCC 12 at -O1
# inlines Eigen's copies differently and reports -Wmaybe-uninitialized inside
# Eigen's DenseStorage (seven false positives in the suite); it is off here.
target_compile_options(myoctl_tests PRIVATE -Wall -Wextra -O1
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
include(${PROJECT_SOURCE_DIR}/cmake/test_precompiled_headers.cmake)
myoctl_precompile_test_headers(myoctl_tests)
target_compile_definitions(myoctl_tests PRIVATE MYOCTL_TEST_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
if(MYOCTL_SANITIZE)
  target_sources(myoctl_tests PRIVATE cpp/support/sanitizer_options.cpp)
  target_compile_definitions(myoctl_tests PRIVATE
    MYOCTL_ASAN_DEFAULT_OPTIONS="${MYOCTL_GTEST_ASAN_OPTIONS}"
    MYOCTL_LSAN_DEFAULT_OPTIONS="${MYOCTL_GTEST_LSAN_OPTIONS}"
    MYOCTL_UBSAN_DEFAULT_OPTIONS="${MYOCTL_UBSAN_OPTIONS}")
endif()
gtest_discover_tests(myoctl_tests PROPERTIES ENVIRONMENT "${MYOCTL_TEST_ENV}" DISCOVERY_TIMEOUT 60)

if(MYOCTL_BUILD_PYTHON)
  # Three ctest tests, so that ctest -j runs them beside each other and the
  # GoogleTest cases: the experiment tests (the runner, sweep and report
  # framework and every test_*_experiment.py, about 130 s here), the property-
  # based tests (test_properties*.py) and the rest, the library's bindings.
  # One pytest process for all of them took 256 s of ctest's 309 s on CI's two
  # cores.
  set(MYOCTL_PYTEST_DIR ${CMAKE_CURRENT_SOURCE_DIR}/python)
  file(GLOB MYOCTL_EXPERIMENT_TESTS CONFIGURE_DEPENDS ${MYOCTL_PYTEST_DIR}/test_*_experiment.py)
  list(APPEND MYOCTL_EXPERIMENT_TESTS ${MYOCTL_PYTEST_DIR}/test_runner.py
    ${MYOCTL_PYTEST_DIR}/test_sweep.py ${MYOCTL_PYTEST_DIR}/test_report.py)
  set(MYOCTL_PYTEST_IGNORE_EXPERIMENTS ${MYOCTL_EXPERIMENT_TESTS})
  list(TRANSFORM MYOCTL_PYTEST_IGNORE_EXPERIMENTS PREPEND --ignore=)
  add_test(NAME pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
      --ignore-glob=*/test_properties*.py ${MYOCTL_PYTEST_IGNORE_EXPERIMENTS} ${MYOCTL_PYTEST_DIR})
  add_test(NAME pytest_experiments
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${MYOCTL_EXPERIMENT_TESTS})
  add_test(NAME pytest_properties
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${MYOCTL_PYTEST_DIR}/test_properties.py)
  set_tests_properties(pytest pytest_experiments pytest_properties PROPERTIES
    ENVIRONMENT "${MYOCTL_PYTHON_TEST_ENV}" TIMEOUT 1200)
  # A fresh build tree has no timings yet: the costs (seconds here) make
  # ctest start the three long tests first instead of after the short ones.
  set_tests_properties(pytest_experiments PROPERTIES COST 130)
  set_tests_properties(pytest PROPERTIES COST 90)
  set_tests_properties(pytest_properties PROPERTIES COST 60)
  # The package installs where the Python it was built for looks under the
  # prefix (MYOCTL_PYTHON_INSTALL_DIR's default, bindings/CMakeLists.txt).
  add_test(NAME python_install_dir
    COMMAND ${CMAKE_COMMAND}
      -DMYOCTL_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DSTAGE_DIR=${PROJECT_BINARY_DIR}/stage-python
      -DLIB_DIR=${CMAKE_INSTALL_LIBDIR}
      -DPYTHON=${Python_EXECUTABLE}
      -P ${PROJECT_SOURCE_DIR}/cmake/check_python_install.cmake)
  set_tests_properties(python_install_dir PROPERTIES TIMEOUT 300 ENVIRONMENT "${MYOCTL_SANITIZE_ENV}")
endif()

if(MYOCTL_BUILD_EXAMPLES)
  # Installs into a staging prefix, builds cpp/examples/controller against it
  # with find_package(myoctl) and runs it: the path an outside project takes.
  add_test(NAME example_controller
    COMMAND ${CMAKE_COMMAND}
      -DMYOCTL_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DEXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/cpp/examples/controller
      -DSTAGE_DIR=${PROJECT_BINARY_DIR}/stage
      -P ${PROJECT_SOURCE_DIR}/cmake/run_example.cmake)
  set_tests_properties(example_controller PROPERTIES TIMEOUT 600 ENVIRONMENT "${MYOCTL_SANITIZE_ENV}")
endif()
