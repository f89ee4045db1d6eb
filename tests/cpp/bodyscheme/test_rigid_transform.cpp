// Relative transforms, the 12 components and their re-normalisation, the
// errors of Eqs. 5–7 and the pose check.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "myoctl/bodyscheme/rigid_transform.h"
#include "planar_chain.h"

namespace myoctl::bodyscheme {
namespace {

using testing::rotation;

TEST(RigidTransform, RelativeTransformComposesBack) {
  Pose a, b;
  a.rotation = rotation({1, 2, 3}, 0.7);
  a.position = {0.1, 0.2, 1.0};
  b.rotation = rotation({-1, 0, 2}, 1.9);
  b.position = {-0.3, 0.0, 1.4};
  const Pose z = relative_transform(a, b);
  const Pose back = a * z;
  EXPECT_LT((back.rotation - b.rotation).norm(), 1e-12);
  EXPECT_LT((back.position - b.position).norm(), 1e-12);
}

TEST(RigidTransform, ComponentsRoundTripAndRenormalise) {
  Pose z;
  z.rotation = rotation({0, 1, 1}, 2.5);
  z.position = {0.4, -0.1, 0.2};
  const auto c = to_components(z);
  const Pose back = from_components(c);
  EXPECT_LT((back.rotation - z.rotation).norm(), 1e-12);
  EXPECT_EQ(back.position, z.position);
  // A perturbed rotation matrix comes back to the nearest rotation.
  Eigen::Matrix3d m = z.rotation;
  m(0, 1) += 0.05;
  m(2, 2) -= 0.03;
  const Eigen::Matrix3d r = nearest_rotation(m);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r - z.rotation).norm(), 0.08);
  // A reflection becomes a proper rotation.
  EXPECT_NEAR(nearest_rotation(-Eigen::Matrix3d::Identity()).determinant(), 1.0, 1e-12);
}

TEST(RigidTransform, ErrorsAreDistanceAndAngle) {
  Pose a, b;
  b.rotation = rotation({0, 0, 1}, 0.3);
  b.position = {0.03, 0.04, 0};
  const TransformError e = transform_error(a, b);
  EXPECT_NEAR(e.translation, 0.05, 1e-15);
  EXPECT_NEAR(e.rotation, 0.3, 1e-12);
}

TEST(RigidTransform, CheckPoseNamesTheArgument) {
  Pose p;
  p.rotation(0, 0) = 2.0;
  try {
    check_pose("observed[3]", p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observed[3]"), std::string::npos);
  }
  p = Pose{};
  p.position(1) = std::nan("");
  EXPECT_THROW(check_pose("p", p), std::invalid_argument);
  p = Pose{};
  p.rotation = -Eigen::Matrix3d::Identity();  // det -1
  EXPECT_THROW(check_pose("p", p), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::bodyscheme
