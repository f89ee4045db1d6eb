// Sensor noise and quantisation, configured per model.
//
// Each sensor channel of a Plant's Observation reads the true value, adds
// white Gaussian noise of standard deviation `*_std`, then rounds to a
// multiple of `*_step` (an encoder's or ADC's resolution; 0 = continuous):
//   reading = step * round((true + std * N(0, 1)) / step).
// A model sets them in MJCF numerics (absent = 0, i.e. exact):
//   noise:joint_position  quant:joint_position   rad (m for slide joints)
//   noise:joint_velocity  quant:joint_velocity   rad/s
//   noise:length          quant:length           m   (actuator lengths)
//   noise:pressure        quant:pressure         bar (PAM pressures)
//   noise:marker_position                        m, per axis
//   noise:marker_rotation                        rad, per axis of a small
//                                                random rotation applied to
//                                                the marker's orientation
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "myoctl/core/rng.h"
#include "myoctl/core/types.h"

namespace myoctl::sim {

struct SensorNoise {
  double joint_position_std = 0.0;   // rad (or m), >= 0
  double joint_position_step = 0.0;  // rad (or m), >= 0; e.g. 0.036 deg for a 10000-count encoder
  double joint_velocity_std = 0.0;   // rad/s, >= 0
  double joint_velocity_step = 0.0;  // rad/s, >= 0
  double length_std = 0.0;           // m, >= 0
  double length_step = 0.0;          // m, >= 0
  double pressure_std = 0.0;         // bar, >= 0
  double pressure_step = 0.0;        // bar, >= 0
  double marker_position_std = 0.0;  // m, >= 0
  double marker_rotation_std = 0.0;  // rad, >= 0

  // True when every channel is exact (no noise, no quantisation).
  bool exact() const;
};

// Throws std::invalid_argument naming `what`.field when a field is negative
// or not finite.
void validate(const SensorNoise& noise, const std::string& what);

// The model's numerics above; a negative or non-finite value raises
// std::invalid_argument naming the numeric.
SensorNoise sensor_noise_from_model(const mjModel& m);

// One reading: step * round((x + std * N(0,1)) / step); draws one normal
// only when std > 0.
double corrupt(double x, double std, double step, Rng& rng);

// x <- step * round((x + std * N(0,1)) / step), element-wise; draws one
// normal per element only when std > 0. Never allocates.
void corrupt(Eigen::Ref<Vector> x, double std, double step, Rng& rng);

// q (unit quaternion w, x, y, z) <- q * exp(rotation vector with each
// component std * N(0,1)), renormalised. Draws three normals when std > 0.
void corrupt_quaternion(double q[4], double std, Rng& rng);

}  // namespace myoctl::sim
