# Vision tests (paths relative to tests/).
list(APPEND MYOCTL_CPP_TESTS
  cpp/vision/tag_scene.cpp
  cpp/vision/test_apriltag_tracker.cpp
  cpp/vision/test_marker_observer.cpp
  cpp/vision/test_offscreen_renderer.cpp
  cpp/vision/test_tag_texture.cpp
  cpp/vision/test_visibility.cpp
)

# The vision benchmark on a short setting (3 frames per case).
myoctl_add_quick_benchmark(vision)
