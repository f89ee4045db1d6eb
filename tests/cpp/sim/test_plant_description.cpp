#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "myoctl/sim/model_files.h"
#include "myoctl/sim/mujoco_handles.h"
#include "myoctl/sim/plant.h"
#include "myoctl/sim/plant_description.h"

namespace myoctl::sim {
namespace {

TEST(PlantDescription, Arm2Muscle4HasFourUnitRangeMusclesTwoJointsAndATaggedHand) {
  const std::string path = find_model("arm2_muscle4");
  const UniqueMjModel model = load_mjcf(path);
  const PlantDescription d(*model, path);
  EXPECT_EQ(d.model_path(), path);
  EXPECT_DOUBLE_EQ(d.default_control_dt(), 0.02);
  EXPECT_DOUBLE_EQ(d.default_dead_time(), 0.0);
  EXPECT_FALSE(d.clamps_commands());
  ASSERT_EQ(d.n_commands(), 4);
  EXPECT_EQ(d.command_names(), (std::vector<std::string>{"m_px", "m_nx", "m_py", "m_ny"}));
  for (const ActuatorKind k : d.command_kinds()) EXPECT_EQ(k, ActuatorKind::kMuscle);
  EXPECT_EQ(d.command_min(), Vector::Zero(4));
  EXPECT_EQ(d.command_max(), Vector::Ones(4));
  EXPECT_EQ(d.home_command(), Vector::Zero(4));  // relaxed muscles
  EXPECT_EQ(d.n_pams(), 0);
  EXPECT_TRUE(d.all_pam_params().empty());
  EXPECT_THROW(d.pam_params(0), std::invalid_argument);
  EXPECT_EQ(d.joint_names(), (std::vector<std::string>{"joint_x", "joint_y"}));
  ASSERT_EQ(d.n_markers(), 1);
  EXPECT_EQ(d.markers()[0].name, "marker_hand");
  EXPECT_EQ(d.markers()[0].tag_id, 0);
  EXPECT_DOUBLE_EQ(d.markers()[0].tag_size, 0.04);
  EXPECT_EQ(d.workspace_marker(), 0);
  EXPECT_TRUE(d.stated_workspace().isApprox(Eigen::Vector3d(0.40, 0.39, 0.09)));
  EXPECT_EQ(d.camera_names(), (std::vector<std::string>{"floor_camera", "overview"}));
  EXPECT_TRUE(d.sensor_noise().exact());
  EXPECT_FALSE(d.has_payload());
  EXPECT_EQ(d.payload_body(), -1);
  EXPECT_EQ(d.home_qpos().size(), static_cast<std::size_t>(model->nq));
  EXPECT_EQ(d.nominal_body_pos().size(), static_cast<std::size_t>(3 * model->nbody));
}

TEST(PlantDescription, Arm7Pam17HasSeventeenPamsWithTheirOwnParametersAndPressureRanges) {
  const std::string path = find_model("arm7_pam17");
  const UniqueMjModel model = load_mjcf(path);
  const PlantDescription d(*model, path);
  EXPECT_DOUBLE_EQ(d.default_control_dt(), 0.1);
  EXPECT_DOUBLE_EQ(d.default_dead_time(), 0.01);
  ASSERT_EQ(d.n_commands(), 17);
  ASSERT_EQ(d.n_pams(), 17);
  for (Index i = 0; i < 17; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_EQ(d.pam_commands()[k], i);
    EXPECT_EQ(d.command_kinds()[k], ActuatorKind::kPam);
    EXPECT_EQ(d.command_names()[k].rfind("pam_", 0), 0u) << d.command_names()[k];
    EXPECT_EQ(d.command_min()[i], 0.0);
    EXPECT_EQ(d.command_max()[i], d.pam_params(i).p_max);
    EXPECT_EQ(d.home_command()[i], 0.0);  // vented
  }
  EXPECT_EQ(d.command_names()[0], "pam_sh_flex");
  // "pam:defaults" overridden per muscle: pam_sh_flex has its own radius and
  // rest length, pam_brachialis only its home contraction.
  EXPECT_DOUBLE_EQ(d.pam_params(0).radius, 0.008);
  EXPECT_DOUBLE_EQ(d.pam_params(0).rest_length, 0.40);
  EXPECT_DOUBLE_EQ(d.pam_params(0).home_contraction, 0.08);
  EXPECT_DOUBLE_EQ(d.pam_params(0).p_max, 6.0);
  EXPECT_DOUBLE_EQ(d.pam_params(0).lag_inflate, 0.08);
  EXPECT_EQ(d.all_pam_params().size(), 17u);
  EXPECT_THROW(d.pam_params(17), std::invalid_argument);
  EXPECT_THROW(d.pam_params(-1), std::invalid_argument);
  EXPECT_EQ(d.joint_names(),
            (std::vector<std::string>{"sh_flex", "sh_abd", "sh_rot", "elbow", "pronation", "wrist_flex", "wrist_dev"}));
  ASSERT_EQ(d.n_markers(), 1);
  EXPECT_EQ(d.marker_names()[0], "marker_hand");
  EXPECT_EQ(d.markers()[0].tag_id, 10);
  EXPECT_DOUBLE_EQ(d.markers()[0].tag_size, 0.06);
  EXPECT_DOUBLE_EQ(d.sensor_noise().pressure_std, 0.01);
  EXPECT_DOUBLE_EQ(d.sensor_noise().length_step, 1e-4);
  EXPECT_TRUE(d.stated_workspace().isApprox(Eigen::Vector3d(0.70, 0.85, 0.82)));
  // Tendon lengths at home, as MuJoCo computes them there.
  ASSERT_EQ(d.home_actuator_lengths().size(), 17);
  EXPECT_TRUE(d.home_actuator_lengths().allFinite());
}

TEST(PlantDescription, PlantHoldsTheDescriptionItsAccessorsReport) {
  for (const char* name : {"arm2_muscle4", "arm7_pam17", "arm4_reach", "arm7_torque"}) {
    Plant p(name);
    const PlantDescription& d = p.description();
    EXPECT_EQ(&d.command_min(), &p.command_min()) << name;
    EXPECT_EQ(&d.markers(), &p.markers()) << name;
    EXPECT_EQ(&d.home_command(), &p.home_command()) << name;
    EXPECT_EQ(d.physics_dt(), p.physics_dt()) << name;
    EXPECT_EQ(d.model_path(), p.model_path()) << name;
    // A description read again from the same file is the same description.
    const UniqueMjModel model = load_mjcf(p.model_path());
    const PlantDescription again(*model, p.model_path());
    EXPECT_EQ(again.command_names(), d.command_names()) << name;
    EXPECT_EQ(again.command_min(), d.command_min()) << name;
    EXPECT_EQ(again.command_max(), d.command_max()) << name;
    EXPECT_EQ(again.home_command(), d.home_command()) << name;
    EXPECT_EQ(again.home_actuator_lengths(), d.home_actuator_lengths()) << name;
    EXPECT_EQ(again.home_qpos(), d.home_qpos()) << name;
  }
}

TEST(PlantDescription, ServoHomeCommandIsTheHomeKeyframeAngle) {
  // manipulator6_markers has position servos, arm4_reach PID servos.
  for (const char* name : {"manipulator6_markers", "arm4_reach"}) {
    Plant p(name);
    const PlantDescription& d = p.description();
    bool any_servo = false;
    for (Index i = 0; i < d.n_commands(); ++i) {
      const ActuatorKind kind = d.command_kinds()[static_cast<std::size_t>(i)];
      if (kind != ActuatorKind::kPositionServo && kind != ActuatorKind::kPidServo) continue;
      any_servo = true;
      EXPECT_DOUBLE_EQ(d.home_command()[i], d.home_actuator_lengths()[i])
          << name << " " << d.command_names()[static_cast<std::size_t>(i)];
    }
    EXPECT_TRUE(any_servo) << name;
  }
  // arm4_reach's "home" keyframe, not its reference configuration.
  Plant p("arm4_reach");
  const PlantDescription& d = p.description();
  const mjModel& m = p.model();
  EXPECT_NE(d.home_qpos(), std::vector<mjtNum>(m.qpos0, m.qpos0 + m.nq));
  EXPECT_DOUBLE_EQ(d.home_qpos()[7], 0.3);
}

TEST(PlantDescription, FaultsLeaveTheNominalDescriptionUntouched) {
  Plant p("arm7_torque");
  const PlantDescription& d = p.description();
  ASSERT_TRUE(d.has_payload());
  EXPECT_DOUBLE_EQ(d.payload_radius(), 0.04);
  const double nominal_mass = d.payload_nominal_mass();
  const std::vector<mjtNum> nominal_pos = d.nominal_body_pos();
  p.set_payload(0.7);
  p.set_body_offset("payload", Eigen::Vector3d(0.01, 0, 0), Eigen::Vector4d(1, 0, 0, 0));
  p.block_joint(d.joint_names()[1]);
  EXPECT_DOUBLE_EQ(p.payload_mass(), 0.7);
  EXPECT_DOUBLE_EQ(d.payload_nominal_mass(), nominal_mass);
  EXPECT_EQ(d.nominal_body_pos(), nominal_pos);
  p.clear_faults();
  EXPECT_DOUBLE_EQ(p.payload_mass(), nominal_mass);
  for (std::size_t k = 0; k < nominal_pos.size(); ++k) EXPECT_EQ(p.model().body_pos[k], nominal_pos[k]) << k;
}

TEST(PlantDescription, ACopyOutlivesItsPlant) {
  std::unique_ptr<Plant> p = std::make_unique<Plant>("arm7_pam17");
  const PlantDescription copy = p->description();
  p.reset();
  EXPECT_EQ(copy.n_pams(), 17);
  EXPECT_EQ(copy.command_names()[16], "pam_brachioradialis");
}

}  // namespace
}  // namespace myoctl::sim
