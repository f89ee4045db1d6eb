# Vision area: off-screen MuJoCo rendering (EGL / OSMesa), AprilTag textures,
# detection and pose, marker observation. Paths relative to cpp/.
set(MYOCTL_VISION_SOURCES
  src/vision/apriltag_tracker.cpp
  src/vision/egl_context.cpp
  src/vision/gl_context.cpp
  src/vision/gl_library.cpp
  src/vision/marker_observer.cpp
  src/vision/offscreen_renderer.cpp
  src/vision/osmesa_context.cpp
  src/vision/png_writer.cpp
  src/vision/pose.cpp
  src/vision/tag_family.cpp
  src/vision/tag_texture.cpp
  src/vision/visibility.cpp
)
