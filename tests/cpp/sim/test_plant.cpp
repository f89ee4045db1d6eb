#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "myoctl/core/rng.h"
#include "myoctl/sim/plant.h"

namespace myoctl::sim {
namespace {

Vector random_command(const Plant& p, Rng& rng) {
  Vector u(p.n_commands());
  for (Index i = 0; i < u.size(); ++i) u[i] = rng.uniform(p.command_min()[i], p.command_max()[i]);
  return u;
}

TEST(Plant, Arm2Muscle4LoadsWithFourMusclesAndAHandMarker) {
  Plant p("arm2_muscle4");
  EXPECT_EQ(p.n_commands(), 4);
  EXPECT_EQ(p.command_min(), Vector::Zero(4));
  EXPECT_EQ(p.command_max(), Vector::Ones(4));
  ASSERT_EQ(p.marker_names().size(), 1u);
  EXPECT_DOUBLE_EQ(p.control_dt(), 0.02);
  EXPECT_EQ(p.physics_steps_per_control(), 10);
  for (auto k : p.command_kinds()) EXPECT_EQ(k, ActuatorKind::kMuscle);
  EXPECT_EQ(p.n_pams(), 0);
  EXPECT_EQ(p.n_joints(), 2);
}

TEST(Plant, SameCommandsGiveIdenticalTrajectories) {
  Plant a("arm2_muscle4"), b("arm2_muscle4");
  Vector u(4);
  for (int k = 0; k < 200; ++k) {
    u << 0.5 * (1 + std::sin(0.1 * k)), 0.2, 0.5 * (1 + std::cos(0.07 * k)), 0.1;
    const Observation oa = a.step(u), ob = b.step(u);
    ASSERT_EQ(oa.marker_positions, ob.marker_positions) << "step " << k;
  }
}

TEST(Plant, SameSeedGivesIdenticalNoisyReadingsOnEveryModelKind) {
  // PAMs with noisy, quantised sensors; servos; torque motors.
  for (const char* model : {"pam_pair", "manipulator6_markers", "arm7_torque", "arm7_pam17"}) {
    PlantConfig c;
    c.seed = 11;
    Plant a(model, c), b(model, c);
    c.seed = 12;
    Plant other(model, c);
    Rng rng(5);
    bool differs = false;
    for (int k = 0; k < 30; ++k) {
      const Vector u = random_command(a, rng);
      const Observation& oa = a.step(u);
      const Observation& ob = b.step(u);
      const Observation& oc = other.step(u);
      ASSERT_EQ(oa.joint_positions, ob.joint_positions) << model << " step " << k;
      ASSERT_EQ(oa.marker_positions, ob.marker_positions) << model;
      ASSERT_EQ(oa.marker_orientations, ob.marker_orientations) << model;
      ASSERT_EQ(oa.pressures, ob.pressures) << model;
      ASSERT_EQ(oa.actuator_lengths, ob.actuator_lengths) << model;
      ASSERT_EQ(a.ground_truth().joint_positions, b.ground_truth().joint_positions) << model;
      // The noise does not feed back into the physics: the truth is the same
      // for another seed, the readings are not.
      ASSERT_EQ(a.ground_truth().joint_positions, other.ground_truth().joint_positions) << model;
      if (oa.joint_positions != oc.joint_positions || oa.marker_positions != oc.marker_positions ||
          oa.pressures != oc.pressures || oa.actuator_lengths != oc.actuator_lengths) {
        differs = true;
      }
    }
    EXPECT_TRUE(differs) << model << ": another seed gave the same noise";
  }
}

TEST(Plant, ResetWithTheSeedReplaysTheRun) {
  PlantConfig c;
  c.seed = 3;
  Plant p("arm4_pam8", c);
  Rng rng(1);
  std::vector<Vector> commands;
  for (int k = 0; k < 40; ++k) commands.push_back(random_command(p, rng));
  std::vector<Vector> first, pressures;
  for (const auto& u : commands) {
    first.push_back(p.step(u).joint_positions);
    pressures.push_back(p.observe().pressures);
  }
  p.reset(3);
  EXPECT_EQ(p.observe().time, 0.0);
  for (std::size_t k = 0; k < commands.size(); ++k) {
    ASSERT_EQ(p.step(commands[k]).joint_positions, first[k]) << k;
    ASSERT_EQ(p.observe().pressures, pressures[k]) << k;
  }
  p.reset(4);  // another noise stream, same physics
  EXPECT_EQ(p.seed(), 4u);
  int differs = 0;
  for (std::size_t k = 0; k < commands.size(); ++k) differs += p.step(commands[k]).pressures != pressures[k];
  EXPECT_GT(differs, 30);
}

TEST(Plant, EachMusclePullsTheHandItsOwnWay) {
  Plant p("arm2_muscle4");
  const Vector home = p.step(Vector::Zero(4)).marker_positions.row(0).transpose();
  const double sign[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};  // px, nx, py, ny
  for (int i = 0; i < 4; ++i) {
    p.reset();
    Vector u = Vector::Zero(4);
    u[i] = 1.0;
    Observation o;
    for (int k = 0; k < 100; ++k) o = p.step(u);
    const Vector d = o.marker_positions.row(0).transpose() - home;
    EXPECT_GT(sign[i][0] * d[0] + sign[i][1] * d[1], 0.1) << "muscle " << i << " moved the hand by " << d.transpose();
  }
}

TEST(Plant, DeadTimeDelaysTheCommand) {
  PlantConfig c;
  c.control_dt = 0.002;  // one physics step per control step
  c.dead_time = 0.02;    // 10 physics steps
  Plant p("arm2_muscle4", c);
  EXPECT_EQ(p.dead_time_steps(), 10);
  const Vector rest = p.observe().actuator_lengths;
  Vector u = Vector::Ones(4);
  u[1] = u[2] = u[3] = 0.0;
  for (int k = 0; k < 10; ++k) {
    const Observation o = p.step(u);
    // Nothing but gravity acts yet: the arm hangs at rest.
    EXPECT_NEAR((o.actuator_lengths - rest).norm(), 0.0, 1e-9) << "moved at step " << k;
  }
  Observation o;
  for (int k = 0; k < 50; ++k) o = p.step(u);
  EXPECT_GT((o.actuator_lengths - rest).norm(), 1e-4);
}

// A varying dead time: a command step arrives after between dead_time and
// dead_time + jitter, differently from period to period; the sensor noise
// stream is the same with or without it.
TEST(Plant, VaryingDeadTimeArrivesWithinItsBoundsAndVaries) {
  PlantConfig c;
  c.control_dt = 0.002;  // one physics step per control step
  c.dead_time = 0.01;    // 5 physics steps
  c.dead_time_jitter = 0.008;  // up to 4 more
  Plant p("arm2_muscle4", c);
  EXPECT_EQ(p.dead_time_jitter_steps(), 4);
  std::vector<int> arrivals;
  for (int trial = 0; trial < 40; ++trial) {
    Vector u = Vector::Zero(4);
    for (int k = 0; k < 12; ++k) p.step(u);  // every earlier step through
    u[0] = 0.5 + 0.01 * trial;
    int k = 0;
    while (p.step(u), p.ground_truth().applied_commands[0] != u[0]) ++k;
    arrivals.push_back(k);
  }
  const auto [lo, hi] = std::minmax_element(arrivals.begin(), arrivals.end());
  EXPECT_GE(*lo, 5);
  EXPECT_LE(*hi, 9);
  EXPECT_GT(*hi - *lo, 1);  // it varies
  EXPECT_THROW(Plant("arm2_muscle4", [] { PlantConfig b; b.dead_time_jitter = -1; return b; }()),
               std::invalid_argument);

  PlantConfig fixed = c, jittered = c;
  fixed.dead_time_jitter = 0.0;
  fixed.noise = jittered.noise = SensorNoise{};
  fixed.noise->length_std = jittered.noise->length_std = 1e-3;
  Plant a("arm2_muscle4", fixed), b("arm2_muscle4", jittered);
  const Vector still = Vector::Zero(4);  // the same applied command either way: the same noise draws
  for (int k = 0; k < 20; ++k) EXPECT_EQ(a.step(still).actuator_lengths, b.step(still).actuator_lengths);
}

// For each actuator type: a step in the command changes nothing (joint
// state, pressures, applied command) until the dead time has passed.
void expect_dead_time(const char* model, Index command, double value, int extra_steps) {
  PlantConfig c;
  c.control_dt = 0.001;  // finest: one physics step per control period at 1 ms models
  c.dead_time = 0.008;
  Plant p(model, c);
  ASSERT_EQ(p.physics_steps_per_control(), 1) << model;
  const int dead = p.dead_time_steps() + extra_steps;
  Vector u = p.home_command();
  for (int k = 0; k < 20; ++k) p.step(u);  // settle under the home command
  const Vector q0 = p.ground_truth().joint_positions;
  u[command] = value;
  for (int k = 0; k < dead; ++k) {
    p.step(u);
    ASSERT_EQ(p.ground_truth().applied_commands[command] == value, k >= p.dead_time_steps())
        << model << " step " << k;
    if (p.n_pams() > 0) {
      ASSERT_EQ(p.ground_truth().pressures.maxCoeff(), 0.0) << model << " step " << k;
    }
    const double moved = (p.ground_truth().joint_positions - q0).cwiseAbs().maxCoeff();
    ASSERT_LT(moved, 1e-5) << model << ": moved " << moved << " at step " << k << " of a dead time of " << dead;
  }
  for (int k = 0; k < 60; ++k) p.step(u);
  EXPECT_GT((p.ground_truth().joint_positions - q0).cwiseAbs().maxCoeff(), 1e-3) << model << " never moved";
}

TEST(Plant, DeadTimeHoldsBackEveryActuatorType) {
  // PAM: command dead time + the valve's own (10 ms in pam_pair).
  expect_dead_time("pam_pair", 0, 3.0, 10);
  // Torque motor.
  expect_dead_time("arm7_torque", 1, 30.0, 0);
}

TEST(Plant, DeadTimeHoldsBackServos) {
  PlantConfig c;
  c.control_dt = 0.002;
  c.dead_time = 0.03;  // 15 physics steps
  Plant p("manipulator6_markers", c);
  Vector u = p.home_command();
  for (int k = 0; k < 200; ++k) p.step(u);  // settle (the servo sags a little under gravity)
  const Vector q0 = p.ground_truth().joint_positions;
  u[0] += 0.5;  // yaw: no gravity, so only the command can move it
  for (int k = 0; k < 15; ++k) {
    p.step(u);
    ASSERT_NEAR(p.ground_truth().joint_positions[0], q0[0], 1e-6) << "step " << k;
  }
  for (int k = 0; k < 100; ++k) p.step(u);
  EXPECT_NEAR(p.ground_truth().joint_positions[0], q0[0] + 0.5, 0.02);
}

TEST(Plant, BadCommandsAreRejectedByEntry) {
  Plant p("arm2_muscle4");
  EXPECT_THROW(p.step(Vector::Zero(3)), std::invalid_argument);
  Vector u = Vector::Zero(4);
  u[2] = std::nan("");
  EXPECT_THROW(p.step(u), std::invalid_argument);
  u[2] = 1.5;
  try {
    p.step(u);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 2 (m_py)"), std::string::npos) << e.what();
  }
  u[2] = INFINITY;
  EXPECT_THROW(p.step(u), std::invalid_argument);
}

TEST(Plant, PamRobotClampsDesiredPressureAtItsLimitButRejectsNaN) {
  Plant p("pam_pair");
  ASSERT_TRUE(p.clamps_commands());
  EXPECT_EQ(p.command_max(), Vector::Constant(2, 3.0));
  Vector u(2);
  u << 10.0, -1.0;  // the valve interface saturates at [0, 3] bar
  for (int k = 0; k < 100; ++k) p.step(u);
  EXPECT_EQ(p.ground_truth().applied_commands, Vector((Vector(2) << 3.0, 0.0).finished()));
  EXPECT_LE(p.ground_truth().pressures.maxCoeff(), 3.0);
  EXPECT_GT(p.ground_truth().pressures[0], 2.9);
  u[0] = std::nan("");
  EXPECT_THROW(p.step(u), std::invalid_argument);
  // Models without the clamp reject out-of-range pressures.
  Plant arm("arm7_pam17");
  EXPECT_FALSE(arm.clamps_commands());
  Vector v = Vector::Zero(arm.n_commands());
  v[3] = 6.5;
  EXPECT_THROW(arm.step(v), std::invalid_argument);
}

TEST(Plant, CommandKindsAndRangesFollowTheActuators) {
  Plant servo("manipulator6_markers");
  for (Index i = 0; i < servo.n_commands(); ++i) {
    EXPECT_EQ(servo.command_kinds()[static_cast<std::size_t>(i)], ActuatorKind::kPositionServo);
    const int j = servo.model().actuator_trnid[2 * i];
    EXPECT_EQ(servo.command_min()[i], servo.model().jnt_range[2 * j]);  // the joint's range
    EXPECT_EQ(servo.command_max()[i], servo.model().jnt_range[2 * j + 1]);
  }
  Plant motor("arm7_torque");
  for (auto k : motor.command_kinds()) EXPECT_EQ(k, ActuatorKind::kMotor);
  EXPECT_EQ(motor.command_max()[0], 60.0);
  Plant pam("arm7_pam17");
  EXPECT_EQ(pam.n_pams(), 17);
  for (Index i = 0; i < pam.n_commands(); ++i) {
    EXPECT_EQ(pam.command_kinds()[static_cast<std::size_t>(i)], ActuatorKind::kPam);
    EXPECT_EQ(pam.command_max()[i], 6.0);
  }
}

TEST(Plant, PamParametersComeFromTheModelText) {
  Plant p("arm7_pam17");
  const PamConfig& flex = p.pam_params(0);  // pam_sh_flex
  EXPECT_DOUBLE_EQ(flex.radius, 0.008);
  EXPECT_DOUBLE_EQ(flex.rest_length, 0.40);
  EXPECT_DOUBLE_EQ(flex.home_contraction, 0.08);
  EXPECT_DOUBLE_EQ(flex.valve_dead_time, 0.015);  // from pam:defaults
  EXPECT_NEAR(flex.braid_angle, 23 * M_PI / 180, 1e-12);
  // At home each muscle has its stated contraction.
  for (Index k = 0; k < p.n_pams(); ++k) {
    EXPECT_NEAR(p.ground_truth().pam_contractions[k], p.pam_params(k).home_contraction, 1e-9) << k;
  }
  EXPECT_THROW(p.pam_params(17), std::invalid_argument);
}

TEST(Plant, ExactSensorsReadTheTruthAndNoisyOnesDoNot) {
  Plant exact("arm2_muscle4");
  ASSERT_TRUE(exact.sensor_noise().exact());
  exact.step(Vector::Constant(4, 0.3));
  EXPECT_EQ(exact.observe().joint_positions, exact.ground_truth().joint_positions);
  EXPECT_EQ(exact.observe().marker_positions, exact.ground_truth().marker_positions);
  EXPECT_EQ(exact.observe().actuator_lengths, exact.ground_truth().actuator_lengths);

  // pam_pair: encoder quantisation 0.036 deg, pressure 2.5 mbar steps + noise.
  Plant pair("pam_pair");
  const double step = pair.sensor_noise().joint_position_step;
  EXPECT_NEAR(step, 0.036 * M_PI / 180, 1e-7);
  Vector u(2);
  u << 2.0, 1.0;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Observation& o = pair.step(u);
    const double q = o.joint_positions[0], truth = pair.ground_truth().joint_positions[0];
    EXPECT_NEAR(q / step, std::round(q / step), 1e-9) << "not a whole count";
    worst = std::max(worst, std::abs(q - truth));
    const double pq = o.pressures[0] / 0.0025;
    EXPECT_NEAR(pq, std::round(pq), 1e-9);
  }
  EXPECT_LE(worst, 0.5 * step + 1e-12);
  EXPECT_GT(worst, 0.0);
}

TEST(Plant, MarkerNoiseHasTheModelsStandardDeviation) {
  Plant p("manipulator6_markers");
  const double sp = p.sensor_noise().marker_position_std, sr = p.sensor_noise().marker_rotation_std;
  ASSERT_GT(sp, 0);
  double sum2 = 0, ang2 = 0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const Observation& o = p.step(p.home_command());
    const GroundTruth& t = p.ground_truth();
    for (Index m = 0; m < p.n_markers(); ++m) {
      sum2 += (o.marker_positions.row(m) - t.marker_positions.row(m)).squaredNorm();
      const double dot = std::abs(o.marker_orientations.row(m).dot(t.marker_orientations.row(m)));
      const double angle = 2 * std::acos(std::min(1.0, dot));
      ang2 += angle * angle;
      EXPECT_NEAR(o.marker_orientations.row(m).norm(), 1.0, 1e-12);
      EXPECT_GE(o.marker_orientations(m, 0), 0.0);
      ++n;
    }
  }
  // E|d|^2 = 3 sigma^2 for the position and for the rotation vector.
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), sp, 0.1 * sp);
  EXPECT_NEAR(std::sqrt(ang2 / (3 * n)), sr, 0.1 * sr);
}

