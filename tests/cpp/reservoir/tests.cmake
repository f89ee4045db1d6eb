# Reservoir computing tests (issue 4), included by tests/CMakeLists.txt.
list(APPEND MYOCTL_CPP_TESTS
  cpp/reservoir/test_bayesian_linear_regression.cpp
  cpp/reservoir/test_echo_state_network.cpp
  cpp/reservoir/test_hebbian_pca.cpp
  cpp/reservoir/test_pcesn.cpp
  cpp/reservoir/test_ridge_readout.cpp
  cpp/reservoir/test_spectral_radius.cpp
)

# The rest defines targets of the main build; fuzz/CMakeLists.txt takes only
# the source list above (MYOCTL_TEST_SOURCES_ONLY).
if(MYOCTL_TEST_SOURCES_ONLY)
  return()
endif()

# The no-allocation test replaces malloc for its whole process, so it gets an
# executable of its own (glibc only: it forwards to __libc_malloc).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_executable(myoctl_reservoir_alloc_tests ${CMAKE_CURRENT_LIST_DIR}/test_no_allocation.cpp
    ${CMAKE_CURRENT_LIST_DIR}/../support/count_allocations.cpp)
  target_link_libraries(myoctl_reservoir_alloc_tests PRIVATE myoctl::myoctl GTest::gtest_main)
  target_compile_options(myoctl_reservoir_alloc_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(myoctl_reservoir_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

# The reservoir benchmark on a short setting.
myoctl_add_quick_benchmark(reservoir)
