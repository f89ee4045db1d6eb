#include "myoctl/sim/plant.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "myoctl/core/errors.h"
#include "myoctl/sim/model_files.h"
#include "myoctl/sim/mujoco_frames.h"

namespace myoctl::sim {
namespace {

std::string name_of(const mjModel& m, int type, int id) {
  const char* n = mj_id2name(&m, type, id);
  return n ? std::string(n) : std::string();
}

// Sum of the warnings that mean the simulation is no longer trustworthy.
int instability_warnings(const mjData& d) {
  return d.warning[mjWARN_BADQPOS].number + d.warning[mjWARN_BADQVEL].number + d.warning[mjWARN_BADQACC].number +
         d.warning[mjWARN_CONTACTFULL].number + d.warning[mjWARN_CNSTRFULL].number;
}

// The varying dead time's generator: its own stream from the plant's seed.
std::uint64_t delay_seed(std::uint64_t seed) { return seed ^ 0x9E3779B97F4A7C15ULL; }

}  // namespace

std::vector<std::string> Plant::models() { return bundled_models(); }

Plant::~Plant() = default;

Plant::Plant(const std::string& model, const PlantConfig& config)
    : Plant(ModelFile{find_model(model)}, config) {}

Plant::Plant(ModelFile file, const PlantConfig& config)
    : model_(load_mjcf(file.path)), description_(*model_, std::move(file.path)), data_(make_data(*model_)),
      seed_(config.seed), rng_(config.seed), delay_rng_(delay_seed(config.seed)), noise_(config.noise.value_or(description_.sensor_noise())) {
  const PlantDescription& desc = description_;
  nominal_eq_active_.assign(model_->eq_active, model_->eq_active + model_->neq);
  if (config.noise) validate(noise_, "noise");
  const double physics_dt = desc.physics_dt();
  const double control_dt = config.control_dt.value_or(desc.default_control_dt());
  const double dead_time = config.dead_time.value_or(desc.default_dead_time());
  check_positive("control_dt", control_dt);
  check_non_negative("dead_time", dead_time);
  // Range-checked before the conversion to int (a control_dt of 2^32 physics
  // steps would wrap to 0).
  steps_per_control_ = std::max(
      1, static_cast<int>(rounded_count("control_dt", control_dt, physics_dt, 0, kMaxStepsPerControl)));
  dead_time_steps_ = static_cast<int>(rounded_count("dead_time", dead_time, physics_dt, 0, kMaxDelaySteps));
  if (desc.has_payload()) scratch_ = make_data(*model_);

  // State, sized once: the PAMs' cables fixed by the transmission lengths at
  // home, the dead-time line, the reading buffers.
  const Index nu = n_commands(), np = n_pams(), nm = n_markers(), nj = n_joints();
  pam_desired_.resize(np);
  pam_length_.resize(np);
  pam_velocity_.resize(np);
  for (Index k = 0; k < np; ++k) pam_length_[k] = desc.home_actuator_lengths()[pam_commands()[static_cast<std::size_t>(k)]];
  pams_ = std::make_unique<PamBank>(desc.all_pam_params(), physics_dt, pam_length_);
  const Index ns = n_pid_servos();
  for (auto* v : {&pid_reference_, &pid_position_, &pid_velocity_}) v->resize(ns);
  pids_ = std::make_unique<JointPidBank>(desc.pid_gains(), physics_dt, steps_per_control_);
  const int jitter_steps = static_cast<int>(
      rounded_count("dead_time_jitter", config.dead_time_jitter, physics_dt, 0, kMaxDelaySteps - dead_time_steps_));
  delay_ = std::make_unique<CommandDelay>(nu, dead_time_steps_, jitter_steps);
  command_ = desc.home_command();
  for (auto* o : {&observation_.marker_positions, &truth_.marker_positions}) o->resize(nm, 3);
  for (auto* o : {&observation_.marker_orientations, &truth_.marker_orientations}) o->resize(nm, 4);
  for (auto* v : {&observation_.actuator_lengths, &truth_.actuator_lengths, &truth_.actuator_velocities,
                  &truth_.actuator_forces, &truth_.applied_commands}) {
    v->resize(nu);
  }
  for (auto* v : {&observation_.pressures, &truth_.pressures, &truth_.pam_tensions, &truth_.pam_contractions}) {
    v->resize(np);
  }
  for (auto* v : {&observation_.joint_positions, &observation_.joint_velocities, &truth_.joint_positions,
                  &truth_.joint_velocities, &truth_.dynamics.joint_positions, &truth_.dynamics.joint_velocities,
                  &truth_.dynamics.joint_accelerations, &truth_.dynamics.joint_torques}) {
    v->resize(nj);
  }
  reset();
}

void Plant::settle_at(const mjtNum* qpos) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  const Vector& home = description_.home_command();
  const std::vector<Index>& pams = description_.pam_commands();
  const std::vector<Index>& pids = description_.pid_commands();
  const double time = d->time;
  mujoco_call("Plant: settling at rest", [&] {
    mj_resetData(m, d);
    mju_copy(d->qpos, qpos, m->nq);
    for (const BlockedJoint& b : blocked_) d->qpos[m->jnt_qposadr[b.joint]] = b.held;
    d->time = time;
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = home[i];
    for (const Index i : pams) d->ctrl[i] = 0.0;
    for (const Index i : pids) d->ctrl[i] = 0.0;
    mj_forward(m, d);
  });
  for (Index k = 0; k < n_pams(); ++k) {
    const Index i = pams[static_cast<std::size_t>(k)];
    pam_length_[k] = d->actuator_length[i];
    pam_desired_[k] = home[i];
  }
  pams_->reset(pam_length_, pam_desired_);
  for (Index k = 0; k < n_pid_servos(); ++k) pid_reference_[k] = home[pids[static_cast<std::size_t>(k)]];
  pids_->reset(pid_reference_);
  delay_->fill(home);
  command_ = home;
  truth_.applied_commands = home;
  // No physics step yet: the dynamics sample is the present state.
  const std::vector<int>& qadr = description_.joint_qpos();
  const std::vector<int>& dof = description_.joint_dofs();
  for (Index k = 0; k < n_joints(); ++k) {
    const std::size_t j = static_cast<std::size_t>(k);
    truth_.dynamics.joint_positions[k] = d->qpos[qadr[j]];
    truth_.dynamics.joint_velocities[k] = d->qvel[dof[j]];
    truth_.dynamics.joint_accelerations[k] = d->qacc[dof[j]];
    truth_.dynamics.joint_torques[k] = d->qfrc_actuator[dof[j]];
  }
  truth_.dynamics.time = d->time;
}

