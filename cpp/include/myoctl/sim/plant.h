// A simulated robot: an MJCF model stepped at a fixed control period.
//
// One Plant owns one mjModel and one mjData. step(command) holds the command
// for one control period (control_dt, a whole number of physics steps) and
// returns what the robot's sensors report. The plant behaves like the
// hardware the papers used, not like an ideal torque source:
//
//   - Actuators, one command each: Hill muscles (activation in [0, 1]),
//     PAMs (desired gauge pressure in bar, [0, p_max], force computed in C++
//     each physics step, pam.h), position servos (target angle, rad), PID
//     servos (target angle, rad, torque computed by a joint PID each physics
//     step, joint_pid.h), motors (torque, N m); see plant_description.h for
//     how each is recognised.
//   - A command dead time for every actuator: each command reaches the
//     actuator dead_time_steps() physics steps after step() received it (a
//     ring buffer; optionally varying per control period by up to
//     dead_time_jitter_steps() more), on top of the actuator's own dynamics (muscle activation,
//     the PAM valve's dead time and pressure lag; a PID servo acts on the
//     command after the dead time).
//   - Sensors with the model's noise and quantisation (sensor_noise.h),
//     drawn from a seeded generator; ground_truth() holds the exact values,
//     for evaluation only.
//   - Faults and changes: block_joint / release_joint, set_body_offset (a bent
//     limb, a tool in the gripper), set_payload.
//
// What the plant reads once from its model (actuator kinds, ranges and names,
// PAM parameters, markers and tags, joints, home command, workspace, payload,
// the model's <custom> settings) is its PlantDescription
// (plant_description.h), immutable for the plant's lifetime; the plant holds
// it beside its mutable state (mjData, the model's fault edits, delay
// buffers, PAM states, noise generator, reading buffers). The accessors below
// that describe the robot return the description's values.
//
// Thread safety: none; one Plant per thread (description() excepted: it may
// be read from any thread while the plant steps). The Python binding
// serialises the calls on one plant with a per-plant lock (bindings.h), which
// renderers and observers of the plant take too while they read it. Not copyable.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "myoctl/core/rng.h"
#include "myoctl/core/types.h"
#include "myoctl/sim/command_delay.h"
#include "myoctl/sim/mujoco_handles.h"
#include "myoctl/sim/pam.h"
#include "myoctl/sim/plant_description.h"
#include "myoctl/sim/sensor_noise.h"

