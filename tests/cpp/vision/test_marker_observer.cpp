// Marker observation on a test scene and on the bundled manipulator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "myoctl/vision/marker_observer.h"
#include "tag_scene.h"

namespace myoctl::vision {
namespace {

using testing::SceneOptions;

TEST(VisionMarkerObserver, ReportsOnlyTheMarkersItSawWithGroundTruthForAll) {
  const testing::TempDir dir("myoctl_vision_obs_");
  SceneOptions options;
  options.tags = {{"a", 1, 0.12}, {"b", 2, 0.08}};
  sim::Plant plant(testing::write_tag_scene(dir, options));
  MarkerObserver observer(plant, "cam", 640, 480);
  ASSERT_EQ(observer.markers().size(), 2u);
  EXPECT_EQ(observer.markers()[0].site, "marker_a");
  EXPECT_EQ(observer.markers()[0].tag_id, 1);
  EXPECT_DOUBLE_EQ(observer.markers()[1].tag_size, 0.08);

  const Pose camera = observer.renderer().camera_pose(observer.camera());
  const Eigen::Matrix3d facing = testing::frame_from_z(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  Pose a, b;
  a.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix() * facing;
  a.position = Eigen::Vector3d(-0.2, 0.1, 1.4);
  b.rotation = facing;
  b.position = Eigen::Vector3d(3.0, 0.0, 1.0);  // far outside the view
  testing::set_mocap_pose(plant, "a", camera * a);
  testing::set_mocap_pose(plant, "b", camera * b);

  const MarkerFrame frame = observer.observe();
  EXPECT_EQ(frame.poses.size(), 1u);
  ASSERT_EQ(frame.poses.count("marker_a"), 1u);
  EXPECT_EQ(frame.poses.count("marker_b"), 0u);  // absent, never invented
  ASSERT_EQ(frame.ground_truth.size(), 2u);
  const Pose& truth = frame.ground_truth.at("marker_a");
  const ObservedMarker& seen = frame.poses.at("marker_a");
  EXPECT_EQ(seen.tag_id, 1);
  EXPECT_LT((seen.pose.position - truth.position).norm(), 0.003);
  EXPECT_LT(rotation_angle(seen.pose.rotation, truth.rotation), 1.0 * M_PI / 180.0);
  EXPECT_LT((frame.ground_truth.at("marker_b").position - (camera * b).position).norm(), 1e-9);
  EXPECT_GT(frame.render_seconds, 0.0);
  EXPECT_GT(frame.detect_seconds, 0.0);
  EXPECT_TRUE(frame.image.data.empty());

  // Next frame: b comes into view, a leaves it.
  b.position = Eigen::Vector3d(0.15, -0.1, 1.2);
  a.position = Eigen::Vector3d(0.0, 0.0, -1.0);  // behind the camera
  testing::set_mocap_pose(plant, "a", camera * a);
  testing::set_mocap_pose(plant, "b", camera * b);
  const MarkerFrame next = observer.observe();
  EXPECT_EQ(next.poses.count("marker_a"), 0u);
  ASSERT_EQ(next.poses.count("marker_b"), 1u);
  EXPECT_LT((next.poses.at("marker_b").pose.position - next.ground_truth.at("marker_b").position).norm(), 0.003);
}

TEST(VisionMarkerObserver, BadMarkersOrCameraAreInvalidArguments) {
  const testing::TempDir dir("myoctl_vision_obsbad_");
  sim::Plant plant(testing::write_tag_scene(dir));
  EXPECT_THROW(MarkerObserver(plant, "nope", 64, 48), std::invalid_argument);
  EXPECT_THROW(MarkerObserver(plant, 3, 64, 48), std::invalid_argument);
  EXPECT_THROW(MarkerObserver(plant, 0, 64, 48, {{"marker_missing", 1, 0.1}}), std::invalid_argument);
  EXPECT_THROW(MarkerObserver(plant, 0, 64, 48, {{"marker_tag", 1, 0.1}, {"marker_tag", 2, 0.1}}),
               std::invalid_argument);
  EXPECT_THROW(MarkerObserver(plant, 0, 64, 48, {{"marker_tag", 1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(MarkerObserver(plant, 0, 64, 48, {{"marker_tag", 600, 0.1}}), std::invalid_argument);
  MarkerObserverConfig s;
  s.family = "tag99";
  EXPECT_THROW(MarkerObserver(plant, 0, 64, 48, {}, s), std::invalid_argument);
}

TEST(VisionMarkerObserver, SevenMarkersOfManipulator6AreFoundFromTheDefaultCameraAtHome) {
  sim::Plant plant("manipulator6_markers");
  plant.home();
  const std::vector<MarkerSpec> tagged = tagged_markers(plant.model());
  ASSERT_EQ(tagged.size(), 7u);
  // The default camera: the model's first (and only) camera.
  ASSERT_GE(plant.model().ncam, 1);
  MarkerObserver observer(plant, 0, 640, 480);
  const MarkerFrame frame = observer.observe();
  ASSERT_EQ(frame.ground_truth.size(), 7u);
  for (const MarkerSpec& m : tagged) {
    ASSERT_EQ(frame.poses.count(m.site), 1u) << m.site << " (tag " << m.tag_id << ") not found";
    const ObservedMarker& seen = frame.poses.at(m.site);
    const Pose& truth = frame.ground_truth.at(m.site);
    EXPECT_EQ(seen.tag_id, m.tag_id);
    // 60 mm tags about 2 m away (~21 px wide): a few mm, and the flip
    // ambiguity can tilt a face-on tag by a few degrees.
    EXPECT_LT((seen.pose.position - truth.position).norm(), 0.015) << m.site;
    EXPECT_LT(rotation_angle(seen.pose.rotation, truth.rotation), 10.0 * M_PI / 180.0) << m.site;
  }
  EXPECT_EQ(frame.detections.size(), 7u);
}

}  // namespace
}  // namespace myoctl::vision
