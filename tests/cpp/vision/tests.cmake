# GoogleTest sources of the vision area, relative to tests/ (also built under
# ASan + UBSan by fuzz/CMakeLists.txt: make test-sanitize-cpp).
list(APPEND MYOCTL_CPP_TESTS
  cpp/vision/tag_scene.cpp
  cpp/vision/test_apriltag_tracker.cpp
  cpp/vision/test_marker_observer.cpp
  cpp/vision/test_offscreen_renderer.cpp
  cpp/vision/test_tag_texture.cpp
  cpp/vision/test_visibility.cpp
)

# The rest defines targets of the main build; fuzz/CMakeLists.txt takes only
# the source list above (MYOCTL_TEST_SOURCES_ONLY).
if(MYOCTL_TEST_SOURCES_ONLY)
  return()
endif()

# The vision benchmark on a short setting (3 frames per case).
myoctl_add_quick_benchmark(vision)
