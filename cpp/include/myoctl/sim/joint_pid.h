// PID joint servos: the joint controller of a position-controlled robot.
//
// A robot arm that is commanded joint angles (a HOAP-3, most industrial
// arms) runs a PID per joint at its servo rate, much faster than the
// commands arrive. myoctl computes that PID in C++ at every physics step and
// applies its torque through a MuJoCo <motor> on the joint (MuJoCo's own
// <position> actuator is a P term only, and MuJoCo 2.2 has no integral
// actuator):
//
//   e   = r - q,                      r the commanded angle after the dead time
//   de  = r_dot - q_dot,              r_dot over the last control period (below)
//   I  += e dt                        only while it does not deepen a saturation
//   tau = clamp(kp e + ki I + kd de, -tau_max, tau_max)
//
// The derivative acts on the error, so a reference moving at constant speed is
// tracked without the lag of a derivative on the measured velocity alone. The
// commanded angle is a staircase (one value per control period), so its rate
// is taken over one control period: r_dot = (r_k - r_{k-N}) / (N dt) with N the
// physics steps per control period; a ramp of commands gives its exact slope
// at every physics step, a held command a rate of 0 after N steps, a jump a
// pulse of N steps (whose torque the limit bounds). The integral is clamped so
// that |ki I| <= tau_max (anti-windup), and it is not integrated further while
// the output is saturated in the direction of the error (conditional
// integration).
//
// Gains come from the model: text "pid:defaults" and, per actuator,
// "pid:<actuator name>", keys kp_Nm_per_rad, ki_Nm_per_rad_s, kd_Nms_per_rad;
// the torque limit is the motor's forcerange. Units: rad, s, N m.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "myoctl/core/types.h"

namespace myoctl::sim {

// One joint's gains.
struct JointPidGains {
  double kp = 20.0;          // (kp_Nm_per_rad) proportional gain, N m / rad, > 0
  double ki = 0.0;           // (ki_Nm_per_rad_s) integral gain, N m / (rad s), >= 0
  double kd = 0.5;           // (kd_Nms_per_rad) derivative gain, N m s / rad, >= 0
  double torque_limit = 1.0; // from the motor's forcerange, N m, > 0
};

// The text keys understood in "pid:..." fields, each with its unit.
const std::vector<std::string>& joint_pid_keys();

// `base` with the keys of `keys` applied; an unknown key or a value out of its
// range raises std::invalid_argument naming `field` and listing the known keys.
JointPidGains joint_pid_gains_from_keys(const std::map<std::string, double>& keys, const JointPidGains& base,
                                        const std::string& field);

// Checks every range above; throws std::invalid_argument naming `field`.
void validate_joint_pid_gains(const JointPidGains& g, const std::string& field);

// The state and the torques of a set of joint PIDs, stepped with the physics.
// All buffers are allocated at construction; reset() and step() never
// allocate. Not thread-safe: one Plant owns one bank.
class JointPidBank {
 public:
  // `gains` one per joint; `physics_dt` > 0 s; `steps_per_control` >= 1, the
  // physics steps over which the commanded angle's rate is taken.
  JointPidBank(std::vector<JointPidGains> gains, double physics_dt, int steps_per_control);

  Index size() const { return static_cast<Index>(gains_.size()); }
  const JointPidGains& gains(Index i) const { return gains_.at(static_cast<std::size_t>(i)); }

  // At rest on `reference` (dim size(), rad): integrals 0, the reference's
  // history filled with it (its rate 0).
  void reset(const VectorRef& reference);

  // One physics step: `reference` (rad) the commanded angles now, `positions`
  // (rad) and `velocities` (rad/s) the joints' at the start of the step.
  // Computes the torques and advances the integrals by physics_dt. Never
  // allocates.
  void step(const VectorRef& reference, const VectorRef& positions, const VectorRef& velocities);

  // After step(): torque of each joint, N m, within +-torque_limit.
  const Vector& torques() const { return torque_; }
  // The integrals of the error, rad s, |ki I| <= torque_limit.
  const Vector& integrals() const { return integral_; }
  // The commanded angles' rates used by the last step, rad/s.
  const Vector& reference_rates() const { return reference_rate_; }

 private:
  std::vector<JointPidGains> gains_;
  double dt_;
  int window_;                 // N, physics steps per control period
  Matrix history_;             // size() x N ring of past references
  int head_ = 0;               // the oldest column, r_{k-N}
  Vector integral_, torque_, reference_rate_;
};

}  // namespace myoctl::sim
