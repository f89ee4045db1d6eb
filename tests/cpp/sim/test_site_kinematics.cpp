// SiteKinematics: its position is the plant's own site position at the same
// posture, its Jacobian matches central differences, the plant is untouched,
// arguments are checked; and the Plant's evaluation queries (site_position,
// body_pose, contact_pairs) read the live scene.
#include <gtest/gtest.h>

#include <cmath>

#include "myoctl/sim/site_kinematics.h"
#include "../support/error_message.h"

namespace myoctl::sim {
namespace {

Vector arm_pose() {
  Vector q(4);
  q << 0.6, 0.3, -0.4, 1.1;  // sh_flex, sh_abd, sh_rot, elbow: reaching over the table
  return q;
}

TEST(SiteKinematics, PositionIsThePlantsSiteAndThePlantIsUntouched) {
  Plant plant("arm4_reach");
  SiteKinematics kin(plant, "grasp_center");
  EXPECT_EQ(kin.n_joints(), 4);
  const Vector before = plant.site_position("grasp_center");
  Vector x(3);
  kin.position(arm_pose(), x);
  EXPECT_EQ(plant.site_position("grasp_center"), before);
  plant.set_joint_positions(arm_pose());
  EXPECT_LT((x - plant.site_position("grasp_center")).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SiteKinematics, JacobianMatchesCentralDifferences) {
  Plant plant("arm4_reach");
  SiteKinematics kin(plant, "grasp_center");
  const Vector q = arm_pose();
  Vector x(3), xp(3), xm(3);
  Matrix J(3, 4);
  kin.jacobian(q, x, J);
  const double h = 1e-6;
  for (Index k = 0; k < 4; ++k) {
    Vector qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    kin.position(qp, xp);
    kin.position(qm, xm);
    const Vector fd = (xp - xm) / (2 * h);
    EXPECT_LT((J.col(k) - fd).cwiseAbs().maxCoeff(), 1e-7) << "column " << k;
  }
  // An arm of 0.38 m reach: every column is a lever arm shorter than that.
  EXPECT_LT(J.colwise().norm().maxCoeff(), 0.45);
}

TEST(SiteKinematics, ChecksItsArguments) {
  Plant plant("arm4_reach");
  EXPECT_NE(test::invalid_argument_message([&] { SiteKinematics(plant, "no_such_site"); }).find("grasp_center"),
            std::string::npos);
  SiteKinematics kin(plant, "grasp_center");
  Vector x(3), wrong(2);
  Matrix J(3, 4), J_wrong(3, 3);
  EXPECT_NE(test::invalid_argument_message([&] { kin.position(Vector::Zero(3), x); }).find("joint_positions"),
            std::string::npos);
  Vector q = arm_pose();
  q[1] = std::nan("");
  EXPECT_NE(test::invalid_argument_message([&] { kin.position(q, x); }).find("joint_positions"), std::string::npos);
  EXPECT_NE(test::invalid_argument_message([&] { kin.position(arm_pose(), wrong); }).find("out"), std::string::npos);
  EXPECT_NE(test::invalid_argument_message([&] { kin.jacobian(arm_pose(), x, J_wrong); }).find("out"),
            std::string::npos);
}

TEST(PlantScene, BodyPoseSitePositionAndContacts) {
  Plant plant("arm4_reach");
  // The chess piece stands on the table at (0.26, 0, 0.40), upright.
  const auto [pos, quat] = plant.body_pose("chess_piece");
  EXPECT_NEAR(pos[0], 0.26, 1e-3);
  EXPECT_NEAR(pos[1], 0.0, 1e-3);
  EXPECT_NEAR(pos[2], 0.40, 2e-3);
  EXPECT_NEAR(quat[0], 1.0, 1e-6);
  EXPECT_NEAR(plant.site_position("target_box")[2], 0.52, 1e-9);
  // After a few steps it rests on the table top (it settles onto it).
  for (int k = 0; k < 5; ++k) plant.step(plant.home_command());
  bool on_table = false;
  for (const auto& [a, b] : plant.contact_pairs()) on_table |= (a == "table_top" && b == "piece_foot") ||
                                                                (a == "piece_foot" && b == "table_top");
  EXPECT_TRUE(on_table);
  EXPECT_NE(test::invalid_argument_message([&] { plant.body_pose("nope"); }).find("chess_piece"), std::string::npos);
  EXPECT_NE(test::invalid_argument_message([&] { plant.site_position("nope"); }).find("target_box"),
            std::string::npos);
}

}  // namespace
}  // namespace myoctl::sim
