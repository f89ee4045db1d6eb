#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "../support/count_allocations.h"
#include "myoctl/core/rng.h"
#include "myoctl/ds/gaussian_mixture.h"
#include "myoctl/ds/task_model.h"

namespace myoctl::ds {
namespace {

// Rows (x, x_d, x_dd) of a damped linear system x_dd = -a x - b x_d in 2-D,
// relative to its target: one Gaussian's conditional mean is exactly linear.
Matrix linear_system_rows(Index n, double a, double b, std::uint64_t seed) {
  Rng rng(seed);
  Matrix rows(n, 6);
  for (Index i = 0; i < n; ++i) {
    const Vector x = rng.uniform_vector(2, -0.3, 0.3), xd = rng.uniform_vector(2, -0.02, 0.02);
    rows.row(i) << x.transpose(), xd.transpose(), (-a * x - b * xd).transpose() + 1e-6 * rng.normal_vector(2).transpose();
  }
  return rows;
}

TEST(TaskModel, TheAccelerationModelOfALinearSystemIsThatSystem) {
  GaussianMixtureConfig c;
  c.n_components = 1;
  const GaussianMixture joint = fit_gaussian_mixture(linear_system_rows(400, 0.02, 0.3, 1), c);
  const TaskModel model(joint, TaskModelKind::kAcceleration, 2, 1.0);
  auto ws = model.workspace();
  Vector out(2);
  const Vector x{{0.1, -0.2}}, xd{{0.01, 0.005}};
  model.velocity(0.0, x, xd, ws, out);
  const Vector expected = xd + (-0.02 * x - 0.3 * xd);
  EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-5);
  const TaskModel slow(joint, TaskModelKind::kAcceleration, 2, 0.5);  // tau scales the step
  slow.velocity(0.0, x, xd, ws, out);
  EXPECT_LT((out - (xd + 0.5 * (-0.02 * x - 0.3 * xd))).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(TaskModel, TheVelocityModelReplaysTheDemonstratedProfile) {
  // Rows (t, x_d) of a bell-shaped velocity profile in 3-D over 500 steps.
  Matrix rows(2000, 4);
  Rng rng(2);
  auto profile = [](double t) {
    const double s = t / 500.0;
    return Vector{{30.0 * s * s * (1 - s) * (1 - s) / 500.0, 0.0, 0.1 * std::sin(2.0 * M_PI * s) / 500.0}};
  };
  for (Index i = 0; i < rows.rows(); ++i) {
    const double t = rng.uniform(0.0, 500.0);
    rows.row(i) << t, (profile(t) + 1e-6 * rng.normal_vector(3)).transpose();
  }
  GaussianMixtureConfig c;
  c.n_components = 8;
  const TaskModel model(fit_gaussian_mixture(rows, c), TaskModelKind::kVelocity, 3);
  auto ws = model.workspace();
  Vector out(3);
  double worst = 0.0;
  for (double t = 25.0; t <= 475.0; t += 25.0) {
    model.velocity(t, Vector::Zero(3), Vector::Zero(3), ws, out);
    worst = std::max(worst, (out - profile(t)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.1 * profile(250.0).norm());  // within 10 % of the peak speed
}

TEST(TaskModel, VelocityAllocatesNothing) {
  GaussianMixtureConfig c;
  c.n_components = 2;
  const TaskModel model(fit_gaussian_mixture(linear_system_rows(100, 0.02, 0.3, 3), c), TaskModelKind::kAcceleration, 2);
  auto ws = model.workspace();
  Vector out(2);
  const Vector x = Vector::Zero(2), xd = Vector::Zero(2);
  EXPECT_EQ(test::count_allocations([&] { model.velocity(0.0, x, xd, ws, out); }), 0);
}

TEST(TaskModel, RejectsAMixtureOfTheWrongLayout) {
  GaussianMixtureConfig c;
  const GaussianMixture joint = fit_gaussian_mixture(linear_system_rows(50, 0.02, 0.3, 4), c);  // 6 dims
  try {
    TaskModel(joint, TaskModelKind::kVelocity, 2);  // needs 3
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint: a velocity model of a 2-D task needs a mixture over 3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(TaskModel(joint, TaskModelKind::kAcceleration, 2, 0.0), std::invalid_argument);
  // A task size no mixture can have is rejected by name before any
  // arithmetic on it (3 * n_task overflowed: UBSan under make test-sanitize).
  for (const Index huge : {Index{7}, std::numeric_limits<Index>::max()}) {
    for (const TaskModelKind kind : {TaskModelKind::kVelocity, TaskModelKind::kAcceleration}) {
      try {
        TaskModel(joint, kind, huge);
        FAIL() << huge;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("n_task: must be at most the mixture's 6 dimensions"), std::string::npos)
            << e.what();
      }
    }
  }
  const TaskModel model(joint, TaskModelKind::kAcceleration, 2);
  auto ws = model.workspace();
  Vector out(2);
  EXPECT_THROW(model.velocity(0.0, Vector::Zero(3), Vector::Zero(2), ws, out), std::invalid_argument);
  EXPECT_THROW(model.velocity(0.0, Vector::Constant(2, NAN), Vector::Zero(2), ws, out), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::ds
