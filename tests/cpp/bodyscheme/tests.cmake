# Body-scheme tests (paths relative to tests/).
list(APPEND MYOCTL_CPP_TESTS
  cpp/bodyscheme/planar_chain.cpp
  cpp/bodyscheme/test_body_scheme.cpp
  cpp/bodyscheme/test_local_model.cpp
  cpp/bodyscheme/test_rigid_transform.cpp
  cpp/bodyscheme/test_spanning_tree.cpp
)

# The body-scheme benchmark on a short setting (10 samples at 320x240), so it
# cannot rot; the real run writes benchmarks/results/bodyscheme.json.
if(MYOCTL_BUILD_PYTHON)
  add_test(NAME bodyscheme_bench_quick
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/benchmarks/bodyscheme_bench.py --quick
            --output ${PROJECT_BINARY_DIR}/benchmarks/bodyscheme_quick.json)
  set_tests_properties(bodyscheme_bench_quick PROPERTIES
    ENVIRONMENT "${MYOCTL_PYTHON_TEST_ENV}"
    TIMEOUT 300)
endif()
