# GoogleTest sources of the gp area, relative to tests/ (also built under
# ASan + UBSan by fuzz/CMakeLists.txt: make test-sanitize-cpp).
list(APPEND MYOCTL_CPP_TESTS
  cpp/gp/test_gaussian_process.cpp
  cpp/gp/test_hyperparameters.cpp
  cpp/gp/test_incremental_gp.cpp
  cpp/gp/test_incremental_gp_background.cpp
  cpp/gp/test_incremental_gp_golden.cpp
  cpp/gp/test_lbfgs.cpp
  cpp/gp/test_linear_kernel.cpp
  cpp/gp/test_ridge_kernel.cpp
  cpp/gp/test_local_gp_set.cpp
  cpp/gp/test_lwpr.cpp
  cpp/gp/test_packed_triangle.cpp
  cpp/gp/test_predict_mean.cpp
  cpp/gp/test_se_kernel.cpp
  cpp/gp/test_ssgpr.cpp
  cpp/gp/test_subset_selection.cpp
  cpp/gp/test_threading.cpp
  cpp/gp/test_warmup_tuning.cpp
)

# The rest defines targets of the main build; fuzz/CMakeLists.txt takes only
# the source list above (MYOCTL_TEST_SOURCES_ONLY).
if(MYOCTL_TEST_SOURCES_ONLY)
  return()
endif()

# benchmarks/gp_fit_bench.py --quick (gp_bench.py's quick run is test_gp.py's).
myoctl_add_quick_benchmark(gp_fit)
# benchmarks/warmup_bench.py --quick: the registry's hyperparameter warm-up paced as a control loop.
myoctl_add_quick_benchmark(warmup)

# The no-allocation test replaces malloc for its whole process, so it gets an
# executable of its own (glibc only: it forwards to __libc_malloc).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_executable(myoctl_gp_alloc_tests ${CMAKE_CURRENT_LIST_DIR}/test_no_allocation.cpp
    ${CMAKE_CURRENT_LIST_DIR}/../support/count_allocations.cpp)
  target_link_libraries(myoctl_gp_alloc_tests PRIVATE myoctl::myoctl GTest::gtest_main)
  target_compile_options(myoctl_gp_alloc_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(myoctl_gp_alloc_tests DISCOVERY_TIMEOUT 60)
endif()
