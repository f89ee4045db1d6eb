// A control loop in C++ alone, against an installed myoctl.
//
// Loads a bundled muscle arm, finds out which way each muscle pulls the hand
// (one short probe per muscle), then holds the hand on a sequence of targets
// with a feedback law in muscle space: each muscle is activated in proportion
// to how much its pull direction points at the remaining error, plus a
// little co-contraction for stiffness. Prints the error at each target and
// exits non-zero if the hand does not get within the tolerance.
//
// usage: myoctl_controller [model]   (default arm2_muscle4)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <myoctl/core/timer.h>
#include <myoctl/core/version.h>
#include <myoctl/sim/plant.h>

int main(int argc, char** argv) try {
  using myoctl::Index;
  using myoctl::Vector;
  const std::string model = argc > 1 ? argv[1] : "arm2_muscle4";
  myoctl::sim::Plant plant(model);
  const auto n = plant.n_commands();
  std::printf("myoctl %s, model %s: %ld commands, control period %.3f s\n", myoctl::version().c_str(),
              model.c_str(), static_cast<long>(n), plant.control_dt());

  auto hand = [](const myoctl::sim::Observation& o) { return Vector(o.marker_positions.row(0).transpose()); };
  const Vector rest = Vector::Zero(n);
  Vector home = hand(plant.step(rest));
  for (int k = 0; k < 50; ++k) home = hand(plant.step(rest));

  // Probe: the hand's displacement under half activation of each muscle alone.
  myoctl::Matrix pull(3, n);
  for (Index i = 0; i < n; ++i) {
    plant.reset();
    Vector u = rest;
    u[i] = 0.5 * plant.command_max()[i];
    Vector p = home;
    for (int k = 0; k < 50; ++k) p = hand(plant.step(u));
    pull.col(i) = (p - home).normalized();
  }

  // Feedback: targets on a circle of 8 cm (in x, y) around the relaxed hand.
  plant.reset();
  const double gain = 2.0, integral_gain = 3.0, cocontraction = 0.1, tolerance = 0.02;
  double worst = 0.0;
  myoctl::Timer timer;
  int steps = 0;
  Vector integral = Vector::Zero(3);
  for (int t = 0; t < 4; ++t) {
    const double a = t * M_PI / 2;
    Vector target = home;
    target[0] += 0.08 * std::cos(a);
    target[1] += 0.08 * std::sin(a);
    Vector p = hand(plant.observe());
    for (int k = 0; k < 250; ++k, ++steps) {
      Vector err = target - p;
      err[2] = 0.0;  // the hand moves on a sphere: steer x and y only
      integral += err * plant.control_dt();
      Vector u(n);
      for (Index i = 0; i < n; ++i) {
        const double drive = gain * pull.col(i).dot(err) + integral_gain * pull.col(i).dot(integral);
        u[i] = std::clamp(cocontraction + drive, plant.command_min()[i], plant.command_max()[i]);
      }
      p = hand(plant.step(u));
    }
    const double e = (target - p).head(2).norm();
    worst = std::max(worst, e);
    std::printf("target %d: error %.4f m\n", t, e);
  }
  std::printf("%d control steps in %.3f s wall (%.0fx real time); worst error %.4f m\n", steps, timer.seconds(),
              steps * plant.control_dt() / timer.seconds(), worst);
  if (!(worst < tolerance)) {
    std::fprintf(stderr, "hand did not reach the targets within %.3f m\n", tolerance);
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "myoctl_controller: %s\n", e.what());
  return 2;
}
