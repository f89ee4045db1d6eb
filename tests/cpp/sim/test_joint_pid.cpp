#include "myoctl/sim/joint_pid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "myoctl/sim/plant.h"
#include "../support/error_message.h"
#include "../support/scratch_path.h"

namespace myoctl::sim {
namespace {

using test::invalid_argument_message;

JointPidGains gains(double kp, double ki, double kd, double limit) {
  JointPidGains g;
  g.kp = kp;
  g.ki = ki;
  g.kd = kd;
  g.torque_limit = limit;
  return g;
}

Vector one(double v) { return Vector::Constant(1, v); }

TEST(JointPidBank, TheTorqueIsProportionalIntegralAndDerivativeOfTheError) {
  // dt 0.01, window 1: the reference's rate is its change over one step.
  JointPidBank pid({gains(10, 2, 0.5, 100)}, 0.01, 1);
  pid.reset(one(0.0));
  pid.step(one(0.1), one(0.0), one(0.2));
  // e = 0.1, I = 0 before the step, r_dot = 0.1 / 0.01 = 10, de = 10 - 0.2.
  EXPECT_NEAR(pid.reference_rates()[0], 10.0, 1e-12);
  EXPECT_NEAR(pid.torques()[0], 10 * 0.1 + 0.5 * (10 - 0.2), 1e-12);
  EXPECT_NEAR(pid.integrals()[0], 0.1 * 0.01, 1e-15);
  pid.step(one(0.1), one(0.05), one(0.0));
  // Held reference: r_dot 0; e = 0.05; I = 0.001 before the step.
  EXPECT_NEAR(pid.reference_rates()[0], 0.0, 1e-12);
  EXPECT_NEAR(pid.torques()[0], 10 * 0.05 + 2 * 0.001, 1e-12);
  EXPECT_NEAR(pid.integrals()[0], 0.001 + 0.05 * 0.01, 1e-15);
}

TEST(JointPidBank, AStaircaseRampGivesItsExactSlopeAtEveryPhysicsStep) {
  // Commands every 5 physics steps of 2 ms, rising 0.01 rad each: 1 rad/s.
  JointPidBank pid({gains(1, 0, 1, 1e6)}, 0.002, 5);
  pid.reset(one(0.0));
  for (int c = 1; c <= 6; ++c) {
    for (int k = 0; k < 5; ++k) {
      pid.step(one(0.01 * c), one(0.0), one(0.0));
      EXPECT_NEAR(pid.reference_rates()[0], 1.0, 1e-9) << "command " << c << " step " << k;
    }
  }
  // Held afterwards: the rate falls to 0 once the window holds the one value.
  for (int k = 0; k < 5; ++k) pid.step(one(0.06), one(0.0), one(0.0));
  EXPECT_NEAR(pid.reference_rates()[0], 0.0, 1e-12);
}

TEST(JointPidBank, TheIntegralDoesNotWindUpAgainstTheTorqueLimit) {
  JointPidBank pid({gains(1, 10, 0, 2)}, 0.01, 1);
  pid.reset(one(0.0));
  // A joint held 1 rad away (blocked): P alone is within the limit, the
  // integral would grow without bound.
  for (int k = 0; k < 10000; ++k) pid.step(one(1.0), one(0.0), one(0.0));
  EXPECT_LE(std::abs(pid.torques()[0]), 2.0);
  EXPECT_LE(10 * std::abs(pid.integrals()[0]), 2.0 + 1e-12);
  // Released onto the target, the output leaves the saturation at once: the
  // integral is not beyond what the limit can use.
  pid.step(one(1.0), one(1.0), one(0.0));
  EXPECT_LE(std::abs(pid.torques()[0]), 2.0);
  EXPECT_GT(pid.torques()[0], 0.0);
}

TEST(JointPidBank, ResetClearsTheIntegralAndTheReferenceHistory) {
  JointPidBank pid({gains(1, 1, 1, 10)}, 0.01, 3);
  pid.reset(one(0.0));
  for (int k = 0; k < 7; ++k) pid.step(one(0.1 * k), one(0.0), one(0.0));
  pid.reset(one(0.5));
  EXPECT_EQ(pid.integrals()[0], 0.0);
  pid.step(one(0.5), one(0.5), one(0.0));
  EXPECT_EQ(pid.reference_rates()[0], 0.0);
  EXPECT_EQ(pid.torques()[0], 0.0);
}

TEST(JointPidBank, BadArgumentsAreNamed) {
  EXPECT_NE(invalid_argument_message([] { JointPidBank({gains(0, 0, 0, 1)}, 0.01, 1); }).find("kp_Nm_per_rad"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { JointPidBank({gains(1, -1, 0, 1)}, 0.01, 1); }).find("ki_Nm_per_rad_s"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { JointPidBank({gains(1, 0, NAN, 1)}, 0.01, 1); }).find("kd_Nms_per_rad"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { JointPidBank({gains(1, 0, 0, 0)}, 0.01, 1); }).find("torque limit"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([] { JointPidBank({}, 0.0, 1); }).find("physics_dt"), std::string::npos);
  EXPECT_NE(invalid_argument_message([] { JointPidBank({}, 0.01, 0); }).find("steps_per_control"), std::string::npos);
  JointPidBank pid({gains(1, 0, 0, 1)}, 0.01, 1);
  EXPECT_NE(invalid_argument_message([&] { pid.step(Vector::Zero(2), one(0), one(0)); }).find("reference"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { pid.step(one(0), Vector::Zero(0), one(0)); }).find("positions"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { pid.reset(one(NAN)); }).find("reference"), std::string::npos);
  const std::string unknown =
      invalid_argument_message([] { joint_pid_gains_from_keys({{"kp", 1.0}}, JointPidGains{}, "model text pid:x"); });
  EXPECT_NE(unknown.find("model text pid:x"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("kp_Nm_per_rad"), std::string::npos) << unknown;  // the known keys listed
}

// arm4_reach's joints are PID servos: they hold a target under gravity with no
// sag, and follow a moving target closely.
TEST(JointPidServo, Arm4ReachHoldsItsTargetUnderGravityWithoutSag) {
  Plant p("arm4_reach");
  ASSERT_EQ(p.n_pid_servos(), 4);
  for (const ActuatorKind k : p.command_kinds()) EXPECT_EQ(k, ActuatorKind::kPidServo);
  // Commands are target angles within the joints' ranges (sh_flex, elbow).
  EXPECT_DOUBLE_EQ(p.command_min()[0], -0.5);
  EXPECT_DOUBLE_EQ(p.command_max()[0], 2.0);
  EXPECT_DOUBLE_EQ(p.command_max()[3], 2.2);
  Vector target = p.home_command();
  target[0] += 0.1;  // the arm forward, against gravity
  target[3] -= 0.1;
  for (int k = 0; k < 300; ++k) p.step(target);
  const Vector q = p.ground_truth().joint_positions;
  EXPECT_LT((q - target).cwiseAbs().maxCoeff(), 1e-4) << (q - target).transpose();
  EXPECT_DOUBLE_EQ(p.pid_gains()[0].torque_limit, 4.0);
  EXPECT_DOUBLE_EQ(p.pid_gains()[2].kp, 15.0);
}

TEST(JointPidServo, Arm4ReachFollowsAMovingTargetWithinAFewMilliradians) {
  Plant p("arm4_reach");
  const Vector home = p.home_command();
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    const Vector target = home + Vector::Constant(4, 0.1 * std::sin(2 * M_PI * 0.01 * k / 2.0));
    p.step(target);
    if (k > 100) {
      const Vector& applied = p.ground_truth().applied_commands;
      worst = std::max(worst, (p.ground_truth().joint_positions - applied).cwiseAbs().maxCoeff());
    }
  }
  // 0.1 rad at 0.5 Hz (0.31 rad/s peak); a P servo of the same gain lags and
  // sags by 10-25 mrad here.
  EXPECT_LT(worst, 0.006);
}

TEST(JointPidServo, ABadPidActuatorIsExplained) {
  const std::string path = test::scratch_path("bad_pid.xml");
  for (const char* actuator : {"<motor name='pid_x' joint='j'/>",                              // no forcerange
                               "<motor name='pid_x' joint='j' ctrlrange='-1 1' forcerange='-1 1'/>",  // ctrllimited
                               "<position name='pid_x' joint='j' kp='1' forcerange='-1 1'/>"}) {      // a bias
    FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f,
                 "<mujoco><compiler autolimits='true'/><worldbody><body><joint name='j' type='hinge'/><geom size='0.1' mass='1'/></body>"
                 "</worldbody><actuator>%s</actuator></mujoco>",
                 actuator);
    std::fclose(f);
    const std::string e = invalid_argument_message([&] { Plant plant(path); });
    EXPECT_NE(e.find("PID servo actuator 'pid_x'"), std::string::npos) << actuator << ": " << e;
  }
  std::remove(path.c_str());
}

TEST(JointPidServo, BadGainTextIsNamed) {
  const std::string path = test::scratch_path("bad_pid_gains.xml");
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(
      "<mujoco><compiler autolimits='true'/><custom><text name='pid:pid_x' data='kp_Nm_per_rad=-3'/></custom>"
      "<worldbody><body><joint name='j' type='hinge'/><geom size='0.1' mass='1'/></body></worldbody>"
      "<actuator><motor name='pid_x' joint='j' forcerange='-1 1'/></actuator></mujoco>",
      f);
  std::fclose(f);
  const std::string e = invalid_argument_message([&] { Plant plant(path); });
  EXPECT_NE(e.find("pid:pid_x"), std::string::npos) << e;
  EXPECT_NE(e.find("kp_Nm_per_rad"), std::string::npos) << e;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace myoctl::sim
