# GoogleTest sources of the core area, relative to tests/ (also built under
# ASan + UBSan by fuzz/CMakeLists.txt: make test-sanitize-cpp).
list(APPEND MYOCTL_CPP_TESTS
  cpp/core/test_archive.cpp
  cpp/core/test_archive_corruption.cpp
  cpp/core/test_errors.cpp
  cpp/core/test_flush_subnormals.cpp
  cpp/core/test_online_regressor.cpp
  cpp/core/test_regressor_options.cpp
  cpp/core/test_rng.cpp
  cpp/core/test_stream_evaluation.cpp
)