void Plant::reset(std::optional<std::uint64_t> seed) {
  if (seed) seed_ = *seed;
  rng_ = Rng(seed_);
  delay_rng_ = Rng(delay_seed(seed_));
  data_->time = 0.0;
  settle_at(description_.home_qpos().data());
  read_sensors();
}

const Observation& Plant::home() {
  settle_at(description_.home_qpos().data());
  read_sensors();
  return observation_;
}

const Observation& Plant::set_joint_positions(const VectorRef& positions) {
  check_size("positions", positions.size(), n_joints());
  check_finite("positions", positions);
  const mjModel& m = *model_;
  std::vector<mjtNum> qpos(description_.home_qpos());
  for (Index k = 0; k < n_joints(); ++k) {
    const std::size_t jk = static_cast<std::size_t>(k);
    const int j = description_.joint_ids()[jk];
    const bool blocked = std::any_of(blocked_.begin(), blocked_.end(), [&](const BlockedJoint& b) { return b.joint == j; });
    if (!blocked && m.jnt_limited[j]) {
      check_in_range("positions[" + std::to_string(k) + "] (" + joint_names()[jk] + ")", positions[k],
                     m.jnt_range[2 * j], m.jnt_range[2 * j + 1]);
    }
    qpos[static_cast<std::size_t>(description_.joint_qpos()[jk])] = positions[k];
  }
  settle_at(qpos.data());
  read_sensors();
  return observation_;
}

