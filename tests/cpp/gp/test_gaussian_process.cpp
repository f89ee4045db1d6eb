#include <gtest/gtest.h>

#include <Eigen/LU>

#include "gp_test_util.h"
#include "myoctl/core/errors.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/linear_kernel.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {
namespace {

using test::central_difference;

struct Data {
  Matrix X, Y;
};

Data make_data(Index N, Index D, Index M, std::uint64_t seed) {
  Rng rng(seed);
  Data d;
  d.X = test::uniform_matrix(N, D, -1, 1, rng);
  d.Y = test::smooth_targets(d.X, M, 0.05, rng);
  return d;
}

SEKernel kernel3() {
  Vector l(3);
  l << 0.6, 0.9, 1.5;
  return SEKernel(l, 1.3, 0.01);
}

TEST(GaussianProcess, PredictionsEqualTheDenseFormulaWithAnLUSolve) {
  const Data d = make_data(40, 3, 2, 1);
  const SEKernel k = kernel3();
  GaussianProcess gp(k);
  gp.fit(d.X, d.Y);
  Matrix Ky = k.gram(d.X);
  Ky.diagonal().array() += 0.01;
  const Eigen::PartialPivLU<Matrix> lu(Ky);
  Rng rng(9);
  const Matrix Xq = test::uniform_matrix(10, 3, -1.2, 1.2, rng);
  const auto [means, vars] = gp.predict_batch(Xq);
  for (Index i = 0; i < Xq.rows(); ++i) {
    const Vector x = Xq.row(i).transpose();
    Vector ks(40);
    k.cross(x, d.X, ks);
    const Vector mean_ref = d.Y.transpose() * lu.solve(ks);
    const double var_ref = k.self(x) - ks.dot(lu.solve(ks));
    const Prediction p = gp.predict(x);
    EXPECT_LT((p.mean - mean_ref).norm(), 1e-10);
    EXPECT_NEAR(p.variance, var_ref, 1e-10);
    EXPECT_LT((means.row(i).transpose() - p.mean).norm(), 1e-12);
    EXPECT_NEAR(vars[i], p.variance, 1e-12);
  }
}

TEST(GaussianProcess, LeaveOneOutMeansEqualRefitsWithoutEachPoint) {
  const Data d = make_data(25, 3, 2, 4);
  const SEKernel k = kernel3();
  GaussianProcess gp(k);
  gp.fit(d.X, d.Y);
  Rng rng(5);
  Matrix T(25, 3);
  T << d.Y, test::uniform_matrix(25, 1, -2, 2, rng);  // the fitted targets and another column
  const Matrix loo = gp.leave_one_out_means(T);
  for (Index i = 0; i < 25; ++i) {
    Matrix X_others(24, 3), T_others(24, 3);
    for (Index j = 0, r = 0; j < 25; ++j) {
      if (j == i) continue;
      X_others.row(r) = d.X.row(j);
      T_others.row(r++) = T.row(j);
    }
    GaussianProcess refit(k);
    refit.fit(X_others, T_others);
    EXPECT_LT((loo.row(i).transpose() - refit.predict(d.X.row(i).transpose()).mean).norm(), 1e-9) << "point " << i;
  }
  EXPECT_THROW((void)gp.leave_one_out_means(Matrix::Zero(24, 1)), std::invalid_argument);
  EXPECT_THROW((void)GaussianProcess(k).leave_one_out_means(T), StateError);
  GaussianProcess one(k);
  one.fit(d.X.topRows(1), d.Y.topRows(1));
  EXPECT_THROW((void)one.leave_one_out_means(d.Y.topRows(1)), StateError);
}

TEST(GaussianProcess, LeaveOneOutVariancesEqualRefitsWithoutEachPointPlusTheNoise) {
  const Data d = make_data(20, 3, 1, 6);
  const SEKernel k = kernel3();
  GaussianProcess gp(k);
  gp.fit(d.X, d.Y);
  const Vector var = gp.leave_one_out_variances();
  ASSERT_EQ(var.size(), 20);
  for (Index i = 0; i < 20; ++i) {
    Matrix X_others(19, 3), Y_others(19, 1);
    for (Index j = 0, r = 0; j < 20; ++j) {
      if (j == i) continue;
      X_others.row(r) = d.X.row(j);
      Y_others.row(r++) = d.Y.row(j);
    }
    GaussianProcess refit(k);
    refit.fit(X_others, Y_others);
    // predict() gives the latent variance; an observation adds the noise.
    EXPECT_NEAR(var(i), refit.predict(d.X.row(i).transpose()).variance + k.noise_var(), 1e-9) << "point " << i;
  }
  EXPECT_THROW((void)GaussianProcess(k).leave_one_out_variances(), StateError);
  GaussianProcess one(k);
  one.fit(d.X.topRows(1), d.Y.topRows(1));
  EXPECT_THROW((void)one.leave_one_out_variances(), StateError);
}

TEST(GaussianProcess, PredictWithGradMatchesCentralDifferences) {
  const Data d = make_data(30, 3, 2, 2);
  const SEKernel k = kernel3();
  GaussianProcess gp(k);
  gp.fit(d.X, d.Y);
  Rng rng(3);
  // Generic points, a training input, a point between two close training
  // inputs, and a point far from the data (variance near the prior).
  const Vector mid = 0.5 * (d.X.row(3) + d.X.row(4)).transpose();
  const std::vector<Vector> points{rng.uniform_vector(3, -1, 1), rng.uniform_vector(3, -1, 1),
                                   d.X.row(7).transpose(), mid, Vector::Constant(3, 2.5)};
  for (const Vector& x : points) {
    const PredictionWithGrad p = gp.predict_with_grad(x);
    const Matrix Jm = central_difference([&](const Vector& xx) { return gp.predict(xx).mean; }, x, 1e-6);
    const Matrix Jv =
        central_difference([&](const Vector& xx) { return Vector::Constant(1, gp.predict(xx).variance); }, x, 1e-6);
    EXPECT_LT((p.J_mean_x - Jm).cwiseAbs().maxCoeff(), 1e-7) << "x = " << x.transpose();
    EXPECT_LT((p.J_var_x - Jv.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-7) << "x = " << x.transpose();
    EXPECT_LT((p.mean - gp.predict(x).mean).norm(), 1e-14);
  }
}

TEST(GaussianProcess, LinearKernelPredictWithGradMatchesCentralDifferences) {
  const Data d = make_data(25, 4, 1, 4);
  GaussianProcess gp(LinearKernel(0.8, 0.05));
  gp.fit(d.X, d.Y);
  const Vector x = Vector::LinSpaced(4, -0.5, 0.7);
  const PredictionWithGrad p = gp.predict_with_grad(x);
  const Matrix Jv =
      central_difference([&](const Vector& xx) { return Vector::Constant(1, gp.predict(xx).variance); }, x, 1e-6);
  EXPECT_LT((p.J_var_x - Jv.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(GaussianProcess, LogMarginalLikelihoodAndGradientMatchDenseFormulaAndFiniteDifferences) {
  const Data d = make_data(35, 3, 2, 5);
  const SEKernel k = kernel3();
  GaussianProcess gp(k);
  gp.fit(d.X, d.Y);
  Matrix Ky = k.gram(d.X);
  Ky.diagonal().array() += 0.01;
  const Eigen::PartialPivLU<Matrix> lu(Ky);
  const double logdet = lu.matrixLU().diagonal().array().abs().log().sum();
  const double ref = -0.5 * (d.Y.transpose() * lu.solve(d.Y)).trace() - 2 * 0.5 * logdet -
                     0.5 * 35 * 2 * std::log(2 * M_PI);
  EXPECT_NEAR(gp.log_marginal_likelihood(), ref, 1e-9 * std::abs(ref));
  const Vector g = gp.log_marginal_likelihood_grad();
  const Matrix gfd = central_difference(
      [&](const Vector& t) {
        GaussianProcess g2(*k.with_log_params(t));
        g2.fit(d.X, d.Y);
        return Vector::Constant(1, g2.log_marginal_likelihood());
      },
      k.log_params(), 1e-5);
  EXPECT_LT((g - gfd.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, g.cwiseAbs().maxCoeff()));
}

TEST(GaussianProcess, VarianceIsClampedAtTheFloorOnNearDuplicateInputs) {
  Rng rng(6);
  Matrix X(40, 2);
  for (Index i = 0; i < 40; ++i) X.row(i) = (Vector::Constant(2, 0.3) + 1e-9 * rng.normal_vector(2)).transpose();
  const Matrix Y = test::smooth_targets(X, 1, 0.0, rng);
  GaussianProcess gp(SEKernel(Vector::Ones(2), 1.0, 1e-12), 1e-10);
  gp.fit(X, Y);
  for (Index i = 0; i < 40; ++i) {
    const double v = gp.predict(X.row(i).transpose()).variance;
    EXPECT_GE(v, 1e-10);
    EXPECT_TRUE(std::isfinite(v));
  }
  const auto [m, v] = gp.predict_batch(X);
  EXPECT_GE(v.minCoeff(), 1e-10);
}

TEST(GaussianProcess, SaveLoadRoundTripGivesIdenticalPredictions) {
  const Data d = make_data(20, 3, 2, 7);
  GaussianProcess gp(kernel3());
  gp.fit(d.X, d.Y);
  const std::string path = test::temp_file("exact_gp.bin");
  gp.save(path);
  const GaussianProcess loaded = GaussianProcess::load(path);
  const Vector x = Vector::Constant(3, 0.1);
  EXPECT_EQ(loaded.predict(x).mean, gp.predict(x).mean);
  EXPECT_EQ(loaded.predict(x).variance, gp.predict(x).variance);
  std::filesystem::remove(path);
}

TEST(GaussianProcess, BadInputIsRejectedByName) {
  const Data d = make_data(10, 3, 1, 8);
  GaussianProcess gp(kernel3());
  EXPECT_THROW(gp.predict(Vector::Zero(3)), std::logic_error);
  try {
    gp.fit(d.X.leftCols(2), d.Y);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("X: wrong shape"), std::string::npos) << e.what();
  }
  Matrix Ybad = d.Y;
  Ybad(3, 0) = NAN;
  EXPECT_THROW(gp.fit(d.X, Ybad), std::invalid_argument);
  EXPECT_THROW(gp.fit(d.X, d.Y.topRows(9)), std::invalid_argument);
  gp.fit(d.X, d.Y);
  EXPECT_THROW(gp.predict(Vector::Zero(2)), std::invalid_argument);
  EXPECT_THROW(gp.predict(Vector::Constant(3, INFINITY)), std::invalid_argument);
  EXPECT_THROW(GaussianProcess(kernel3(), -1.0), std::invalid_argument);
  // Duplicate inputs without noise: not positive definite.
  Matrix Xd(2, 3);
  Xd.setZero();
  GaussianProcess exact(SEKernel(Vector::Ones(3), 1.0, 0.0));
  EXPECT_THROW(exact.fit(Xd, Matrix::Zero(2, 1)), std::runtime_error);
}

}  // namespace
}  // namespace myoctl::gp
