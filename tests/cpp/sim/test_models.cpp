// Every bundled model: loads, documents itself, survives random commands,
// moves its marker across the workspace it states; the tagged models show
// their markers to their cameras.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "myoctl/core/rng.h"
#include "myoctl/sim/configuration_check.h"
#include "myoctl/sim/model_files.h"
#include "myoctl/sim/plant.h"

namespace myoctl::sim {
namespace {

const char* const kModels[] = {"arm2_muscle4", "arm6_muscle12",        "arm7_pam17", "pam_pair",    "arm4_pam8",
                               "manipulator6_markers", "arm2_markers", "arm4_reach", "arm7_torque"};

Vector random_command(const Plant& p, Rng& rng) {
  Vector u(p.n_commands());
  for (Index i = 0; i < u.size(); ++i) u[i] = rng.uniform(p.command_min()[i], p.command_max()[i]);
  return u;
}

// The workspace measurement the models' comments state: from home, 40
// random commands (seed 0), each held 0.5 s; the extent (max - min per axis)
// of the workspace marker at the end of each hold. A hold that ends with the
// robot touching its scene (a contact not there at rest, e.g. the hand caught
// in arm4_reach's box) measures the obstacle, not the arm: it is not counted
// and the robot goes back home.
Vector measured_workspace(Plant& p) {
  Rng rng(0);
  const int hold = std::max(1, static_cast<int>(std::lround(0.5 / p.control_dt())));
  for (int k = 0; k < hold; ++k) p.step(p.home_command());
  const auto at_rest = p.contact_pairs();
  Vector lo = Vector::Constant(3, INFINITY), hi = Vector::Constant(3, -INFINITY);
  for (int n = 0; n < 40; ++n) {
    const Vector u = random_command(p, rng);
    for (int k = 0; k < hold; ++k) p.step(u);
    bool touches = false;
    for (const auto& pair : p.contact_pairs()) {
      touches |= std::find(at_rest.begin(), at_rest.end(), pair) == at_rest.end();
    }
    if (touches) {
      p.home();
      continue;
    }
    const Vector x = p.ground_truth().marker_positions.row(p.workspace_marker()).transpose();
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return hi - lo;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class ModelTest : public ::testing::TestWithParam<const char*> {};

TEST(Models, AllNineAreBundled) {
  const auto names = Plant::models();
  for (const char* m : kModels) EXPECT_NE(std::find(names.begin(), names.end(), m), names.end()) << m;
}

TEST_P(ModelTest, IsDocumentedAtItsTopWithItsMeasuredWorkspace) {
  const std::string text = read_file(find_model(GetParam()));
  ASSERT_EQ(text.rfind("<!--\n  " + std::string(GetParam()) + ": ", 0), 0u) << "no leading comment naming the model";
  const std::string comment = text.substr(0, text.find("-->"));
  for (const char* word : {"Workspace", "Physics step", "control period", "Sensors"}) {
    EXPECT_NE(comment.find(word), std::string::npos) << GetParam() << " comment lacks '" << word << "'";
  }
  Plant p(GetParam());
  const Vector& w = p.stated_workspace();
  char stated[64];
  std::snprintf(stated, sizeof(stated), "%.2f x %.2f x %.2f m", w[0], w[1], w[2]);
  EXPECT_NE(comment.find(stated), std::string::npos) << GetParam() << ": comment does not state " << stated;
}

TEST_P(ModelTest, StaysStableUnder1000RandomControlPeriods) {
  PlantConfig c;
  c.seed = 1;
  Plant p(GetParam(), c);
  Rng rng(42);
  double fastest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Observation& o = p.step(random_command(p, rng));  // throws if MuJoCo reports bad numbers
    const GroundTruth& t = p.ground_truth();
    ASSERT_TRUE(o.marker_positions.allFinite() && o.joint_positions.allFinite() && o.actuator_lengths.allFinite())
        << GetParam() << " period " << k;
    fastest = std::max(fastest, t.joint_velocities.cwiseAbs().maxCoeff());
    for (Index j = 0; j < p.n_pams(); ++j) {
      const Index i = p.pam_commands()[static_cast<std::size_t>(j)];
      const PamConfig& pp = p.pam_params(j);
      // PAMs only pull, and never beyond their limits.
      ASSERT_GE(t.pam_tensions[j], 0.0);
      ASSERT_LE(t.actuator_forces[i], 0.0) << p.command_names()[static_cast<std::size_t>(i)] << " pushes";
      ASSERT_NEAR(t.actuator_forces[i], -t.pam_tensions[j], 1e-9);
      ASSERT_GE(t.pressures[j], 0.0);
      ASSERT_LE(t.pressures[j], pp.p_max);
      if (t.pam_contractions[j] >= pam_max_contraction(pp)) {
        ASSERT_EQ(t.pam_tensions[j], 0.0);
      }
    }
  }
  EXPECT_LT(fastest, 50.0) << GetParam() << ": joints reached " << fastest << " rad/s";
  EXPECT_NEAR(p.observe().time, 1000 * p.control_dt(), 1e-6);
}

TEST_P(ModelTest, MovesItsMarkerAcrossTheStatedWorkspace) {
  Plant p(GetParam());
  const Vector stated = p.stated_workspace();
  ASSERT_GT(stated.maxCoeff(), 0.1) << GetParam() << " states no workspace";
  const Vector extent = measured_workspace(p);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(extent[a], 0.9 * stated[a]) << GetParam() << " axis " << a << ": " << extent.transpose();
    EXPECT_LE(extent[a], 1.2 * stated[a] + 0.02) << GetParam() << " axis " << a << " states too little: "
                                                  << extent.transpose();
  }
}

// The tracking arms must be well posed for a learner that sees the hand and
// the muscle lengths only: each command has one resting posture, whatever
// posture the arm starts from (no snapping to a joint limit under
// co-contraction, no neutral drift). The distal joints of arm6_muscle12 are
// soft, hence the 5 s hold.
class RestingPostureTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RestingPostureTest, EachCommandRestsAtOnePostureWhereverTheArmStarts) {
  Plant p(GetParam());
  const Index n = p.n_commands();
  const int hold = static_cast<int>(std::lround(5.0 / p.control_dt()));
  const int push = static_cast<int>(std::lround(1.0 / p.control_dt()));
  Rng rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Vector u = random_command(p, rng);
    Vector lo = Vector::Constant(3, INFINITY), hi = Vector::Constant(3, -INFINITY);
    for (Index start = 0; start < n; ++start) {  // start from each muscle alone at full activation
      Vector pre = p.command_min();
      pre[start] = p.command_max()[start];
      for (int k = 0; k < push; ++k) p.step(pre);
      for (int k = 0; k < hold; ++k) p.step(u);
      const Vector x = p.ground_truth().marker_positions.row(p.workspace_marker()).transpose();
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    worst = std::max(worst, (hi - lo).norm());
  }
  EXPECT_LT(worst, 0.01) << GetParam() << ": resting postures of one command spread over " << worst << " m";
}

INSTANTIATE_TEST_SUITE_P(TrackingArms, RestingPostureTest, ::testing::Values("arm2_muscle4", "arm6_muscle12"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

INSTANTIATE_TEST_SUITE_P(Bundled, ModelTest, ::testing::ValuesIn(kModels),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

// Where a marker appears in a camera image of width x height pixels, and the
// angle between the tag's normal (site z) and the direction to the camera.
struct View {
  double u, v, depth, angle_deg;
};
View view(const Plant& p, const std::string& camera, const Marker& mk, int width, int height) {
  const mjModel& m = p.model();
  const mjData& d = p.data();
  const int c = mj_name2id(&m, mjOBJ_CAMERA, camera.c_str());
  EXPECT_GE(c, 0) << camera;
  const double* cp = d.cam_xpos + 3 * c;
  const double* R = d.cam_xmat + 9 * c;  // columns: camera x (right), y (up), z (backwards)
  const double* x = d.site_xpos + 3 * mk.site;
  const double* S = d.site_xmat + 9 * mk.site;
  const double r[3] = {x[0] - cp[0], x[1] - cp[1], x[2] - cp[2]};
  const double xc = R[0] * r[0] + R[3] * r[1] + R[6] * r[2];
  const double yc = R[1] * r[0] + R[4] * r[1] + R[7] * r[2];
  const double zc = R[2] * r[0] + R[5] * r[1] + R[8] * r[2];
  const double f = 0.5 * height / std::tan(0.5 * m.cam_fovy[c] * M_PI / 180.0);
  const double dist = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double facing = -(S[2] * r[0] + S[5] * r[1] + S[8] * r[2]) / dist;
  return {0.5 * width + f * xc / -zc, 0.5 * height - f * yc / -zc, -zc, std::acos(facing) * 180 / M_PI};
}

TEST(Models, ManipulatorShowsItsSevenTagsToTheFixedCamera) {
  Plant p("manipulator6_markers");
  ASSERT_EQ(p.markers().size(), 7u);
  ASSERT_EQ(p.camera_names(), std::vector<std::string>{"scene_camera"});
  for (int id = 0; id < 7; ++id) {
    const Marker& mk = p.markers()[static_cast<std::size_t>(id)];
    EXPECT_EQ(mk.tag_id, id) << mk.name;
    EXPECT_DOUBLE_EQ(mk.tag_size, 0.06);
    const View v = view(p, "scene_camera", mk, 640, 480);
    EXPECT_GT(v.u, 20);
    EXPECT_LT(v.u, 620);
    EXPECT_GT(v.v, 20);
    EXPECT_LT(v.v, 460);
    EXPECT_NEAR(v.depth, 2.0, 0.2) << mk.name;
    EXPECT_LT(v.angle_deg, 25.0) << mk.name << " turns away from the camera at home";
  }
}

TEST(Models, Arm2MarkersShowsItsThreeTagsToTheFixedCameraAtEverySafePosture) {
  Plant p("arm2_markers");
  ConfigurationCheck check(p);
  ASSERT_EQ(p.markers().size(), 3u);
  Rng rng(3);
  int postures = 0;
  while (postures < 20) {
    Vector q(2);
    q << rng.uniform(-1.6, 1.6), rng.uniform(-2.3, 2.3);
    if (check.check(q).collides()) continue;  // in the floor
    ++postures;
    p.set_joint_positions(q);
    for (int id = 0; id < 3; ++id) {
      const Marker& mk = p.markers()[static_cast<std::size_t>(id)];
      EXPECT_EQ(mk.tag_id, id);
      const View v = view(p, "scene_camera", mk, 640, 480);
      EXPECT_NEAR(v.depth, 2.0, 0.2) << mk.name;
      EXPECT_LT(v.angle_deg, 25.0) << mk.name;  // pitch joints keep the tags facing the camera
      EXPECT_GT(v.u, 0);
      EXPECT_LT(v.u, 640);
      EXPECT_GT(v.v, 0);
      EXPECT_LT(v.v, 480);
    }
  }
}

TEST(Models, ArmHandTagFacesTheHeadCameraWhenReachingForward) {
  Plant p("arm7_pam17");
  ASSERT_EQ(p.markers().size(), 1u);
  EXPECT_EQ(p.markers()[0].name, "marker_hand");
  EXPECT_EQ(p.markers()[0].tag_id, 10);
  EXPECT_DOUBLE_EQ(p.markers()[0].tag_size, 0.06);
  ASSERT_EQ(p.camera_names(), (std::vector<std::string>{"overview", "head_camera"}));  // overview: videos
  Vector q = Vector::Zero(7);
  q[0] = 0.8;  // shoulder flexed forward
  q[3] = 0.8;  // elbow bent
  p.set_joint_positions(q);
  const View v = view(p, "head_camera", p.markers()[0], 640, 480);
  EXPECT_GT(v.u, 0);
  EXPECT_LT(v.u, 640);
  EXPECT_GT(v.v, 0);
  EXPECT_LT(v.v, 480);
  EXPECT_LT(v.angle_deg, 60.0);
}

TEST(Models, ReachingSceneRestsOnTheTable) {
  Plant p("arm4_reach");
  const mjModel& m = p.model();
  const int piece = mj_name2id(&m, mjOBJ_BODY, "chess_piece");
  ASSERT_GE(piece, 0);
  ASSERT_GE(mj_name2id(&m, mjOBJ_SITE, "target_box"), 0);
  ASSERT_GE(mj_name2id(&m, mjOBJ_SITE, "target_piece"), 0);
  const Eigen::Vector3d start(p.data().xpos + 3 * piece);
  for (int k = 0; k < 200; ++k) p.step(p.home_command());  // 2 s
  const Eigen::Vector3d end(p.data().xpos + 3 * piece);
  EXPECT_LT((end - start).norm(), 2e-3) << "the chess piece does not stand still";
  // The hand is above the table at home and can reach the piece and the box.
  const double hand_z = p.ground_truth().marker_positions(0, 2);
  EXPECT_GT(hand_z, 0.40);
  const Eigen::Vector3d shoulder(p.data().xpos + 3 * mj_name2id(&m, mjOBJ_BODY, "upper_arm"));
  for (const char* target : {"target_box", "target_piece"}) {
    const Eigen::Vector3d t(p.data().site_xpos + 3 * mj_name2id(&m, mjOBJ_SITE, target));
    EXPECT_LT((t - shoulder).norm(), 0.37) << target << " is out of reach";
  }
}

// The hand has a thumb opposite two fingers with room for the chess piece
// between them at grasp_center: the piece's stem (radius 9 mm) clears each.
TEST(Models, ReachingHandHasRoomForThePieceBetweenThumbAndFingers) {
  Plant p("arm4_reach");
  const mjModel& m = p.model();
  const int forearm = mj_name2id(&m, mjOBJ_BODY, "forearm");
  const int grasp = mj_name2id(&m, mjOBJ_SITE, "grasp_center");
  ASSERT_GE(grasp, 0);
  ASSERT_EQ(m.site_bodyid[grasp], forearm);
  const Eigen::Vector3d c(m.site_pos + 3 * grasp);
  for (const char* name : {"hand_geom", "finger_index", "finger_middle", "thumb"}) {
    const int g = mj_name2id(&m, mjOBJ_GEOM, name);
    ASSERT_GE(g, 0) << name;
    EXPECT_EQ(m.geom_bodyid[g], forearm) << name;
    EXPECT_EQ(m.geom_contype[g], 1) << name;
    if (m.geom_type[g] != mjGEOM_CAPSULE) continue;
    // Distance from grasp_center to the capsule's surface, in the forearm frame.
    const Eigen::Vector3d at(m.geom_pos + 3 * g);
    Eigen::Quaterniond q(m.geom_quat[4 * g], m.geom_quat[4 * g + 1], m.geom_quat[4 * g + 2], m.geom_quat[4 * g + 3]);
    const Eigen::Vector3d axis = q * Eigen::Vector3d::UnitZ();
    const double half = m.geom_size[3 * g + 1], radius = m.geom_size[3 * g];
    const double s = std::clamp((c - at).dot(axis), -half, half);
    const double clearance = (c - (at + s * axis)).norm() - radius;
    EXPECT_GT(clearance, 0.009) << name << " leaves no room for the piece's stem";
    EXPECT_LT(clearance, 0.02) << name << " is too far to hold the piece";
  }
}

// The box task's object starts in the hand at grasp_center, is carried by
// the weld "grasp" and falls when it is released.
TEST(Models, ReachingObjectIsCarriedUntilReleased) {
  Plant p("arm4_reach");
  const mjModel& m = p.model();
  const int object = mj_name2id(&m, mjOBJ_BODY, "object");
  const int grasp = mj_name2id(&m, mjOBJ_SITE, "grasp_center");
  ASSERT_GE(object, 0);
  auto gap = [&] {
    return (Eigen::Vector3d(p.data().xpos + 3 * object) - Eigen::Vector3d(p.data().site_xpos + 3 * grasp)).norm();
  };
  EXPECT_LT(gap(), 1e-4) << "the home keyframe puts the object at grasp_center";
  EXPECT_TRUE(p.equality_active("grasp"));
  Vector reach = p.home_command();
  reach[0] += 0.4;  // swing the arm forward: the object goes along
  for (int k = 0; k < 150; ++k) p.step(reach);
  EXPECT_LT(gap(), 2e-3);
  const double z_held = p.data().xpos[3 * object + 2];
  p.set_equality_active("grasp", false);
  EXPECT_FALSE(p.equality_active("grasp"));
  for (int k = 0; k < 100; ++k) p.step(reach);
  EXPECT_LT(p.data().xpos[3 * object + 2], z_held - 0.05) << "released, it falls";
  EXPECT_GT(gap(), 0.05);
  p.clear_faults();
  EXPECT_TRUE(p.equality_active("grasp"));
  try {
    p.set_equality_active("glue", true);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("name: no equality constraint 'glue'; known: grasp"), std::string::npos)
        << e.what();
  }
}

// The box is a body of its own, so the ds_reaching experiment can move it in
// the table plane between demonstrations and during a motion (Fig. 6).
TEST(Models, ReachingSceneBoxMovesInTheTablePlane) {
  Plant p("arm4_reach");
  const mjModel& m = p.model();
  const int site = mj_name2id(&m, mjOBJ_SITE, "target_box");
  const int wall = mj_name2id(&m, mjOBJ_GEOM, "box_wall_px");
  const int piece = mj_name2id(&m, mjOBJ_BODY, "chess_piece");
  const Eigen::Vector3d target(p.data().site_xpos + 3 * site), wall_at(p.data().geom_xpos + 3 * wall);
  const Eigen::Vector3d piece_at(p.data().xpos + 3 * piece);
  const Vector shift{{0.05, 0.03, 0.0}}, identity{{1.0, 0.0, 0.0, 0.0}};
  p.set_body_offset("box", shift, identity);
  EXPECT_LT((Eigen::Vector3d(p.data().site_xpos + 3 * site) - target - shift).norm(), 1e-12);
  EXPECT_LT((Eigen::Vector3d(p.data().geom_xpos + 3 * wall) - wall_at - shift).norm(), 1e-12);
  for (int k = 0; k < 100; ++k) p.step(p.home_command());
  EXPECT_LT((Eigen::Vector3d(p.data().site_xpos + 3 * site) - target - shift).norm(), 1e-12) << "the box stays put";
  EXPECT_LT((Eigen::Vector3d(p.data().xpos + 3 * piece) - piece_at).norm(), 2e-3) << "the piece is not disturbed";
  p.clear_faults();
  EXPECT_LT((Eigen::Vector3d(p.data().site_xpos + 3 * site) - target).norm(), 1e-12);
}

}  // namespace
}  // namespace myoctl::sim

namespace myoctl::sim {
namespace {

// arm4_pam8 against what the pam_vrc paper states of its robot: 700 g moving
// mass, up to 1.2 kN per muscle, accelerations up to 28k deg/s^2, desired
// pressure capped at 3 bar, 0.036 deg encoders.
TEST(Models, Arm4Pam8HasThePapersMassForcesEncodersAndPressureCap) {
  Plant p("arm4_pam8");
  const mjModel& m = p.model();
  double moving = 0.0;  // the arm beyond the turret (the base yaw stage)
  for (const char* body : {"upper_arm", "forearm", "hand"}) moving += m.body_mass[mj_name2id(&m, mjOBJ_BODY, body)];
  EXPECT_NEAR(moving, 0.70, 0.005);
  for (Index i = 0; i < 6; ++i)  // base, shoulder and elbow PAMs: 1.2 kN at 3 bar, uncontracted
    EXPECT_NEAR(pam_static_force(p.pam_params(i), 3.0, 0.0), 1200.0, 30.0) << p.command_names()[i];
  EXPECT_NEAR(p.sensor_noise().joint_position_step * 180.0 / M_PI, 0.036, 1e-6);
  EXPECT_TRUE(p.clamps_commands());
  EXPECT_DOUBLE_EQ(p.command_max().maxCoeff(), 3.0);

  // The largest joint acceleration after a full pressure step (3 / 0 bar from
  // 1.5 / 1.5) on each joint in turn, away from the joint limits: within 1.5x
  // of the paper's 28k deg/s^2 (measured 35k on the base yaw).
  const double limits[] = {1.4, 1.4, 1.4, 1.2};
  double peak = 0.0;
  for (Index j = 0; j < 4; ++j) {
    for (const double sign : {1.0, -1.0}) {
      p.reset();
      Vector u = Vector::Constant(8, 1.5);
      for (int k = 0; k < 100; ++k) p.step(u);
      u[2 * j] = 1.5 + 1.5 * sign;
      u[2 * j + 1] = 1.5 - 1.5 * sign;
      for (int k = 0; k < 40; ++k) {
        p.step(u);
        const DynamicsSample d = p.ground_truth().dynamics;
        if (std::abs(d.joint_positions[j]) < limits[j] - 0.1)
          peak = std::max(peak, std::abs(d.joint_accelerations[j]) * 180.0 / M_PI);
      }
    }
  }
  EXPECT_GT(peak, 28000.0 / 1.5);
  EXPECT_LT(peak, 28000.0 * 1.5);
}

}  // namespace
}  // namespace myoctl::sim