namespace myoctl::sim {

// Largest control period in physics steps: a control period runs its
// physics steps in one call (10^6 steps of 2 ms: ~30 min simulated, seconds
// of wall time); beyond it a setting is a mistake, and the step count must
// stay far inside an int. The dead time's bound is kMaxDelaySteps.
inline constexpr long long kMaxStepsPerControl = 1000000;

struct PlantConfig {
  // Control period in seconds, > 0; rounded to a whole number (>= 1) of the
  // model's physics steps, at most kMaxStepsPerControl (else
  // std::invalid_argument naming control_dt). nullopt: the model's
  // "myoctl_control_dt", else 10 physics steps.
  std::optional<double> control_dt;
  // Command dead time in seconds, >= 0; rounded to whole physics steps, at
  // most kMaxDelaySteps (else std::invalid_argument naming dead_time).
  // nullopt: the model's "myoctl_dead_time", else 0.
  std::optional<double> dead_time;
  // A varying dead time, s, >= 0, rounded to whole physics steps: each
  // control period the dead time is dead_time + a uniform draw from
  // {0, 1, ..., dead_time_jitter} physics steps (a real robot's bus and valve
  // latency; command_delay.h: commands never come out of order). 0: fixed.
  double dead_time_jitter = 0.0;
  // Seed for every random choice of the plant (the sensor noise).
  std::uint64_t seed = 0;
  // Sensor noise and quantisation replacing the model's (every field >= 0,
  // finite); nullopt: the model's noise:* / quant:* numerics.
  std::optional<SensorNoise> noise;
};

// What the sensors report at the end of a control period: noisy and
// quantised as the model configures (exact where it configures nothing).
struct Observation {
  double time = 0.0;            // simulated time since reset, s
  Matrix marker_positions;      // (n_markers × 3) world frame, m
  Matrix marker_orientations;   // (n_markers × 4) unit quaternions (w, x, y, z), site frame in world
  Vector actuator_lengths;      // (n_commands) transmission lengths: tendon (muscle, PAM) length in m,
                                // joint angle in rad for joint actuators
  Vector pressures;             // (n_pams) PAM gauge pressures, bar
  Vector joint_positions;       // (n_joints) hinge/slide joint positions, rad or m
  Vector joint_velocities;      // (n_joints) rad/s or m/s
};

// One consistent inverse-dynamics sample: the state at the start of the last
// physics step of the period, the acceleration MuJoCo computed there and the
// actuator torques that produced it.
struct DynamicsSample {
  double time = 0.0;              // s (= GroundTruth::time - physics_dt)
  Vector joint_positions;         // (n_joints) rad or m
  Vector joint_velocities;        // (n_joints)
  Vector joint_accelerations;     // (n_joints) rad/s^2 or m/s^2
  Vector joint_torques;           // (n_joints) generalised actuator force on each joint, N m or N
};

// The exact state, for evaluation only (a learner must not see it).
struct GroundTruth {
  double time = 0.0;              // s
  Matrix marker_positions;        // (n_markers × 3) m
  Matrix marker_orientations;     // (n_markers × 4) (w, x, y, z)
  Vector actuator_lengths;        // (n_commands) as in Observation
  Vector actuator_velocities;     // (n_commands) m/s or rad/s
  Vector actuator_forces;         // (n_commands) MuJoCo's sign: a pulling muscle or PAM is < 0, N or N m
  Vector applied_commands;        // (n_commands) the commands acting now (after the dead time)
  Vector pressures;               // (n_pams) bar
  Vector pam_tensions;            // (n_pams) N, >= 0
  Vector pam_contractions;        // (n_pams) (L0 - L) / L0
  Vector joint_positions;         // (n_joints)
  Vector joint_velocities;        // (n_joints)
  DynamicsSample dynamics;        // of the last physics step
};

// A geom's shape as the model states it: what an experiment judges against
// (a box's walls, a hand's fork) read from the model instead of restated.
struct GeomShape {
  std::string type;     // "plane", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh", ...
  Eigen::Vector3d size; // MuJoCo's size: box half-extents; sphere radius; capsule and
                        // cylinder radius, half-length (along the geom's z); plane half-extents
  Eigen::Vector3d pos;  // in its body's frame, m (a capsule's centre between its ends)
  Eigen::Vector4d quat; // in its body's frame, w x y z
  std::string body;     // the body it is on ("world" for the world's own geoms)
};

class Plant {
 public:
  // `model` is a bundled model name or a path to an MJCF file (model_files.h);
  // an unknown name raises std::invalid_argument listing the known ones.
  explicit Plant(const std::string& model, const PlantConfig& config = {});
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;
  ~Plant();

  // Bundled model names (same as bundled_models()).
  static std::vector<std::string> models();

  // Everything the plant read from its model; immutable, valid as long as
  // the plant lives.
  const PlantDescription& description() const { return description_; }

  Index n_commands() const { return description_.n_commands(); }
  const Vector& command_min() const { return description_.command_min(); }
  const Vector& command_max() const { return description_.command_max(); }
  double control_dt() const { return physics_dt() * steps_per_control_; }
  double physics_dt() const { return description_.physics_dt(); }
  int physics_steps_per_control() const { return steps_per_control_; }
  double dead_time() const { return physics_dt() * dead_time_steps_; }
  int dead_time_steps() const { return dead_time_steps_; }
  double dead_time_jitter() const { return physics_dt() * delay_->max_extra(); }
  int dead_time_jitter_steps() const { return delay_->max_extra(); }
  bool clamps_commands() const { return description_.clamps_commands(); }
  std::uint64_t seed() const { return seed_; }
  const std::vector<std::string>& command_names() const { return description_.command_names(); }
  const std::vector<ActuatorKind>& command_kinds() const { return description_.command_kinds(); }
  const std::vector<Marker>& markers() const { return description_.markers(); }
  const std::vector<std::string>& marker_names() const { return description_.marker_names(); }
  const std::vector<std::string>& joint_names() const { return description_.joint_names(); }
  const std::vector<std::string>& camera_names() const { return description_.camera_names(); }
  const std::string& model_path() const { return description_.model_path(); }
  // The noise the sensors read with: the config's, else the model's.
  const SensorNoise& sensor_noise() const { return noise_; }
  Index n_markers() const { return description_.n_markers(); }
  Index n_joints() const { return description_.n_joints(); }

