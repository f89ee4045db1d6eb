// Where a marker would appear to a pinhole camera, and whether it could be
// detected there: the visibility half of the check motor babbling makes
// before it sends an action (body_scheme paper).
//
// A marker is predicted visible when its centre projects inside the image
// with `margin` pixels to spare, lies at least min_depth in front of the
// camera, and its tag faces the camera: the angle between the tag's outward
// normal (the marker frame's z, pose.h) and the direction to the camera
// centre is at most max_angle. Occlusion by other bodies is not modelled:
// an occluded marker is predicted visible and then simply not seen.
//
// Pure functions: thread-safe.
#pragma once

#include <vector>

#include "myoctl/vision/pose.h"

namespace myoctl::vision {

struct VisibilityConfig {
  double margin = 10.0;      // px, >= 0
  double min_depth = 0.05;   // m, > 0
  double max_angle = 1.047;  // rad (60°), in (0, pi/2]
  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

struct MarkerView {
  double u = 0.0, v = 0.0;  // px (column, row), OpenCV convention
  double depth = 0.0;       // m along the optical axis (negative: behind)
  double angle = 0.0;       // rad between the tag normal and the direction to the camera
  bool visible = false;
};

// camera: the camera's OpenCV frame in the world; K: 3×3 intrinsics (fx, fy
// > 0); width, height >= 1; marker: the marker frame in the world.
MarkerView predict_view(const Pose& camera, const Eigen::Matrix3d& K, int width, int height, const Pose& marker,
                        const VisibilityConfig& config = {});

}  // namespace myoctl::vision
