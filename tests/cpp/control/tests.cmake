# GoogleTest sources of the control area, relative to tests/ (also built under
# ASan + UBSan by fuzz/CMakeLists.txt: make test-sanitize-cpp).
list(APPEND MYOCTL_CPP_TESTS
  cpp/control/test_cocontraction_pid.cpp
  cpp/control/test_exploration_noise.cpp
  cpp/control/test_no_allocation.cpp
  cpp/control/test_tracking_learner.cpp
  cpp/control/test_variance_regularized_controller.cpp
)
