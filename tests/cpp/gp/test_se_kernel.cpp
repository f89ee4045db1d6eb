#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gp_test_util.h"
#include "myoctl/core/archive.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {
namespace {

using test::central_difference;

SEKernel make_kernel() {
  Vector l(3);
  l << 0.7, 1.3, 0.4;
  return SEKernel(l, 2.5, 0.01);
}

TEST(SEKernel, EvalIsTheArdSquaredExponentialAndCrossAndGramAgreeWithIt) {
  const SEKernel k = make_kernel();
  Rng rng(1);
  const Matrix X = test::uniform_matrix(7, 3, -1, 1, rng);
  const Vector x = X.row(2).transpose(), z = X.row(5).transpose();
  const Vector r = (x - z).cwiseQuotient(k.lengthscales());
  EXPECT_NEAR(k.eval(x, z), 2.5 * std::exp(-0.5 * r.squaredNorm()), 1e-15);
  EXPECT_EQ(k.self(x), 2.5);
  Vector c(7);
  k.cross(x, X, c);
  const Matrix K = k.gram(X);
  for (Index i = 0; i < 7; ++i) {
    EXPECT_NEAR(c[i], k.eval(x, X.row(i).transpose()), 1e-14);
    for (Index j = 0; j < 7; ++j) EXPECT_NEAR(K(i, j), k.eval(X.row(i).transpose(), X.row(j).transpose()), 1e-14);
  }
  EXPECT_EQ(K, K.transpose());
  EXPECT_LT((k.cross_matrix(X.topRows(3), X) - K.topRows(3)).norm(), 1e-14);
  EXPECT_NEAR(k.closeness(x, z), std::exp(-0.5 * r.squaredNorm()), 1e-15);
}

TEST(SEKernel, GradientWithRespectToTheQueryMatchesFiniteDifferences) {
  const SEKernel k = make_kernel();
  Rng rng(2);
  const Matrix X = test::uniform_matrix(6, 3, -1, 1, rng);
  // Generic points, a training input itself (gradient 0 there), and a point
  // far away where k is tiny.
  const Vector far = Vector::Constant(3, 3.0);
  for (const Vector& x : {Vector(rng.uniform_vector(3, -1, 1)), Vector(X.row(1).transpose()), far}) {
    Vector kx(6);
    k.cross(x, X, kx);
    Matrix J(6, 3);
    k.cross_grad_x(x, X, kx, J);
    const Matrix Jfd = central_difference([&](const Vector& xx) { Vector o(6); k.cross(xx, X, o); return o; }, x, 1e-6);
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-8) << "x = " << x.transpose();
  }
  Vector g(3);
  k.self_grad_x(far, g);
  EXPECT_EQ(g, Vector::Zero(3));
}

TEST(SEKernel, GradientsWithRespectToLogHyperparametersMatchFiniteDifferences) {
  const SEKernel k = make_kernel();
  Rng rng(3);
  const Matrix X = test::uniform_matrix(5, 3, -1, 1, rng);
  const Vector x = rng.uniform_vector(3, -1, 1);
  const Vector theta = k.log_params();
  ASSERT_EQ(theta.size(), 5);
  EXPECT_NEAR(theta[0], std::log(2.5), 1e-15);
  EXPECT_NEAR(theta[4], std::log(0.01), 1e-15);
  Matrix J(5, 5);
  k.cross_grad_log_params(x, X, J);
  const Matrix Jfd = central_difference(
      [&](const Vector& t) { Vector o(5); k.with_log_params(t)->cross(x, X, o); return o; }, theta, 1e-6);
  EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-8);

  // Training covariance K + σ_n² I: each derivative matrix and the contraction.
  const Matrix K = k.gram(X);
  const Matrix W = test::uniform_matrix(5, 5, -1, 1, rng);
  const Matrix Ws = W + W.transpose();
  Vector contract_ref(5);
  for (Index p = 0; p < 5; ++p) {
    const Matrix dK = k.gram_grad_log_param(X, K, p);
    const auto Ky = [&](const Vector& t) {
      auto kt = k.with_log_params(t);
      Matrix G = kt->gram(X);
      G.diagonal().array() += kt->noise_var();
      return Eigen::Map<const Vector>(G.data(), G.size()).eval();
    };
    const Matrix dfd = central_difference(Ky, theta, 1e-6).col(p);
    EXPECT_LT((Eigen::Map<const Vector>(dK.data(), dK.size()) - dfd).cwiseAbs().maxCoeff(), 1e-8) << "p = " << p;
    contract_ref[p] = Ws.cwiseProduct(dK).sum();
  }
  EXPECT_LT((k.gram_grad_contract(X, K, Ws) - contract_ref).norm(), 1e-12 * contract_ref.norm());
}

