// What a Plant knows about its robot before it moves: read once from the
// compiled mjModel and never changed afterwards (pinocchio's Model beside a
// Plant's state, which plays the part of its Data).
//
// Actuators (kind per command, from the MJCF):
//   Hill muscles: MuJoCo <muscle> actuators on spatial tendons; command =
//     activation in [0, 1].
//   PAMs (McKibben): <general> actuators named "pam_*" on tendons, a plain
//     force input (gaintype fixed, gainprm 1, biastype none, gear 1, not
//     ctrllimited) whose force myoctl computes (pam.h); command = desired
//     gauge pressure in bar, [0, p_max].
//   Position servos: MuJoCo <position> actuators on joints; command = target
//     joint angle (rad) within the joint's range.
//   PID servos: <motor> actuators named "pid_*" on a hinge or slide joint
//     (gear 1, not ctrllimited, forcelimited: the forcerange is the torque
//     limit) whose torque myoctl computes by a PID at every physics step
//     (joint_pid.h); command = target joint angle (rad) within the joint's
//     range.
//   Motors: <motor> actuators on joints; command = torque (N m).
//
// Markers are the model's sites whose name starts with "marker" (for example
// "marker_hand"); their world poses are the robot's "visual" output. A marker
// with a numeric "tag:<site name>" = "ID SIZE_M" carries an AprilTag of that
// tag36h11 id and black-square edge; the site frame is the tag frame (z = the
// tag face's outward normal, x along the tag's x).
//
// Configuration read from the model's <custom> numerics (all optional):
//   myoctl_control_dt      default control period, s (else 10 physics steps)
//   myoctl_dead_time       default command dead time, s (else 0)
//   myoctl_clamp_commands  1: out-of-range commands are clamped to their
//                          range instead of rejected (the robot's interface
//                          saturates, e.g. a valve bounding desired pressure)
//   myoctl_home_command    (n_commands) the command home() applies
//   myoctl_workspace       stated extent (x, y, z) of the workspace of the
//                          marker named by the text "myoctl_workspace_marker"
//                          (else the first marker), m, as the tests measure it
//   myoctl_payload_radius  radius of the payload sphere for its inertia, m
//   noise:* / quant:*      sensor noise (sensor_noise.h)
//   pam:defaults, pam:<actuator> (text)  PAM parameters (pam.h)
//   pid:defaults, pid:<actuator> (text)  PID servo gains (joint_pid.h)
//
// Thread safety: immutable after construction; any number of threads may
// read one description at once (a Plant's description() too, while the plant
// steps: stepping and faults never write it). Copyable; owns no MuJoCo handle.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/sim/joint_pid.h"
#include "myoctl/sim/pam.h"
#include "myoctl/sim/sensor_noise.h"

namespace myoctl::sim {

enum class ActuatorKind { kMuscle, kPam, kPositionServo, kPidServo, kMotor, kOther };
// "muscle", "pam", "position", "pid", "motor", "other".
const char* to_string(ActuatorKind kind);

struct Marker {
  std::string name;     // site name, "marker..."
  int site = -1;        // MuJoCo site id
  std::string body;     // name of the body carrying it
  int tag_id = -1;      // tag36h11 id, -1 when the marker carries no tag
  double tag_size = 0;  // edge of the tag's black square, m (0 when no tag)
};

class PlantDescription {
 public:
  // Reads `model` (not kept: the description owns copies of all it needs);
  // `model_path` is the MJCF file it was loaded from, kept for messages.
  // Computes the transmission lengths at the home posture on a temporary
  // mjData. A malformed setting (a PAM actuator that is not a plain force
  // input, a PID servo that is not a force-limited motor on a joint, bad
  // "pam:*" or "pid:*" text, "tag:*", "myoctl_workspace",
  // "myoctl_workspace_marker", "myoctl_home_command", a non-positive
  // "myoctl_payload_radius") raises std::invalid_argument naming the field.
  PlantDescription(const mjModel& model, std::string model_path);

  // The MJCF file the model was loaded from.
  const std::string& model_path() const { return model_path_; }

  // --- timing and command handling, from the model's <custom> numerics ---
  // The model's physics step (opt.timestep), s.
  double physics_dt() const { return physics_dt_; }
  // "myoctl_control_dt", else 10 physics steps, s; as the model states it
  // (a Plant checks it is > 0 when it uses it).
  double default_control_dt() const { return default_control_dt_; }
  // "myoctl_dead_time", else 0, s; as the model states it (a Plant checks it
  // is >= 0 when it uses it).
  double default_dead_time() const { return default_dead_time_; }
  // "myoctl_clamp_commands" != 0.
  bool clamps_commands() const { return clamp_commands_; }

  // --- actuators: one command each, in MuJoCo's actuator order ---
  Index n_commands() const { return static_cast<Index>(command_names_.size()); }
  const std::vector<std::string>& command_names() const { return command_names_; }
  const std::vector<ActuatorKind>& command_kinds() const { return command_kinds_; }
  // (n_commands) bounds of each command in its unit (activation, bar, rad,
  // N m): the ctrlrange when limited; muscles [0, 1] otherwise; PAMs
  // [0, p_max]; unlimited position servos the joint range times the gear;
  // PID servos the joint range (unlimited joints: the bound below); else
  // [-mjMAXVAL, mjMAXVAL]. Always within [-mjMAXVAL, mjMAXVAL] = +-1e10:
  // MuJoCo zeroes every control when one is beyond it, so a wider ctrlrange
  // is cut there (and one entirely beyond it is rejected at load).
  const Vector& command_min() const { return command_min_; }
  const Vector& command_max() const { return command_max_; }
  // (n_commands) the command that holds the robot relaxed at home: muscle
  // activations and PAM pressures at their minimum, servo (position and PID)
  // targets at the
  // home joint angles, other commands 0 (each clamped to its range), or the
  // model's "myoctl_home_command".
  const Vector& home_command() const { return home_command_; }
  // (n_commands) transmission lengths at the home posture: tendon length in
  // m, joint angle in rad (times the gear) for joint actuators.
  const Vector& home_actuator_lengths() const { return home_lengths_; }

