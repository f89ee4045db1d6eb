# Vision tests (paths relative to tests/).
list(APPEND MYOCTL_CPP_TESTS
  cpp/vision/tag_scene.cpp
  cpp/vision/test_apriltag_tracker.cpp
  cpp/vision/test_marker_observer.cpp
  cpp/vision/test_offscreen_renderer.cpp
  cpp/vision/test_tag_texture.cpp
  cpp/vision/test_visibility.cpp
)

# The vision benchmark on a short setting (3 frames per case), so it cannot
# rot; the real run writes benchmarks/results/vision.json.
if(MYOCTL_BUILD_PYTHON)
  add_test(NAME vision_bench_quick
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/benchmarks/vision_bench.py --quick
            --output ${PROJECT_BINARY_DIR}/benchmarks/vision_quick.json)
  set_tests_properties(vision_bench_quick PROPERTIES
    ENVIRONMENT "${MYOCTL_PYTHON_TEST_ENV}"
    TIMEOUT 300)
endif()