TEST(Plant, ObservationCarriesMarkerOrientationsOfTheSites) {
  Plant p("manipulator6_markers");
  const mjData& d = p.data();
  for (Index m = 0; m < p.n_markers(); ++m) {
    const int s = p.markers()[static_cast<std::size_t>(m)].site;
    mjtNum mat[9];
    const Eigen::Vector4d q = p.ground_truth().marker_orientations.row(m).transpose();
    mju_quat2Mat(mat, q.data());
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(mat[k], d.site_xmat[9 * s + k], 1e-12);
  }
}

TEST(Plant, HomeTeleportsToRestAndKeepsTime) {
  Plant p("manipulator6_markers");
  Rng rng(2);
  for (int k = 0; k < 50; ++k) p.step(random_command(p, rng));
  const double t = p.observe().time;
  p.home();
  EXPECT_EQ(p.observe().time, t);
  EXPECT_EQ(p.ground_truth().joint_velocities, Vector::Zero(6));
  const mjModel& m = p.model();
  const int key = mj_name2id(&m, mjOBJ_KEY, "home");
  for (Index j = 0; j < 6; ++j) EXPECT_EQ(p.ground_truth().joint_positions[j], m.key_qpos[key * m.nq + j]);
  EXPECT_EQ(p.ground_truth().applied_commands, p.home_command());
  // The home command holds the posture (up to the servos' gravity sag).
  for (int k = 0; k < 100; ++k) p.step(p.home_command());
  EXPECT_LT((p.ground_truth().joint_positions - p.home_command()).cwiseAbs().maxCoeff(), 0.03);
}

