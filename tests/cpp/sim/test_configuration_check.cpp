// ConfigurationCheck: no contact at home, a folded elbow and an arm in the
// floor collide, marker poses match the plant's own at the same posture, the
// plant is untouched, and arguments are checked.
#include <gtest/gtest.h>

#include "myoctl/sim/configuration_check.h"

namespace myoctl::sim {
namespace {

Vector joints(std::initializer_list<double> q) {
  Vector v(static_cast<Index>(q.size()));
  Index i = 0;
  for (double x : q) v[i++] = x;
  return v;
}

TEST(ConfigurationCheck, HomeIsFreeAndFoldingOrDivingCollides) {
  Plant plant("manipulator6_markers");
  ConfigurationCheck check(plant);
  EXPECT_FALSE(check.check(Vector::Zero(6)).collides());
  // Shoulder forward, elbow and wrist folded back: the hand into link1,
  // clear of the floor (a self-collision).
  const auto folded = check.check(joints({0, 0.8, 2.3, 0, 2.0, 0}));
  ASSERT_EQ(folded.contacts.size(), 1u);
  EXPECT_EQ(folded.contacts[0], std::make_pair(std::string("link1_geom"), std::string("link6_geom")));
  // The shoulder pitched down as far as it goes and the elbow further: the
  // forearm into the floor.
  const auto floor = check.check(joints({0, 1.8, 1.2, 0, 0, 0}));
  ASSERT_TRUE(floor.collides());
  bool hits_floor = false;
  for (const auto& [a, b] : floor.contacts) hits_floor |= a == "floor" || b == "floor";
  EXPECT_TRUE(hits_floor);
}

TEST(ConfigurationCheck, MarkerPosesMatchThePlantAndThePlantIsUntouched) {
  Plant plant("manipulator6_markers");
  ConfigurationCheck check(plant);
  const Vector q = joints({0.3, -0.4, 0.5, 0.2, -0.3, 0.1});
  const Vector before = plant.ground_truth().marker_positions.row(6).transpose();
  const auto report = check.check(q);
  EXPECT_EQ(Vector(plant.ground_truth().marker_positions.row(6).transpose()), before);
  plant.set_joint_positions(q);
  EXPECT_LT((report.marker_positions - plant.ground_truth().marker_positions).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((report.marker_orientations - plant.ground_truth().marker_orientations).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ConfigurationCheck, ChecksItsArguments) {
  Plant plant("manipulator6_markers");
  ConfigurationCheck check(plant);
  EXPECT_THROW(check.check(Vector::Zero(5)), std::invalid_argument);
  try {
    check.check(joints({0, 2.0, 0, 0, 0, 0}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint2"), std::string::npos);
  }
  EXPECT_THROW(check.check(joints({0, std::nan(""), 0, 0, 0, 0})), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::sim
