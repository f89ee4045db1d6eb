// VarianceRegularizedController and the BoundedMinimizer under it: the
// gradient of E[e²] against finite differences, the bounds, capped and
// failing solves, errors that leave the controller unchanged, and the
// variance term keeping the action where the model has data.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "myoctl/control/variance_regularized_controller.h"
#include "myoctl/core/rng.h"
#include "myoctl/gp/bounded_minimizer.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::control {
namespace {

// A toy antagonistic pair: state q (1-D), action (p_a, p_b) in [0, 3] bar,
// next change Δq = 0.1 (p_a - p_b) + 0.05 sin(q). Training actions only in
// [0, 1.5]: the rest of the box is extrapolation, where the GP's variance
// is large.
double toy_dq(double q, double pa, double pb) { return 0.1 * (pa - pb) + 0.05 * std::sin(q); }

std::vector<gp::GaussianProcess> toy_gps(int n = 100) {
  Rng rng(11);
  Matrix X(n, 3), Y(n, 1);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = rng.uniform(-1.0, 1.0);
    X(i, 1) = rng.uniform(0.0, 1.5);
    X(i, 2) = rng.uniform(0.0, 1.5);
    Y(i, 0) = toy_dq(X(i, 0), X(i, 1), X(i, 2));
  }
  gp::GaussianProcess g(gp::SEKernel((Vector(3) << 0.8, 0.7, 0.7).finished(), 0.01, 1e-6));
  g.fit(X, Y);
  return {g};
}

VrcConfig toy_config(double c = 1.0) {
  VrcConfig cfg;
  cfg.variance_weight = c;
  return cfg;
}

std::unique_ptr<VarianceRegularizedController> toy_controller(double c = 1.0) {
  return std::make_unique<VarianceRegularizedController>(std::make_unique<GpForwardModel>(toy_gps()), toy_config(c));
}

TEST(VarianceRegularizedController, GradientMatchesCentralDifferences) {
  auto vrc = toy_controller(2.0);
  Rng rng(5);
  Vector s(1), t(1), u(2), g(2), gp_(2), gm(2);
  for (int trial = 0; trial < 20; ++trial) {
    s << rng.uniform(-1, 1);
    t << rng.uniform(-0.2, 0.2);
    u << rng.uniform(0, 3), rng.uniform(0, 3);
    vrc->objective(s, t, u, g);
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-6;
      Vector up = u, um = u;
      up[j] += h;
      um[j] -= h;
      const double fd = (vrc->objective(s, t, up, gp_) - vrc->objective(s, t, um, gm)) / (2 * h);
      EXPECT_NEAR(g[j], fd, 1e-6 * (1.0 + std::abs(fd))) << "trial " << trial << " j " << j;
    }
  }
}

TEST(VarianceRegularizedController, ReachesAReachableTargetWithinTheBounds) {
  auto vrc = toy_controller(1.0);
  Vector s(1), t(1);
  Rng rng(2);
  for (int k = 0; k < 30; ++k) {
    s << rng.uniform(-0.8, 0.8);
    t << rng.uniform(-0.08, 0.08);
    const VrcStep& r = vrc->step(s, t);
    ASSERT_EQ(r.action.size(), 2);
    EXPECT_TRUE((r.action.array() >= 0.0).all() && (r.action.array() <= 3.0).all()) << r.action.transpose();
    EXPECT_NEAR(r.mean[0], t[0], 5e-3) << "step " << k << " status " << r.status;
    EXPECT_FALSE(r.failed) << r.status;
  }
  EXPECT_EQ(vrc->n_steps(), 30);
}

TEST(VarianceRegularizedController, AnUnreachableTargetEndsOnTheBounds) {
  // Δq = +1 needs p_a - p_b = 10: MMA pushes p_a to 3 and p_b to 0 (with
  // c = 0, the mean alone; the mean model extrapolates smoothly) and never
  // leaves the box.
  auto vrc = toy_controller(0.0);
  Vector s(1), t(1);
  s << 0.0;
  t << 1.0;
  const VrcStep& r = vrc->step(s, t);
  EXPECT_GE(r.action.minCoeff(), 0.0);
  EXPECT_LE(r.action.maxCoeff(), 3.0);
  EXPECT_GT(r.action[0], r.action[1]);
}

TEST(VarianceRegularizedController, TheVarianceTermKeepsTheActionWhereTheModelHasData) {
  // A target just outside what the data reach: without the variance term
  // the controller extrapolates into the empty part of the box; with it the
  // predicted variance at the chosen action is smaller.
  auto plain = toy_controller(0.0);
  auto regularised = toy_controller(20.0);
  Vector s(1), t(1);
  s << 0.0;
  t << 0.25;
  const double var_plain = plain->step(s, t).variance[0];
  const VrcStep& r = regularised->step(s, t);
  EXPECT_LT(r.variance[0], 0.5 * var_plain) << "plain " << plain->last_action().transpose() << " regularised "
                                             << r.action.transpose();
}