TEST(Plant, HomeVentsThePams) {
  Plant p("arm4_pam8");
  for (int k = 0; k < 50; ++k) p.step(Vector::Constant(8, 2.0));
  ASSERT_GT(p.ground_truth().pressures.minCoeff(), 1.0);
  p.home();
  EXPECT_EQ(p.ground_truth().pressures, Vector::Zero(8));
  EXPECT_EQ(p.ground_truth().joint_positions, Vector::Zero(4));
  // Vented, the arm stays hanging at home.
  for (int k = 0; k < 50; ++k) p.step(p.home_command());
  EXPECT_LT(p.ground_truth().joint_positions.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Plant, SetJointPositionsPlacesTheArmAndChecksRanges) {
  Plant p("arm4_reach");
  Vector q(4);
  q << 0.5, 0.3, 0.2, 1.0;
  p.set_joint_positions(q);
  EXPECT_EQ(p.ground_truth().joint_positions, q);
  q[3] = 3.0;  // elbow range is 0..2.2
  EXPECT_THROW(p.set_joint_positions(q), std::invalid_argument);
  EXPECT_THROW(p.set_joint_positions(Vector::Zero(3)), std::invalid_argument);
}

TEST(Plant, GeomShapeIsTheModelsGeometryAndNamesUnknownGeoms) {
  Plant p("arm4_reach");
  const GeomShape finger = p.geom_shape("finger_index");  // fromto 0.008 -0.021 -0.2 .. -0.25, radius 6 mm
  EXPECT_EQ(finger.type, "capsule");
  EXPECT_EQ(finger.body, "forearm");
  EXPECT_NEAR(finger.size[0], 0.006, 1e-12);
  EXPECT_NEAR(finger.size[1], 0.025, 1e-12);
  EXPECT_NEAR(finger.pos[1], -0.021, 1e-12);
  EXPECT_NEAR(finger.pos[2], -0.225, 1e-12);
  EXPECT_EQ(p.geom_shape("floor").type, "plane");
  EXPECT_EQ(p.geom_shape("floor").body, "world");
  try {
    p.geom_shape("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no geom 'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thumb"), std::string::npos) << e.what();
  }
}

