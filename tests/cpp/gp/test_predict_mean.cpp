// Mean-only prediction (predict_mean_into) of every GP model: the same mean
// as the full prediction, the same argument checks, and for an online model
// the same answer through the OnlineRegressor interface.
#include <gtest/gtest.h>

#include <stdexcept>

#include "gp_test_util.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/local_gp_set.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/ssgpr.h"

namespace myoctl::gp {
namespace {

constexpr Index kD = 3, kM = 2;

SEKernel kernel() { return SEKernel(Vector::Constant(kD, 0.7), 1.3, 1e-2); }

// |a - b| relative to the size of the means: rounding only (the mean-only
// path may sum in another order, e.g. αᵀk instead of βᵀ(L⁻¹k)).
void expect_same_mean(const Vector& a, const Vector& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + b.cwiseAbs().maxCoeff())) << what;
}

// Streams 400 samples of a smooth function (the last 200 replace old points
// once a model is full), then compares both predictions at 100 new inputs,
// through the const API (a workspace of its own) and the OnlineRegressor one.
template <typename Model>
void check_online_model(Model& model, const std::string& what) {
  Rng rng(5);
  const Matrix X = test::uniform_matrix(400, kD, -2, 2, rng);
  const Matrix Y = test::smooth_targets(X, kM, 0.05, rng);
  const Matrix Q = test::uniform_matrix(100, kD, -2.5, 2.5, rng);
  Vector full(kM), mean_only(kM), via_interface(kM);
  auto ws = model.make_workspace();
  // Before any sample: the prior mean, zero.
  std::as_const(model).predict_mean_into(Q.row(0).transpose(), mean_only, ws);
  EXPECT_EQ(mean_only, Vector::Zero(kM)) << what;
  for (Index i = 0; i < X.rows(); ++i) model.update(X.row(i).transpose(), Y.row(i).transpose());
  for (Index i = 0; i < Q.rows(); ++i) {
    const Vector q = Q.row(i).transpose();
    std::as_const(model).predict_into(q, full, ws);
    std::as_const(model).predict_mean_into(q, mean_only, ws);
    expect_same_mean(mean_only, full, what);
    OnlineRegressor& online = model;
    online.predict_mean_into(q, via_interface);
    EXPECT_EQ(via_interface, mean_only) << what;
    expect_same_mean(online.predict_mean(q), full, what);
  }
  // The checks of predict_into.
  Vector wrong(kM + 1);
  EXPECT_THROW(std::as_const(model).predict_mean_into(Q.row(0).transpose(), wrong, ws), std::invalid_argument);
  EXPECT_THROW(std::as_const(model).predict_mean_into(Vector::Zero(kD + 1), mean_only, ws), std::invalid_argument);
  Vector nan = Vector::Zero(kD);
  nan[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(std::as_const(model).predict_mean_into(nan, mean_only, ws), std::invalid_argument);
}

TEST(PredictMean, IncrementalGPInEveryModeAndDropPolicyEqualsTheFullPredictionsMean) {
  for (const auto& [mode, drop] : test::kModeDropConfigs) {
    IncrementalGPConfig c;
    c.max_points = 200;
    c.n_outputs = kM;
    c.mode = mode;
    c.drop = drop;
    IncrementalGP model(kernel(), c);
    check_online_model(model, to_string(mode) + "/" + to_string(drop));
  }
}

TEST(PredictMean, LocalGPSetEqualsTheFullPredictionsMean) {
  LocalGPSetConfig c;
  c.max_models = 8;
  c.min_closeness = 0.4;
  c.n_pred = 3;
  c.model.max_points = 60;
  c.model.n_outputs = kM;
  LocalGPSet model(kernel(), c);
  check_online_model(model, "local_gp_set");
  EXPECT_GT(model.n_models(), 1);
}

TEST(PredictMean, SSGPREqualsTheFullPredictionsMean) {
  SSGPRConfig c;
  c.n_features = 60;
  c.n_outputs = kM;
  SSGPR model(kernel(), c);
  check_online_model(model, "ssgpr");
}

TEST(PredictMean, GaussianProcessEqualsTheFullPredictionsMeanOneByOneAndInBatches) {
  Rng rng(6);
  const Matrix X = test::uniform_matrix(150, kD, -2, 2, rng);
  const Matrix Y = test::smooth_targets(X, kM, 0.05, rng);
  const Matrix Q = test::uniform_matrix(40, kD, -2.5, 2.5, rng);
  GaussianProcess g(kernel());
  EXPECT_THROW(g.predict_mean(Q.row(0).transpose()), std::logic_error);
  EXPECT_THROW(g.predict_mean_batch(Q), std::logic_error);
  g.fit(X, Y);
  const auto [means, variances] = g.predict_batch(Q);
  const Matrix batch = g.predict_mean_batch(Q);
  for (Index i = 0; i < Q.rows(); ++i) {
    const Vector q = Q.row(i).transpose();
    const Vector full = g.predict(q).mean;
    expect_same_mean(g.predict_mean(q), full, "predict_mean");
    expect_same_mean(batch.row(i).transpose(), means.row(i).transpose(), "predict_mean_batch");
  }
  EXPECT_THROW(g.predict_mean(Vector::Zero(kD - 1)), std::invalid_argument);
  EXPECT_THROW(g.predict_mean_batch(Matrix::Zero(2, kD + 1)), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::gp