struct ThrowingModel final : ForwardModel {
  Index n_inputs() const override { return 3; }
  Index n_outputs() const override { return 1; }
  void predict_with_grad(const VectorRef&, Eigen::Ref<Vector>, Eigen::Ref<Vector>, Eigen::Ref<Matrix>,
                         Eigen::Ref<Matrix>) override {
    throw std::runtime_error("the model broke");
  }
};

TEST(VarianceRegularizedController, AModelThatThrowsSurfacesWithNloptsStatusAndChangesNothing) {
  VarianceRegularizedController vrc(std::make_unique<ThrowingModel>(), toy_config());
  const Vector before = vrc.last_action();
  Vector s = Vector::Zero(1), t = Vector::Zero(1);
  try {
    vrc.step(s, t);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("FORCED_STOP"), std::string::npos) << what;
    EXPECT_NE(what.find("the model broke"), std::string::npos) << what;
  }
  EXPECT_EQ(vrc.last_action(), before);
  EXPECT_EQ(vrc.n_steps(), 0);
}

TEST(VarianceRegularizedController, NanInAMeasurementRaisesAndChangesNothing) {
  auto vrc = toy_controller();
  Vector s(1), t(1);
  s << 0.1;
  t << 0.02;
  vrc->step(s, t);
  const Vector before = vrc->last_action();
  s << std::nan("");
  try {
    vrc->step(s, t);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("state"), std::string::npos) << e.what();
  }
  s << 0.1;
  t << std::numeric_limits<double>::infinity();
  EXPECT_THROW(vrc->step(s, t), std::invalid_argument);
  EXPECT_THROW(vrc->step(Vector::Zero(2), Vector::Zero(1)), std::invalid_argument);
  EXPECT_EQ(vrc->last_action(), before);
  EXPECT_EQ(vrc->n_steps(), 1);
}

TEST(VarianceRegularizedController, BadSettingsAreRefusedByName) {
  const auto make = [](VrcConfig c) {
    return VarianceRegularizedController(std::make_unique<GpForwardModel>(toy_gps(20)), c);
  };
  const auto expect_named = [&](VrcConfig c, const std::string& name) {
    try {
      make(c);
      ADD_FAILURE() << name << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  VrcConfig c = toy_config();
  c.lower = Vector::Constant(2, 4.0);  // above upper
  expect_named(c, "lower");
  c = toy_config();
  c.n_actions = 3;
  expect_named(c, "n_actions");
  c = toy_config();
  c.error_weights = Vector::Constant(1, -1.0);
  expect_named(c, "error_weights");
  c = toy_config();
  c.variance_weight = -1.0;
  expect_named(c, "variance_weight");
  c = toy_config();
  c.solver.algorithm = "LD_NOPE";
  expect_named(c, "algorithm");
}

TEST(BoundedMinimizer, EveryStudiedAlgorithmFindsABoxedMinimumAndReportsCaps) {
  // f(x) = (x0 - 2)² + 3 (x1 + 1)², minimum (2, -1); box [0, 1] x [-2, 2]:
  // the constrained minimum is (1, -1).
  const gp::BoundedObjective f = [](const VectorRef& x, Eigen::Ref<Vector> g) {
    if (g.size() > 0) g << 2 * (x[0] - 2), 6 * (x[1] + 1);
    return (x[0] - 2) * (x[0] - 2) + 3 * (x[1] + 1) * (x[1] + 1);
  };
  const Vector lo = (Vector(2) << 0, -2).finished(), hi = (Vector(2) << 1, 2).finished();
  for (const char* name : {"LD_MMA", "LD_SLSQP", "LD_LBFGS", "LN_COBYLA", "LN_BOBYQA", "GN_DIRECT_L"}) {
    gp::MinimizerConfig c;
    c.algorithm = name;
    c.max_evaluations = 2000;
    c.xtol_rel = 1e-7;
    gp::BoundedMinimizer m(lo, hi, c);
    Vector x = (Vector(2) << 0.5, 1.5).finished();
    const gp::MinimizeResult r = m.minimize(f, x);
    EXPECT_NEAR(x[0], 1.0, 1e-3) << name << " " << r.status;
    EXPECT_NEAR(x[1], -1.0, 1e-3) << name << " " << r.status;
    EXPECT_TRUE(x[0] >= 0 && x[0] <= 1 && x[1] >= -2 && x[1] <= 2) << name;
    EXPECT_EQ(m.uses_gradient(), name[1] == 'D') << name;
  }
  gp::MinimizerConfig capped;
  capped.max_evaluations = 2;
  gp::BoundedMinimizer m(lo, hi, capped);
  Vector x = (Vector(2) << 0.5, 1.5).finished();
  const gp::MinimizeResult r = m.minimize(f, x);
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.status, "MAXEVAL_REACHED");
  EXPECT_EQ(r.n_evaluations, 2);
  gp::MinimizerConfig global;
  global.algorithm = "GN_DIRECT_L";
  EXPECT_THROW(gp::BoundedMinimizer((Vector(1) << 0).finished(),
                                    (Vector(1) << std::numeric_limits<double>::infinity()).finished(), global),
               std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::control
