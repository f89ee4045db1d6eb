#include "myoctl/vision/visibility.h"

#include <algorithm>
#include <cmath>

#include "myoctl/core/errors.h"

namespace myoctl::vision {

void VisibilityConfig::validate() const {
  check_non_negative("margin", margin);
  check_positive("min_depth", min_depth);
  check_positive("max_angle", max_angle);
  check_in_range("max_angle", max_angle, 0.0, M_PI / 2);
}

MarkerView predict_view(const Pose& camera, const Eigen::Matrix3d& K, int width, int height, const Pose& marker,
                        const VisibilityConfig& config) {
  config.validate();
  check_finite("K", K);
  if (!(K(0, 0) > 0 && K(1, 1) > 0)) throw_argument_error("K", "focal lengths must be > 0");
  check_at_least("width", width, 1);
  check_at_least("height", height, 1);
  check_finite("camera", camera.position);
  check_finite("camera", camera.rotation);
  check_finite("marker", marker.position);
  check_finite("marker", marker.rotation);
  MarkerView view;
  const Eigen::Vector3d p = camera.inverse().apply(marker.position);  // in the camera frame
  view.depth = p.z();
  const Eigen::Vector3d to_camera = (camera.position - marker.position).normalized();
  const Eigen::Vector3d normal = marker.rotation.col(2);
  view.angle = std::acos(std::clamp(normal.dot(to_camera), -1.0, 1.0));
  if (view.depth < config.min_depth) return view;
  view.u = K(0, 0) * p.x() / p.z() + K(0, 1) * p.y() / p.z() + K(0, 2);
  view.v = K(1, 1) * p.y() / p.z() + K(1, 2);
  view.visible = view.u >= config.margin && view.u <= width - 1 - config.margin && view.v >= config.margin &&
                 view.v <= height - 1 - config.margin && view.angle <= config.max_angle;
  return view;
}

}  // namespace myoctl::vision
