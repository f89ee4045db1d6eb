#include "myoctl/sim/joint_pid.h"

#include <algorithm>
#include <cmath>

#include "myoctl/core/errors.h"

namespace myoctl::sim {
namespace {

// Checks the arguments before any member is built from them.
std::vector<JointPidGains> validated(std::vector<JointPidGains> gains, double dt, int steps_per_control) {
  check_positive("physics_dt", dt);
  if (steps_per_control < 1) {
    throw_argument_error("steps_per_control", "must be >= 1, got " + std::to_string(steps_per_control));
  }
  for (std::size_t i = 0; i < gains.size(); ++i) validate_joint_pid_gains(gains[i], "PID " + std::to_string(i));
  return gains;
}

}  // namespace

const std::vector<std::string>& joint_pid_keys() {
  static const std::vector<std::string> keys = {"kp_Nm_per_rad", "ki_Nm_per_rad_s", "kd_Nms_per_rad"};
  return keys;
}

JointPidGains joint_pid_gains_from_keys(const std::map<std::string, double>& keys, const JointPidGains& base,
                                        const std::string& field) {
  JointPidGains g = base;
  for (const auto& [key, v] : keys) {
    if (key == "kp_Nm_per_rad") g.kp = v;
    else if (key == "ki_Nm_per_rad_s") g.ki = v;
    else if (key == "kd_Nms_per_rad") g.kd = v;
    else {
      std::string known;
      for (const auto& k : joint_pid_keys()) known += (known.empty() ? "" : ", ") + k;
      throw_argument_error(field, "unknown PID parameter '" + key + "'; known: " + known);
    }
  }
  validate_joint_pid_gains(g, field);
  return g;
}

void validate_joint_pid_gains(const JointPidGains& g, const std::string& field) {
  auto fail = [&](const std::string& what) { throw_argument_error(field, what); };
  if (!(std::isfinite(g.kp) && g.kp > 0)) fail("kp_Nm_per_rad must be > 0");
  if (!(std::isfinite(g.ki) && g.ki >= 0)) fail("ki_Nm_per_rad_s must be >= 0");
  if (!(std::isfinite(g.kd) && g.kd >= 0)) fail("kd_Nms_per_rad must be >= 0");
  if (!(std::isfinite(g.torque_limit) && g.torque_limit > 0)) fail("the torque limit (forcerange) must be > 0");
}

JointPidBank::JointPidBank(std::vector<JointPidGains> gains, double physics_dt, int steps_per_control)
    : gains_(validated(std::move(gains), physics_dt, steps_per_control)), dt_(physics_dt), window_(steps_per_control) {
  const Index n = size();
  history_ = Matrix::Zero(n, window_);
  integral_ = Vector::Zero(n);
  torque_ = Vector::Zero(n);
  reference_rate_ = Vector::Zero(n);
}

void JointPidBank::reset(const VectorRef& reference) {
  check_size("reference", reference.size(), size());
  check_finite("reference", reference);
  for (int c = 0; c < window_; ++c) history_.col(c) = reference;
  head_ = 0;
  integral_.setZero();
  torque_.setZero();
  reference_rate_.setZero();
}

void JointPidBank::step(const VectorRef& reference, const VectorRef& positions, const VectorRef& velocities) {
  const Index n = size();
  if (reference.size() != n) check_size("reference", reference.size(), n);
  if (positions.size() != n) check_size("positions", positions.size(), n);
  if (velocities.size() != n) check_size("velocities", velocities.size(), n);
  const double span = window_ * dt_;
  for (Index i = 0; i < n; ++i) {
    const JointPidGains& g = gains_[static_cast<std::size_t>(i)];
    const double r = reference[i];
    const double rate = (r - history_(i, head_)) / span;
    history_(i, head_) = r;
    reference_rate_[i] = rate;
    const double e = r - positions[i];
    const double u = g.kp * e + g.ki * integral_[i] + g.kd * (rate - velocities[i]);
    torque_[i] = std::clamp(u, -g.torque_limit, g.torque_limit);
    const bool winding_up = std::abs(u) > g.torque_limit && (u > 0) == (e > 0);
    if (g.ki > 0 && !winding_up) {
      const double bound = g.torque_limit / g.ki;
      integral_[i] = std::clamp(integral_[i] + e * dt_, -bound, bound);
    }
  }
  head_ = (head_ + 1) % window_;
}

}  // namespace myoctl::sim
