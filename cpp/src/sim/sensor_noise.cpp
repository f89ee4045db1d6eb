#include "myoctl/sim/sensor_noise.h"

#include <cmath>
#include <string>
#include <utility>

#include "myoctl/core/errors.h"
#include "myoctl/sim/custom_fields.h"

namespace myoctl::sim {

bool SensorNoise::exact() const {
  return joint_position_std == 0 && joint_position_step == 0 && joint_velocity_std == 0 &&
         joint_velocity_step == 0 && length_std == 0 && length_step == 0 && pressure_std == 0 &&
         pressure_step == 0 && marker_position_std == 0 && marker_rotation_std == 0;
}

void validate(const SensorNoise& n, const std::string& what) {
  const std::pair<const char*, double> fields[] = {
      {"joint_position_std", n.joint_position_std}, {"joint_position_step", n.joint_position_step},
      {"joint_velocity_std", n.joint_velocity_std}, {"joint_velocity_step", n.joint_velocity_step},
      {"length_std", n.length_std},                 {"length_step", n.length_step},
      {"pressure_std", n.pressure_std},             {"pressure_step", n.pressure_step},
      {"marker_position_std", n.marker_position_std}, {"marker_rotation_std", n.marker_rotation_std}};
  for (const auto& [name, v] : fields) {
    if (!std::isfinite(v)) throw_argument_error(what + "." + name, "must be finite, got " + std::to_string(v));
    check_non_negative(what + "." + name, v);
  }
}

SensorNoise sensor_noise_from_model(const mjModel& m) {
  auto read = [&](const char* name) {
    const double v = custom_scalar(m, name, 0.0);
    check_non_negative(std::string("model numeric ") + name, v);
    return v;
  };
  SensorNoise s;
  s.joint_position_std = read("noise:joint_position");
  s.joint_position_step = read("quant:joint_position");
  s.joint_velocity_std = read("noise:joint_velocity");
  s.joint_velocity_step = read("quant:joint_velocity");
  s.length_std = read("noise:length");
  s.length_step = read("quant:length");
  s.pressure_std = read("noise:pressure");
  s.pressure_step = read("quant:pressure");
  s.marker_position_std = read("noise:marker_position");
  s.marker_rotation_std = read("noise:marker_rotation");
  return s;
}

double corrupt(double x, double std, double step, Rng& rng) {
  if (std > 0) x += std * rng.normal();
  if (step > 0) x = step * std::round(x / step);
  return x;
}

void corrupt(Eigen::Ref<Vector> x, double std, double step, Rng& rng) {
  for (Index i = 0; i < x.size(); ++i) x[i] = corrupt(x[i], std, step, rng);
}

void corrupt_quaternion(double q[4], double std, Rng& rng) {
  if (!(std > 0)) return;
  mjtNum rot[3] = {std * rng.normal(), std * rng.normal(), std * rng.normal()};
  const mjtNum angle = mju_normalize3(rot);
  mjtNum dq[4], out[4];
  mju_axisAngle2Quat(dq, rot, angle);
  mju_mulQuat(out, q, dq);
  mju_normalize4(out);
  for (int k = 0; k < 4; ++k) q[k] = out[k];
}

}  // namespace myoctl::sim
