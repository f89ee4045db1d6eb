#include "myoctl/sim/plant_description.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "myoctl/core/errors.h"
#include "myoctl/sim/custom_fields.h"
#include "myoctl/sim/mujoco_handles.h"

namespace myoctl::sim {
namespace {

std::string name_of(const mjModel& m, int type, int id) {
  const char* n = mj_id2name(&m, type, id);
  return n ? std::string(n) : std::string();
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

ActuatorKind classify(const mjModel& m, int i, const std::string& name) {
  if (starts_with(name, "pam_")) return ActuatorKind::kPam;
  if (starts_with(name, "pid_")) return ActuatorKind::kPidServo;
  if (m.actuator_dyntype[i] == mjDYN_MUSCLE && m.actuator_gaintype[i] == mjGAIN_MUSCLE) return ActuatorKind::kMuscle;
  const bool on_joint = m.actuator_trntype[i] == mjTRN_JOINT || m.actuator_trntype[i] == mjTRN_JOINTINPARENT;
  const bool fixed_gain = m.actuator_gaintype[i] == mjGAIN_FIXED && m.actuator_dyntype[i] == mjDYN_NONE;
  if (on_joint && fixed_gain && m.actuator_biastype[i] == mjBIAS_AFFINE &&
      m.actuator_biasprm[mjNBIAS * i + 1] == -m.actuator_gainprm[mjNGAIN * i] && m.actuator_gainprm[mjNGAIN * i] > 0) {
    return ActuatorKind::kPositionServo;
  }
  if (fixed_gain && m.actuator_biastype[i] == mjBIAS_NONE) return ActuatorKind::kMotor;
  return ActuatorKind::kOther;
}

// A PAM must be a plain force input on a tendon: myoctl computes the force.
void check_pam_actuator(const mjModel& m, int i, const std::string& name) {
  std::string problem;
  if (m.actuator_trntype[i] != mjTRN_TENDON) problem = "its transmission must be a tendon";
  else if (m.actuator_dyntype[i] != mjDYN_NONE) problem = "it must have no activation dynamics (dyntype none)";
  else if (m.actuator_gaintype[i] != mjGAIN_FIXED || m.actuator_gainprm[mjNGAIN * i] != 1.0) problem = "it needs gaintype fixed, gainprm 1";
  else if (m.actuator_biastype[i] != mjBIAS_NONE) problem = "it needs biastype none";
  else if (m.actuator_gear[6 * i] != 1.0) problem = "its gear must be 1";
  else if (m.actuator_ctrllimited[i]) problem = "it must not be ctrllimited (myoctl sets its force)";
  if (!problem.empty()) {
    throw std::invalid_argument("model: PAM actuator '" + name + "' is not a <general> force input: " + problem);
  }
}

// A PID servo must be a plain torque input on one joint: myoctl computes the
// torque, and the forcerange is its limit.
void check_pid_actuator(const mjModel& m, int i, const std::string& name) {
  std::string problem;
  const bool on_joint = m.actuator_trntype[i] == mjTRN_JOINT;
  const int j = m.actuator_trnid[2 * i];
  if (!on_joint || !(m.jnt_type[j] == mjJNT_HINGE || m.jnt_type[j] == mjJNT_SLIDE)) {
    problem = "its transmission must be a hinge or slide joint";
  } else if (m.actuator_dyntype[i] != mjDYN_NONE) problem = "it must have no activation dynamics (dyntype none)";
  else if (m.actuator_gaintype[i] != mjGAIN_FIXED || m.actuator_gainprm[mjNGAIN * i] != 1.0) problem = "it needs gaintype fixed, gainprm 1 (a <motor>)";
  else if (m.actuator_biastype[i] != mjBIAS_NONE) problem = "it needs biastype none (a <motor>)";
  else if (m.actuator_gear[6 * i] != 1.0) problem = "its gear must be 1";
  else if (m.actuator_ctrllimited[i]) problem = "it must not be ctrllimited (myoctl sets its torque)";
  else if (!m.actuator_forcelimited[i] || !(m.actuator_forcerange[2 * i] < 0 && m.actuator_forcerange[2 * i + 1] > 0)) {
    problem = "it needs a forcerange around 0 (the torque limit)";
  }
  if (!problem.empty()) {
    throw std::invalid_argument("model: PID servo actuator '" + name + "' is not a <motor> torque input: " + problem);
  }
}

}  // namespace

const char* to_string(ActuatorKind kind) {
  switch (kind) {
    case ActuatorKind::kMuscle: return "muscle";
    case ActuatorKind::kPam: return "pam";
    case ActuatorKind::kPositionServo: return "position";
    case ActuatorKind::kPidServo: return "pid";
    case ActuatorKind::kMotor: return "motor";
    case ActuatorKind::kOther: return "other";
  }
  return "other";
}

PlantDescription::PlantDescription(const mjModel& m, std::string model_path)
    : model_path_(std::move(model_path)), physics_dt_(m.opt.timestep) {
  default_control_dt_ = custom_scalar(m, "myoctl_control_dt", 10 * physics_dt_);
  default_dead_time_ = custom_scalar(m, "myoctl_dead_time", 0.0);
  clamp_commands_ = custom_scalar(m, "myoctl_clamp_commands", 0.0) != 0.0;
  read_actuators(m);
  read_markers_joints_cameras(m);
  read_payload(m);
  read_home(m);
}

const PamConfig& PlantDescription::pam_params(Index i) const {
  check_in_range("pam index", static_cast<double>(i), 0, static_cast<double>(n_pams()) - 1);
  return pam_params_[static_cast<std::size_t>(i)];
}

// Kind and range of each command; PAM parameters.
void PlantDescription::read_actuators(const mjModel& m) {
  command_min_.resize(m.nu);
  command_max_.resize(m.nu);
  PamConfig pam_base;
  if (auto text = custom_text(m, "pam:defaults")) {
    pam_base = pam_params_from_keys(parse_key_values(*text, "model text pam:defaults"), PamConfig{},
                                    "model text pam:defaults");
  }
  JointPidGains pid_base;
  if (auto text = custom_text(m, "pid:defaults")) {
    pid_base = joint_pid_gains_from_keys(parse_key_values(*text, "model text pid:defaults"), JointPidGains{},
                                         "model text pid:defaults");
  }
  for (int i = 0; i < m.nu; ++i) {
    const std::string name = name_of(m, mjOBJ_ACTUATOR, i);
    const ActuatorKind kind = classify(m, i, name);
    command_names_.push_back(name);
    command_kinds_.push_back(kind);
    const bool limited = m.actuator_ctrllimited[i] != 0;
    double lo = limited ? m.actuator_ctrlrange[2 * i] : -mjMAXVAL;
    double hi = limited ? m.actuator_ctrlrange[2 * i + 1] : mjMAXVAL;
    if (kind == ActuatorKind::kMuscle && !limited) {
      lo = 0.0;
      hi = 1.0;
    } else if (kind == ActuatorKind::kPam) {
      check_pam_actuator(m, i, name);
      PamConfig p = pam_base;
      const std::string field = "model text pam:" + name;
      if (auto text = custom_text(m, "pam:" + name)) p = pam_params_from_keys(parse_key_values(*text, field), p, field);
      pam_params_.push_back(p);
      pam_commands_.push_back(i);
      lo = 0.0;
      hi = p.p_max;
    } else if (kind == ActuatorKind::kPidServo) {
      check_pid_actuator(m, i, name);
      const int j = m.actuator_trnid[2 * i];
      JointPidGains g = pid_base;
      g.torque_limit = std::min(-m.actuator_forcerange[2 * i], m.actuator_forcerange[2 * i + 1]);
      const std::string field = "model text pid:" + name;
      if (auto text = custom_text(m, "pid:" + name)) g = joint_pid_gains_from_keys(parse_key_values(*text, field), g, field);
      validate_joint_pid_gains(g, field);
      pid_gains_.push_back(g);
      pid_commands_.push_back(i);
      pid_qpos_.push_back(m.jnt_qposadr[j]);
      pid_dofs_.push_back(m.jnt_dofadr[j]);
      if (m.jnt_limited[j]) {
        lo = m.jnt_range[2 * j];
        hi = m.jnt_range[2 * j + 1];
      }
    } else if (kind == ActuatorKind::kPositionServo && !limited) {
      const int j = m.actuator_trnid[2 * i];
      if (m.jnt_limited[j]) {
        const double g = m.actuator_gear[6 * i];
        lo = std::min(g * m.jnt_range[2 * j], g * m.jnt_range[2 * j + 1]);
        hi = std::max(g * m.jnt_range[2 * j], g * m.jnt_range[2 * j + 1]);
      }
    }
    // MuJoCo zeroes every control when one exceeds mjMAXVAL (1e10) in
    // magnitude (mj_fwdActuation's bad-control check), so no range reaches
    // past it: what a Plant validates (or clamps to) is what MuJoCo applies.
    if (lo > mjMAXVAL || hi < -mjMAXVAL) {
      std::ostringstream s;
      s << "actuator '" << name << "': command range [" << lo << ", " << hi << "] lies beyond MuJoCo's control limit +-"
        << mjMAXVAL;
      throw std::invalid_argument(s.str());
    }
    command_min_[i] = std::max(lo, -mjMAXVAL);
    command_max_[i] = std::min(hi, mjMAXVAL);
  }
}

// Markers (with their AprilTags), hinge and slide joints, cameras, sensor
// noise, the stated workspace.
void PlantDescription::read_markers_joints_cameras(const mjModel& m) {
  for (int s = 0; s < m.nsite; ++s) {
    Marker mk;
    mk.name = name_of(m, mjOBJ_SITE, s);
    if (!starts_with(mk.name, "marker")) continue;
    mk.site = s;
    mk.body = name_of(m, mjOBJ_BODY, m.site_bodyid[s]);
    if (auto tag = custom_numeric(m, "tag:" + mk.name)) {
      const Vector& t = *tag;
      if (t.size() != 2 || !(t[0] >= 0) || t[0] != std::floor(t[0]) || !(t[1] > 0)) {
        throw std::invalid_argument("model: numeric tag:" + mk.name + " must be \"ID SIZE_M\" (integer id >= 0, size > 0)");
      }
      mk.tag_id = static_cast<int>(t[0]);
      mk.tag_size = t[1];
    }
    marker_names_.push_back(mk.name);
    markers_.push_back(mk);
  }
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] == mjJNT_HINGE || m.jnt_type[j] == mjJNT_SLIDE) {
      joint_ids_.push_back(j);
      joint_qpos_.push_back(m.jnt_qposadr[j]);
      joint_dof_.push_back(m.jnt_dofadr[j]);
      joint_names_.push_back(name_of(m, mjOBJ_JOINT, j));
    }
  }
  for (int c = 0; c < m.ncam; ++c) camera_names_.push_back(name_of(m, mjOBJ_CAMERA, c));
  noise_ = sensor_noise_from_model(m);
  workspace_ = custom_numeric(m, "myoctl_workspace").value_or(Vector::Zero(3));
  check_size("model numeric myoctl_workspace", workspace_.size(), 3);
  workspace_marker_ = markers_.empty() ? -1 : 0;
  if (auto w = custom_text(m, "myoctl_workspace_marker")) {
    const auto it = std::find(marker_names_.begin(), marker_names_.end(), *w);
    if (it == marker_names_.end()) {
      throw std::invalid_argument("model: text myoctl_workspace_marker names no marker site: '" + *w + "'");
    }
    workspace_marker_ = static_cast<Index>(it - marker_names_.begin());
  }
}