void Plant::validate_command(const VectorRef& command) {
  const Index nu = n_commands();
  if (command.size() != nu) check_size("command", command.size(), nu);
  const Vector& lo = command_min();
  const Vector& hi = command_max();
  const bool clamp = clamps_commands();
  for (Index i = 0; i < nu; ++i) {
    double c = command[i];
    const bool finite = std::isfinite(c);
    if (finite && clamp) c = std::clamp(c, lo[i], hi[i]);
    if (!finite || c < lo[i] || c > hi[i]) {
      std::ostringstream s;
      s << "entry " << i << " (" << command_names()[static_cast<std::size_t>(i)] << ") must be finite and in ["
        << lo[i] << ", " << hi[i] << "], got " << command[i];
      throw_argument_error("command", s.str());
    }
    command_[i] = c;
  }
}

const Observation& Plant::step(const VectorRef& command) {
  validate_command(command);
  mjModel* m = model_.get();
  mjData* d = data_.get();
  const int warnings_before = instability_warnings(*d);  // MuJoCo resets the data on bad numbers
  const Index np = n_pams(), nj = n_joints();
  const std::vector<Index>& pams = description_.pam_commands();
  const std::vector<int>& qadr = description_.joint_qpos();
  const std::vector<int>& dof = description_.joint_dofs();
  const Index ns = n_pid_servos();
  const std::vector<Index>& pids = description_.pid_commands();
  const std::vector<int>& pid_qadr = description_.pid_qpos();
  const std::vector<int>& pid_dof = description_.pid_dofs();
  if (delay_->max_extra() > 0) {
    delay_->set_extra_delay(static_cast<int>(delay_rng_.integer(static_cast<std::uint64_t>(delay_->max_extra()) + 1)));
  }
  mujoco_call("Plant::step", [&] {
    for (int k = 0; k < steps_per_control_; ++k) {
      const Vector& u = delay_->push(command_);
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = u[i];
      mj_step1(m, d);  // positions, velocities, transmission lengths and rates
      const bool last = k + 1 == steps_per_control_;
      if (last) {
        for (Index j = 0; j < nj; ++j) {
          truth_.dynamics.joint_positions[j] = d->qpos[qadr[static_cast<std::size_t>(j)]];
          truth_.dynamics.joint_velocities[j] = d->qvel[dof[static_cast<std::size_t>(j)]];
        }
        truth_.dynamics.time = d->time;
        truth_.applied_commands = u;
      }
      if (np > 0) {
        for (Index p = 0; p < np; ++p) {
          const Index i = pams[static_cast<std::size_t>(p)];
          pam_desired_[p] = u[i];
          pam_length_[p] = d->actuator_length[i];
          pam_velocity_[p] = d->actuator_velocity[i];
        }
        pams_->step(pam_desired_, pam_length_, pam_velocity_);
        const Vector& tension = pams_->tensions();
        for (Index p = 0; p < np; ++p) d->ctrl[pams[static_cast<std::size_t>(p)]] = -tension[p];
      }
      if (ns > 0) {
        for (Index s = 0; s < ns; ++s) {
          const std::size_t k = static_cast<std::size_t>(s);
          pid_reference_[s] = u[pids[k]];
          pid_position_[s] = d->qpos[pid_qadr[k]];
          pid_velocity_[s] = d->qvel[pid_dof[k]];
        }
        pids_->step(pid_reference_, pid_position_, pid_velocity_);
        const Vector& torque = pids_->torques();
        for (Index s = 0; s < ns; ++s) d->ctrl[pids[static_cast<std::size_t>(s)]] = torque[s];
      }
      mj_step2(m, d);  // forces, acceleration, integration
      if (last) {
        for (Index j = 0; j < nj; ++j) {
          truth_.dynamics.joint_accelerations[j] = d->qacc[dof[static_cast<std::size_t>(j)]];
          truth_.dynamics.joint_torques[j] = d->qfrc_actuator[dof[static_cast<std::size_t>(j)]];
        }
      }
    }
  });
  if (instability_warnings(*d) != warnings_before) {
    const char* kinds[] = {"bad qpos", "bad qvel", "bad qacc", "contact list full", "constraint list full"};
    const int ids[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL};
    std::string which;
    for (int k = 0; k < 5; ++k) {
      if (d->warning[ids[k]].number > 0) {
        which += (which.empty() ? "" : ", ") + std::string(kinds[k]) + " (index " +
                 std::to_string(d->warning[ids[k]].lastinfo) + ")";
      }
    }
    read_sensors();
    throw std::runtime_error("Plant::step: the simulation of '" + model_path() + "' became unstable: " + which +
                             "; reset() the plant");
  }
  read_sensors();
  return observation_;
}