// Distances where exp(-r²/2) underflows gradually: the kernel gives 0 there,
// never a subnormal value (se_kernel.h), and the exact value above it.
TEST(SEKernel, ValuesBelowTheSmallestNormalAreZeroNeverSubnormal) {
  const SEKernel k(Vector::Ones(1), 0.5, 0.0);
  Matrix X(400, 1);
  for (Index i = 0; i < X.rows(); ++i) X(i, 0) = 36.0 + 0.01 * static_cast<double>(i);  // r²/2 from 648 to 880
  Vector out(X.rows());
  k.cross(Vector::Zero(1), X, out);
  const Matrix K = k.gram(X.topRows(50));
  Index zeros = 0;
  for (Index i = 0; i < X.rows(); ++i) {
    const double exact = 0.5 * std::exp(-0.5 * X(i, 0) * X(i, 0));
    EXPECT_NE(std::fpclassify(out[i]), FP_SUBNORMAL) << "r = " << X(i, 0);
    const double one = k.eval(Vector::Zero(1), X.row(i).transpose());  // std::exp, not Eigen's vectorised exp
    EXPECT_NEAR(out[i], one, 1e-13 * one);
    EXPECT_NE(std::fpclassify(one), FP_SUBNORMAL);
    if (exact >= std::numeric_limits<double>::min()) {
      EXPECT_NEAR(out[i], exact, 1e-12 * exact);
    } else {
      EXPECT_EQ(out[i], 0.0);
      ++zeros;
    }
  }
  EXPECT_GT(zeros, 100);
  EXPECT_LT(zeros, X.rows() - 100);
  for (Index i = 0; i < K.size(); ++i) EXPECT_NE(std::fpclassify(K.data()[i]), FP_SUBNORMAL);
}

TEST(SEKernel, BadHyperparametersAreRejectedByName) {
  Vector l(2);
  l << 1.0, -1.0;
  try {
    SEKernel(l, 1.0, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lengthscales[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SEKernel(Vector::Ones(2), 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(SEKernel(Vector::Ones(2), 1.0, -1e-3), std::invalid_argument);
  EXPECT_THROW(SEKernel(Vector::Ones(2), NAN, 0.1), std::invalid_argument);
  EXPECT_THROW(SEKernel(Vector(), 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(make_kernel().with_log_params(Vector::Zero(4)), std::invalid_argument);
}

TEST(SEKernel, SavedAndLoadedKernelIsIdentical) {
  const SEKernel k = make_kernel();
  const auto loaded = test::archive_round_trip(k, "se_kernel.bin");
  EXPECT_EQ(loaded->type(), "SEKernel");
  EXPECT_EQ(loaded->log_params(), k.log_params());
  const auto* se = dynamic_cast<const SEKernel*>(loaded.get());
  ASSERT_NE(se, nullptr);
  EXPECT_EQ(se->lengthscales(), k.lengthscales());
}

TEST(SEKernel, EveryEntryRejectsAWrongDimensionNamingTheArgumentAndBothSizes) {
  const SEKernel k = SEKernel(Vector::Constant(3, 0.7), 1.2, 0.01);
  const std::vector<std::string> bad = test::unchecked_kernel_entries(k, 3);
  EXPECT_TRUE(bad.empty()) << ::testing::PrintToString(bad);
}

}  // namespace
}  // namespace myoctl::gp