  // PAMs: their number, the command index of each, and their parameters
  // (i in [0, n_pams), else std::invalid_argument naming "pam index").
  Index n_pams() const { return description_.n_pams(); }
  const std::vector<Index>& pam_commands() const { return description_.pam_commands(); }
  const PamConfig& pam_params(Index i) const { return description_.pam_params(i); }
  // PID servos: their number, the command index of each, and their gains.
  Index n_pid_servos() const { return description_.n_pid_servos(); }
  const std::vector<Index>& pid_commands() const { return description_.pid_commands(); }
  const std::vector<JointPidGains>& pid_gains() const { return description_.pid_gains(); }
  // The workspace the model states ("myoctl_workspace"; zeros if none) and
  // the index of the marker it is about (-1 when the model has no marker).
  const Vector& stated_workspace() const { return description_.stated_workspace(); }
  Index workspace_marker() const { return description_.workspace_marker(); }

  // Applies `command` (dim n_commands, finite, each within [command_min,
  // command_max] unless clamps_commands()) for one control period and returns
  // the sensors' reading at its end (valid until the next step/reset/home).
  // Wrong size, NaN/Inf or an out-of-range entry raise std::invalid_argument
  // naming the entry. A simulation that becomes unstable (MuJoCo reports bad
  // accelerations) raises std::runtime_error; reset() the plant after that.
  // Never allocates.
  const Observation& step(const VectorRef& command);

  // The last reading (the one step() returned; after construction, reset()
  // and home() a fresh reading of the new state).
  const Observation& observe() const { return observation_; }
  // The exact state now.
  const GroundTruth& ground_truth() const { return truth_; }

  // Back to the start: time 0, the home posture at rest (keyframe "home" if
  // the model has one, else its reference configuration), actuators relaxed,
  // the dead-time buffers holding home_command(), the sensor noise restarted
  // from `seed` (nullopt: the seed given at construction). Faults, body
  // offsets and the payload are kept (clear_faults() removes them).
  void reset(std::optional<std::uint64_t> seed = std::nullopt);

  // The home posture at rest, now: joints at the home keyframe (blocked
  // joints stay where they are blocked), velocities zero, muscles relaxed,
  // PAMs vented, PID integrals 0, dead-time buffers holding home_command().
  // Time and the noise
  // stream go on. A teleport, not a motion. Returns the new reading.
  const Observation& home();

  // The command that holds the robot relaxed at home: muscle activations and
  // PAM pressures 0, servo targets at the home joint angles, torques 0 (or
  // the model's "myoctl_home_command").
  const Vector& home_command() const { return description_.home_command(); }

  // Places the joints at `positions` (dim n_joints, finite, within each
  // limited joint's range), velocities zero, at rest; like home() otherwise.
  const Observation& set_joint_positions(const VectorRef& positions);