// Nominal body frames and the payload as loaded.
void PlantDescription::read_payload(const mjModel& m) {
  nominal_body_pos_.assign(m.body_pos, m.body_pos + 3 * m.nbody);
  nominal_body_quat_.assign(m.body_quat, m.body_quat + 4 * m.nbody);
  payload_body_ = mj_name2id(&m, mjOBJ_BODY, "payload");
  if (payload_body_ >= 0) {
    payload_nominal_mass_ = m.body_mass[payload_body_];
    for (int k = 0; k < 3; ++k) payload_nominal_inertia_[k] = m.body_inertia[3 * payload_body_ + k];
    payload_radius_ = custom_scalar(m, "myoctl_payload_radius", 0.05);
    check_positive("model numeric myoctl_payload_radius", payload_radius_);
  }
}

// The home posture, the transmission lengths there (they fix the PAMs'
// cables and the servos' home targets) and the home command.
void PlantDescription::read_home(const mjModel& m) {
  const int key = mj_name2id(&m, mjOBJ_KEY, "home");
  const mjtNum* home = key >= 0 ? m.key_qpos + static_cast<std::size_t>(key) * m.nq : m.qpos0;
  home_qpos_.assign(home, home + m.nq);
  const UniqueMjData data = make_data(m);
  mjData* d = data.get();
  mujoco_call("PlantDescription", [&] {
    mj_resetData(&m, d);
    mju_copy(d->qpos, home_qpos_.data(), m.nq);
    mj_forward(&m, d);
  });
  const Index nu = n_commands();
  home_lengths_ = Eigen::Map<const Vector>(d->actuator_length, nu);
  home_command_ = Vector::Zero(nu);
  for (Index i = 0; i < nu; ++i) {
    const ActuatorKind kind = command_kinds_[static_cast<std::size_t>(i)];
    double h = 0.0;
    if (kind == ActuatorKind::kPositionServo || kind == ActuatorKind::kPidServo) h = home_lengths_[i];
    else if (kind == ActuatorKind::kMuscle || kind == ActuatorKind::kPam) h = command_min_[i];
    home_command_[i] = std::clamp(h, command_min_[i], command_max_[i]);
  }
  if (auto h = custom_numeric(m, "myoctl_home_command")) {
    check_size("model numeric myoctl_home_command", h->size(), nu);
    for (Index i = 0; i < nu; ++i) {
      check_in_range("model numeric myoctl_home_command[" + std::to_string(i) + "]", (*h)[i], command_min_[i],
                     command_max_[i]);
    }
    home_command_ = *h;
  }
}

}  // namespace myoctl::sim
