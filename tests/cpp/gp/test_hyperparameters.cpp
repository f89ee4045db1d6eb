#include <gtest/gtest.h>

#include "gp_test_util.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/hyperparameters.h"
#include "myoctl/gp/linear_kernel.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {
namespace {

// A sample path of a GP with known hyperparameters (drawn with a Cholesky
// factor), so the fit has a known target.
struct Sample {
  Matrix X, Y;
};

Sample gp_sample(const SEKernel& truth, Index N, Index M, std::uint64_t seed) {
  Rng rng(seed);
  Sample s;
  s.X = test::uniform_matrix(N, truth.n_inputs(), -2, 2, rng);
  Matrix K = truth.gram(s.X);
  K.diagonal().array() += truth.noise_var();
  const Matrix L = K.llt().matrixL();
  Matrix Z(N, M);
  for (Index j = 0; j < M; ++j) Z.col(j) = rng.normal_vector(N);
  s.Y = L * Z;
  return s;
}

SEKernel truth() {
  Vector l(2);
  l << 0.5, 2.0;
  return SEKernel(l, 1.5, 0.01);
}

TEST(Hyperparameters, LogMarginalLikelihoodGradientMatchesFiniteDifferencesForBothKernels) {
  const Sample s = gp_sample(truth(), 30, 2, 1);
  Vector l(2);
  l << 0.8, 1.1;
  const SEKernel se(l, 0.9, 0.05);
  const LinearKernel lin(0.7, 0.3);
  for (const Kernel* k : std::vector<const Kernel*>{&se, &lin}) {
    Vector g;
    log_marginal_likelihood(*k, s.X, s.Y, &g);
    const Matrix gfd = test::central_difference(
        [&](const Vector& t) { return Vector::Constant(1, log_marginal_likelihood(*k->with_log_params(t), s.X, s.Y)); },
        k->log_params(), 1e-5);
    EXPECT_LT((g - gfd.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, g.cwiseAbs().maxCoeff()))
        << k->type();
    GaussianProcess gp(*k);
    gp.fit(s.X, s.Y);
    EXPECT_NEAR(gp.log_marginal_likelihood(), log_marginal_likelihood(*k, s.X, s.Y), 1e-9);
  }
}

TEST(Hyperparameters, FitReachesAStationaryMaximumNearTheTruthAndIsDeterministic) {
  const Sample s = gp_sample(truth(), 120, 2, 2);
  const SEKernel start(Vector::Ones(2), 1.0, 0.1);
  HyperparameterFitConfig fs;
  fs.restarts = 2;
  fs.seed = 7;
  const HyperparameterFit fit = fit_hyperparameters(s.X, s.Y, start, fs);
  EXPECT_GT(fit.log_marginal_likelihood, log_marginal_likelihood(start, s.X, s.Y) + 10.0);
  EXPECT_NEAR(fit.log_marginal_likelihood, log_marginal_likelihood(*fit.kernel, s.X, s.Y), 1e-9);
  Vector g;
  log_marginal_likelihood(*fit.kernel, s.X, s.Y, &g);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-3);  // interior optimum
  const auto* se = dynamic_cast<const SEKernel*>(fit.kernel.get());
  ASSERT_NE(se, nullptr);
  EXPECT_NEAR(std::log(se->lengthscales()[0]), std::log(0.5), 0.3);
  EXPECT_NEAR(std::log(se->lengthscales()[1]), std::log(2.0), 0.5);
  EXPECT_NEAR(std::log(se->noise_var()), std::log(0.01), 0.5);
  EXPECT_EQ(fit.start_values.size(), 3u);
  const HyperparameterFit again = fit_hyperparameters(s.X, s.Y, start, fs);
  EXPECT_EQ(again.kernel->log_params(), fit.kernel->log_params());
  EXPECT_EQ(again.log_marginal_likelihood, fit.log_marginal_likelihood);
}

TEST(Hyperparameters, FitStaysInsideTheBounds) {
  const Sample s = gp_sample(truth(), 60, 1, 3);
  HyperparameterFitConfig fs;
  fs.restarts = 1;
  Vector lo(4), hi(4);
  lo << 1e-2, 1.0, 1.0, 0.05;  // [σ_f², l_0, l_1, σ_n²]: l_0 = 0.5 and σ_n² = 0.01 are excluded
  hi << 10, 10, 10, 1.0;
  fs.lower = lo;
  fs.upper = hi;
  const HyperparameterFit fit = fit_hyperparameters(s.X, s.Y, SEKernel(Vector::Constant(2, 3.0), 1.0, 0.2), fs);
  const Vector t = fit.kernel->log_params();
  for (Index p = 0; p < 4; ++p) {
    EXPECT_GE(t[p], std::log(lo[p]) - 1e-12);
    EXPECT_LE(t[p], std::log(hi[p]) + 1e-12);
  }
  EXPECT_NEAR(t[1], std::log(1.0), 1e-6);   // pressed against its lower bound
  EXPECT_NEAR(t[3], std::log(0.05), 1e-6);
  fs.lower = Vector::Constant(3, 1e-3);
  EXPECT_THROW(fit_hyperparameters(s.X, s.Y, truth(), fs), std::invalid_argument);
  fs.lower = Vector::Constant(1, 2.0);
  fs.upper = Vector::Constant(1, 1.0);
  EXPECT_THROW(fit_hyperparameters(s.X, s.Y, truth(), fs), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::gp