void Plant::read_truth() {
  const mjData& d = *data_;
  truth_.time = d.time;
  const std::vector<Marker>& marks = markers();
  for (Index k = 0; k < n_markers(); ++k) {
    const int s = marks[static_cast<std::size_t>(k)].site;
    for (int c = 0; c < 3; ++c) truth_.marker_positions(k, c) = d.site_xpos[3 * s + c];
    double q[4];
    site_quaternion(d, s, q);
    for (int c = 0; c < 4; ++c) truth_.marker_orientations(k, c) = q[c];
  }
  for (Index i = 0; i < n_commands(); ++i) {
    truth_.actuator_lengths[i] = d.actuator_length[i];
    truth_.actuator_velocities[i] = d.actuator_velocity[i];
    truth_.actuator_forces[i] = d.actuator_force[i];
  }
  if (n_pams() > 0) {
    truth_.pressures = pams_->pressures();
    truth_.pam_tensions = pams_->tensions();
    truth_.pam_contractions = pams_->contractions();
  }
  const std::vector<int>& qadr = description_.joint_qpos();
  const std::vector<int>& dof = description_.joint_dofs();
  for (Index k = 0; k < n_joints(); ++k) {
    truth_.joint_positions[k] = d.qpos[qadr[static_cast<std::size_t>(k)]];
    truth_.joint_velocities[k] = d.qvel[dof[static_cast<std::size_t>(k)]];
  }
}

void Plant::read_sensors() {
  read_truth();
  // The sensors: the truth through the model's noise and quantisation.
  const SensorNoise& noise = sensor_noise();
  Observation& o = observation_;
  o.time = truth_.time;
  for (Index k = 0; k < n_markers(); ++k) {
    for (int c = 0; c < 3; ++c) {
      o.marker_positions(k, c) = corrupt(truth_.marker_positions(k, c), noise.marker_position_std, 0.0, rng_);
    }
    double q[4];
    for (int c = 0; c < 4; ++c) q[c] = truth_.marker_orientations(k, c);
    corrupt_quaternion(q, noise.marker_rotation_std, rng_);
    const double sign = q[0] < 0 ? -1.0 : 1.0;
    for (int c = 0; c < 4; ++c) o.marker_orientations(k, c) = sign * q[c];
  }
  const mjModel& m = *model_;
  for (Index i = 0; i < n_commands(); ++i) {
    const bool on_joint = m.actuator_trntype[i] == mjTRN_JOINT || m.actuator_trntype[i] == mjTRN_JOINTINPARENT;
    o.actuator_lengths[i] =
        on_joint ? corrupt(truth_.actuator_lengths[i], noise.joint_position_std, noise.joint_position_step, rng_)
                 : corrupt(truth_.actuator_lengths[i], noise.length_std, noise.length_step, rng_);
  }
  o.pressures = truth_.pressures;
  corrupt(o.pressures, noise.pressure_std, noise.pressure_step, rng_);
  o.joint_positions = truth_.joint_positions;
  corrupt(o.joint_positions, noise.joint_position_std, noise.joint_position_step, rng_);
  o.joint_velocities = truth_.joint_velocities;
  corrupt(o.joint_velocities, noise.joint_velocity_std, noise.joint_velocity_step, rng_);
}

int Plant::joint_id(const std::string& name) const {
  const int j = mj_name2id(model_.get(), mjOBJ_JOINT, name.c_str());
  const std::vector<int>& ids = description_.joint_ids();
  if (j >= 0 && std::find(ids.begin(), ids.end(), j) != ids.end()) return j;
  std::string known;
  for (const auto& n : joint_names()) known += (known.empty() ? "" : ", ") + n;
  throw_argument_error("joint", "no hinge or slide joint '" + name + "'; known: " + known);
}

