# Body-scheme tests (paths relative to tests/).
list(APPEND MYOCTL_CPP_TESTS
  cpp/bodyscheme/planar_chain.cpp
  cpp/bodyscheme/test_body_scheme.cpp
  cpp/bodyscheme/test_body_scheme_archive.cpp
  cpp/bodyscheme/test_local_model.cpp
  cpp/bodyscheme/test_rigid_transform.cpp
  cpp/bodyscheme/test_spanning_tree.cpp
)

# The rest defines targets of the main build; fuzz/CMakeLists.txt takes only
# the source list above (MYOCTL_TEST_SOURCES_ONLY).
if(MYOCTL_TEST_SOURCES_ONLY)
  return()
endif()

# The body-scheme benchmark on a short setting (10 samples at 320x240).
myoctl_add_quick_benchmark(bodyscheme)
