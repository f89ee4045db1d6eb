// predict_view against a hand-computed projection, the facing and margin
// rules, points behind the camera, and argument checks; the observer's
// predictions match where it then detects the tags.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "myoctl/sim/configuration_check.h"
#include "myoctl/vision/marker_observer.h"
#include "myoctl/vision/visibility.h"

namespace myoctl::vision {
namespace {

Eigen::Matrix3d intrinsics() {
  Eigen::Matrix3d K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  return K;
}

// A marker at (x, y, z) in the camera frame of an identity camera, its
// normal turned `tilt` rad away from facing the camera (about x).
Pose marker_at(double x, double y, double z, double tilt) {
  Pose m;
  m.position = {x, y, z};
  // Facing the camera: normal -z (towards the origin).
  m.rotation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
               Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return m;
}

TEST(Visibility, ProjectsLikeAPinhole) {
  const MarkerView v = predict_view(Pose{}, intrinsics(), 640, 480, marker_at(0.2, -0.1, 2.0, 0.0));
  EXPECT_NEAR(v.u, 320 + 500 * 0.1, 1e-9);
  EXPECT_NEAR(v.v, 240 - 500 * 0.05, 1e-9);
  EXPECT_NEAR(v.depth, 2.0, 1e-12);
  EXPECT_TRUE(v.visible);
  EXPECT_LT(v.angle, 0.12);  // off-axis by atan(0.22/2)
}

TEST(Visibility, TurnedAwayOutsideOrBehindIsNotVisible) {
  EXPECT_FALSE(predict_view(Pose{}, intrinsics(), 640, 480, marker_at(0, 0, 2.0, 1.3)).visible);
  EXPECT_TRUE(predict_view(Pose{}, intrinsics(), 640, 480, marker_at(0, 0, 2.0, 0.9)).visible);
  EXPECT_FALSE(predict_view(Pose{}, intrinsics(), 640, 480, marker_at(1.3, 0, 2.0, 0.0)).visible);  // u = 645
  VisibilityConfig wide;
  wide.margin = 0;
  EXPECT_TRUE(predict_view(Pose{}, intrinsics(), 640, 480, marker_at(1.2, 0, 2.0, 0.0), wide).visible);  // u = 620
  const MarkerView behind = predict_view(Pose{}, intrinsics(), 640, 480, marker_at(0, 0, -2.0, 0.0));
  EXPECT_FALSE(behind.visible);
  EXPECT_LT(behind.depth, 0);
}

TEST(Visibility, ChecksItsArguments) {
  Eigen::Matrix3d K = intrinsics();
  K(0, 0) = 0;
  EXPECT_THROW(predict_view(Pose{}, K, 640, 480, Pose{}), std::invalid_argument);
  EXPECT_THROW(predict_view(Pose{}, intrinsics(), 0, 480, Pose{}), std::invalid_argument);
  VisibilityConfig bad;
  bad.max_angle = 2.0;
  EXPECT_THROW(predict_view(Pose{}, intrinsics(), 640, 480, Pose{}, bad), std::invalid_argument);
  Pose nan;
  nan.position(0) = std::nan("");
  EXPECT_THROW(predict_view(Pose{}, intrinsics(), 640, 480, nan), std::invalid_argument);
}

TEST(Visibility, ObserverPredictsWhereItDetects) {
  sim::Plant plant("manipulator6_markers");
  MarkerObserverConfig settings;
  settings.use_previous_pose = false;
  MarkerObserver observer(plant, "scene_camera", 640, 480, {}, settings);
  sim::ConfigurationCheck check(plant);
  Vector q(6);
  q << 0.4, -0.3, 0.6, 0.2, -0.4, 0.3;
  plant.set_joint_positions(q);
  const sim::ConfigurationReport report = check.check(q);
  std::vector<Pose> poses;
  for (Index i = 0; i < report.marker_positions.rows(); ++i) {
    const Eigen::Quaterniond w(report.marker_orientations(i, 0), report.marker_orientations(i, 1),
                               report.marker_orientations(i, 2), report.marker_orientations(i, 3));
    Pose p;
    p.rotation = w.toRotationMatrix();
    p.position = report.marker_positions.row(i).transpose();
    poses.push_back(p);
  }
  const auto views = observer.predict_views(poses);
  const MarkerFrame frame = observer.observe();
  int compared = 0;
  for (const TagDetection& d : frame.detections) {
    const MarkerView& v = views[static_cast<std::size_t>(d.id)];
    const Eigen::Vector2d centre = d.center;
    EXPECT_LT((centre - Eigen::Vector2d(v.u, v.v)).norm(), 1.5) << "tag " << d.id;
    EXPECT_TRUE(v.visible) << "tag " << d.id;
    ++compared;
  }
  EXPECT_GE(compared, 4);
}

}  // namespace
}  // namespace myoctl::vision