  // Faults and changes (faults.cpp); each takes effect at once.
  //
  // Blocks hinge/slide joint `name` where it is now (a stiff two-sided limit
  // at the present angle); unknown names list the known joints.
  void block_joint(const std::string& name);
  void release_joint(const std::string& name);
  std::vector<std::string> blocked_joints() const;
  // Moves `body` (and everything attached to it) relative to its nominal
  // place in its parent: frame = nominal * (pos, quat). pos (dim 3) in the
  // nominal body frame, m; quat (dim 4, w x y z, normalised here, non-zero).
  // Zero pos and the identity quaternion restore the nominal body.
  void set_body_offset(const std::string& body, const VectorRef& pos, const VectorRef& quat);
  // Mass of the payload (the model's body "payload", a sphere of radius
  // myoctl_payload_radius), kg, >= 0. Models without one raise
  // std::invalid_argument.
  void set_payload(double mass);
  double payload_mass() const;
  bool has_payload() const { return description_.has_payload(); }
  // Turns the model's equality constraint `name` (an <equality> element, e.g.
  // a weld that holds an object in the hand) on or off: releasing a grasped
  // object, or taking hold of one. Raises std::invalid_argument naming the
  // constraint and listing the model's when there is none of that name.
  void set_equality_active(const std::string& name, bool active);
  bool equality_active(const std::string& name) const;
  // The live scene, for evaluating an experiment (ground truth: a learner
  // must not see it). World position (3, m) of a site; world pose of a body:
  // position (3, m) and orientation (4, w x y z, w >= 0). An unknown name
  // raises std::invalid_argument listing the model's.
  Vector site_position(const std::string& site) const;
  std::pair<Vector, Vector> body_pose(const std::string& body) const;
  // The geom name pairs in contact now (each pair once, MuJoCo's geom order).
  std::vector<std::pair<std::string, std::string>> contact_pairs() const;
  // The model's shape of geom `geom` (not live: faults move bodies, not
  // geoms in their bodies). An unknown name raises std::invalid_argument
  // listing the model's named geoms.
  GeomShape geom_shape(const std::string& geom) const;
  // Releases every joint, removes every body offset, restores the payload
  // and every equality constraint's activity as the model states it.
  void clear_faults();

  // The raw MuJoCo handles, for the renderer and for tests. Owned by the plant.
  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }
  // Mutable handles for MuJoCo calls that take non-const pointers but do not
  // advance the simulation (mjv_updateScene, mj_forward after a pose change).
  mjModel& mutable_model() { return *model_; }
  mjData& mutable_data() { return *data_; }

 private:
  struct BlockedJoint {
    int joint;                  // MuJoCo joint id
    mjtNum held;                // the angle it is held at, rad or m
    mjtByte limited;            // the model's own limit settings, restored on release
    mjtNum range[2];
    mjtNum solref[mjNREF];
  };

  void validate_command(const VectorRef& command);
  void settle_at(const mjtNum* qpos);  // rest state at qpos, buffers at home
  void read_truth();                   // truth_ from data_
  void read_sensors();                 // read_truth(), then observation_ through the sensor noise
  int joint_id(const std::string& name) const;
  int body_id(const std::string& name) const;
  int equality_id(const std::string& name) const;
  int site_id(const std::string& name) const;
  int geom_id(const std::string& name) const;

  // The MJCF file a plant loads (find_model's answer).
  struct ModelFile {
    std::string path;
  };
  Plant(ModelFile file, const PlantConfig& config);

  // Mutable: faults edit joint limits, body frames and the payload in place
  // (the nominal values stay in description_).
  UniqueMjModel model_;
  const PlantDescription description_;
  UniqueMjData data_;
  UniqueMjData scratch_;  // for mj_setConst after a payload change (only with a payload)
  std::uint64_t seed_ = 0;
  Rng rng_;
  Rng delay_rng_;  // the varying dead time's draws: apart, so jitter leaves the sensor noise as it was
  SensorNoise noise_;  // what the sensors read with (config or model)
  int steps_per_control_ = 1;
  int dead_time_steps_ = 0;
  Vector command_;  // (n_commands) the validated command of the present step
  std::unique_ptr<CommandDelay> delay_;
  // PAMs: the bank and its gathered inputs (dim n_pams).
  std::unique_ptr<PamBank> pams_;
  Vector pam_desired_, pam_length_, pam_velocity_;
  // PID servos: the bank and its gathered inputs (dim n_pid_servos).
  std::unique_ptr<JointPidBank> pids_;
  Vector pid_reference_, pid_position_, pid_velocity_;
  Observation observation_;
  GroundTruth truth_;
  std::vector<BlockedJoint> blocked_;
  std::vector<mjtByte> nominal_eq_active_;  // (neq) the model's own, for clear_faults
};

}  // namespace myoctl::sim