  // --- PAMs ---
  Index n_pams() const { return static_cast<Index>(pam_commands_.size()); }
  // Command index of each PAM, increasing.
  const std::vector<Index>& pam_commands() const { return pam_commands_; }
  // Parameters of PAM i ("pam:defaults" overridden by "pam:<actuator>");
  // i outside [0, n_pams) raises std::invalid_argument naming "pam index".
  const PamConfig& pam_params(Index i) const;
  // All of them (n_pams).
  const std::vector<PamConfig>& all_pam_params() const { return pam_params_; }

  // --- PID servos ---
  Index n_pid_servos() const { return static_cast<Index>(pid_commands_.size()); }
  // Command index of each PID servo, increasing.
  const std::vector<Index>& pid_commands() const { return pid_commands_; }
  // Gains of each ("pid:defaults" overridden by "pid:<actuator>", the torque
  // limit from the forcerange), and the qpos and dof address of its joint.
  const std::vector<JointPidGains>& pid_gains() const { return pid_gains_; }
  const std::vector<int>& pid_qpos() const { return pid_qpos_; }
  const std::vector<int>& pid_dofs() const { return pid_dofs_; }

  // --- markers, joints, cameras, sensors ---
  Index n_markers() const { return static_cast<Index>(markers_.size()); }
  const std::vector<Marker>& markers() const { return markers_; }
  const std::vector<std::string>& marker_names() const { return marker_names_; }
  // Hinge and slide joints (the only ones a Plant reads), in qpos order:
  // names, MuJoCo joint ids, qpos addresses and dof addresses.
  Index n_joints() const { return static_cast<Index>(joint_names_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<int>& joint_ids() const { return joint_ids_; }
  const std::vector<int>& joint_qpos() const { return joint_qpos_; }
  const std::vector<int>& joint_dofs() const { return joint_dof_; }
  // Model cameras, by id.
  const std::vector<std::string>& camera_names() const { return camera_names_; }
  const SensorNoise& sensor_noise() const { return noise_; }
  // The workspace the model states ("myoctl_workspace"; zeros if none), m,
  // and the index of the marker it is about (-1 when the model has no marker).
  const Vector& stated_workspace() const { return workspace_; }
  Index workspace_marker() const { return workspace_marker_; }

  // --- home posture and nominal body frames ---
  // (nq) keyframe "home" if the model has one, else its reference qpos0.
  const std::vector<mjtNum>& home_qpos() const { return home_qpos_; }
  // (3 nbody) and (4 nbody): every body's position and quaternion (w x y z)
  // in its parent as loaded, before any body offset.
  const std::vector<mjtNum>& nominal_body_pos() const { return nominal_body_pos_; }
  const std::vector<mjtNum>& nominal_body_quat() const { return nominal_body_quat_; }

  // --- payload: the body "payload", a solid sphere ---
  bool has_payload() const { return payload_body_ >= 0; }
  // MuJoCo body id of "payload", -1 when the model has none.
  int payload_body() const { return payload_body_; }
  // Its mass as loaded, kg (0 without a payload).
  double payload_nominal_mass() const { return payload_nominal_mass_; }
  // Its diagonal inertia as loaded, kg m^2 (zeros without a payload).
  const mjtNum* payload_nominal_inertia() const { return payload_nominal_inertia_; }
  // "myoctl_payload_radius" (default 0.05), m, > 0; 0 without a payload.
  double payload_radius() const { return payload_radius_; }

 private:
  void read_actuators(const mjModel& m);
  void read_markers_joints_cameras(const mjModel& m);
  void read_home(const mjModel& m);
  void read_payload(const mjModel& m);

  std::string model_path_;
  double physics_dt_ = 0.0;
  double default_control_dt_ = 0.0;
  double default_dead_time_ = 0.0;
  bool clamp_commands_ = false;
  std::vector<std::string> command_names_;
  std::vector<ActuatorKind> command_kinds_;
  std::vector<Index> pid_commands_;
  std::vector<JointPidGains> pid_gains_;
  std::vector<int> pid_qpos_, pid_dofs_;
  Vector command_min_, command_max_, home_command_, home_lengths_, workspace_;
  std::vector<Index> pam_commands_;
  std::vector<PamConfig> pam_params_;
  std::vector<Marker> markers_;
  std::vector<std::string> marker_names_, joint_names_, camera_names_;
  std::vector<int> joint_ids_, joint_qpos_, joint_dof_;
  SensorNoise noise_;
  Index workspace_marker_ = -1;
  std::vector<mjtNum> home_qpos_, nominal_body_pos_, nominal_body_quat_;
  int payload_body_ = -1;
  double payload_nominal_mass_ = 0.0;
  double payload_radius_ = 0.0;
  mjtNum payload_nominal_inertia_[3] = {0, 0, 0};
};

}  // namespace myoctl::sim