int Plant::equality_id(const std::string& name) const {
  const int e = mj_name2id(model_.get(), mjOBJ_EQUALITY, name.c_str());
  if (e >= 0) return e;
  std::string known;
  for (int i = 0; i < model_->neq; ++i) known += (known.empty() ? "" : ", ") + name_of(*model_, mjOBJ_EQUALITY, i);
  throw_argument_error("name", "no equality constraint '" + name + "'; known: " + (known.empty() ? "none" : known));
}

int Plant::site_id(const std::string& name) const {
  const int s = mj_name2id(model_.get(), mjOBJ_SITE, name.c_str());
  if (s >= 0) return s;
  std::string known;
  for (int i = 0; i < model_->nsite; ++i) known += (known.empty() ? "" : ", ") + name_of(*model_, mjOBJ_SITE, i);
  throw_argument_error("site", "no site '" + name + "'; known: " + (known.empty() ? "none" : known));
}

Vector Plant::site_position(const std::string& site) const {
  const int s = site_id(site);
  return Eigen::Map<const Vector>(data_->site_xpos + 3 * s, 3);
}

std::pair<Vector, Vector> Plant::body_pose(const std::string& body) const {
  const int b = body_id(body);
  Vector quat = Eigen::Map<const Vector>(data_->xquat + 4 * b, 4);
  if (quat[0] < 0) quat = -quat;
  return {Eigen::Map<const Vector>(data_->xpos + 3 * b, 3), quat};
}

std::vector<std::pair<std::string, std::string>> Plant::contact_pairs() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : contact_geom_pairs(*data_)) out.emplace_back(geom_label(*model_, a), geom_label(*model_, b));
  return out;
}

int Plant::geom_id(const std::string& name) const {
  const int g = mj_name2id(model_.get(), mjOBJ_GEOM, name.c_str());
  if (g >= 0) return g;
  std::string known;
  for (int i = 0; i < model_->ngeom; ++i) {
    const std::string n = name_of(*model_, mjOBJ_GEOM, i);
    if (!n.empty()) known += (known.empty() ? "" : ", ") + n;
  }
  throw_argument_error("geom", "no geom '" + name + "'; known: " + (known.empty() ? "none" : known));
}

GeomShape Plant::geom_shape(const std::string& geom) const {
  const mjModel& m = *model_;
  const int g = geom_id(geom);
  GeomShape out;
  switch (m.geom_type[g]) {
    case mjGEOM_PLANE: out.type = "plane"; break;
    case mjGEOM_HFIELD: out.type = "hfield"; break;
    case mjGEOM_SPHERE: out.type = "sphere"; break;
    case mjGEOM_CAPSULE: out.type = "capsule"; break;
    case mjGEOM_ELLIPSOID: out.type = "ellipsoid"; break;
    case mjGEOM_CYLINDER: out.type = "cylinder"; break;
    case mjGEOM_BOX: out.type = "box"; break;
    case mjGEOM_MESH: out.type = "mesh"; break;
    default: out.type = "other"; break;
  }
  for (int k = 0; k < 3; ++k) {
    out.size[k] = m.geom_size[3 * g + k];
    out.pos[k] = m.geom_pos[3 * g + k];
  }
  for (int k = 0; k < 4; ++k) out.quat[k] = m.geom_quat[4 * g + k];
  const int b = m.geom_bodyid[g];
  out.body = b == 0 ? "world" : name_of(m, mjOBJ_BODY, b);
  return out;
}

int Plant::body_id(const std::string& name) const {
  const int b = mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
  if (b > 0) return b;  // 0 is the world, which cannot move
  std::string known;
  for (int i = 1; i < model_->nbody; ++i) known += (known.empty() ? "" : ", ") + name_of(*model_, mjOBJ_BODY, i);
  throw_argument_error("body", "no body '" + name + "'; known: " + known);
}

}  // namespace myoctl::sim