TEST(Plant, AnUnstableSimulationRaisesInsteadOfResettingSilently) {
  Plant p("arm2_muscle4");
  p.step(Vector::Zero(4));
  p.mutable_data().qvel[0] = std::nan("");  // what a diverging simulation produces
  try {
    p.step(Vector::Zero(4));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
  }
  p.reset();
  EXPECT_NO_THROW(p.step(Vector::Zero(4)));
}

TEST(Plant, ConfigDefaultsComeFromTheModel) {
  Plant p("arm7_pam17");
  EXPECT_NEAR(p.control_dt(), 0.1, 1e-12);
  EXPECT_NEAR(p.dead_time(), 0.01, 1e-12);
  PlantConfig c;
  c.control_dt = 0.0234;  // rounds to 23 physics steps
  c.dead_time = 0.0;
  Plant q("arm7_pam17", c);
  EXPECT_EQ(q.physics_steps_per_control(), 23);
  EXPECT_EQ(q.dead_time_steps(), 0);
  c.control_dt = -1;
  EXPECT_THROW(Plant("arm7_pam17", c), std::invalid_argument);
  c.control_dt = std::nullopt;
  c.dead_time = -0.1;
  EXPECT_THROW(Plant("arm7_pam17", c), std::invalid_argument);
}

TEST(Plant, step_counts_beyond_an_int_are_rejected_not_wrapped) {
  // 2^32 physics steps of 1 ms used to wrap to a control period of 1 step.
  PlantConfig c;
  c.control_dt = 0.001 * 4294967296.0;
  try {
    Plant("arm7_pam17", c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control_dt: must be finite and round to 0 .. 1000000 steps"),
              std::string::npos)
        << e.what();
  }
  c.control_dt = std::nullopt;
  c.dead_time = 1e300;
  EXPECT_THROW(Plant("arm7_pam17", c), std::invalid_argument);
  c.dead_time = 0.001 * static_cast<double>(kMaxDelaySteps + 1);  // one step beyond the delay line's limit
  EXPECT_THROW(Plant("arm7_pam17", c), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::sim
