#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "../support/scratch_path.h"
#include "myoctl/core/archive.h"
#include "myoctl/core/rng.h"
#include "myoctl/ds/gaussian_mixture.h"

namespace myoctl::ds {
namespace {

// Three well separated, anisotropic clusters in 2-D with known parameters.
GaussianMixture truth() {
  Vector w(3);
  w << 0.5, 0.3, 0.2;
  Matrix mu(3, 2);
  mu << 0.0, 0.0, 6.0, 1.0, 2.0, 7.0;
  Matrix a(2, 2), b(2, 2), c(2, 2);
  a << 1.0, 0.6, 0.6, 0.8;
  b << 0.5, -0.2, -0.2, 0.4;
  c << 0.3, 0.0, 0.0, 1.5;
  return GaussianMixture(w, mu, {a, b, c});
}

// Reference: the density summed term by term with an explicit inverse and
// determinant.
double dense_log_density(const GaussianMixture& g, const Vector& x) {
  double p = 0.0;
  const double D = static_cast<double>(g.n_dims());
  for (Index k = 0; k < g.n_components(); ++k) {
    const Matrix& S = g.covariance(k);
    const Vector d = x - g.means().row(k).transpose();
    p += g.weights()[k] * std::exp(-0.5 * d.dot(S.inverse() * d)) / std::sqrt(std::pow(2.0 * M_PI, D) * S.determinant());
  }
  return std::log(p);
}

GaussianMixtureConfig config(Index K, std::uint64_t seed = 1) {
  GaussianMixtureConfig c;
  c.n_components = K;
  c.seed = seed;
  return c;
}

TEST(GaussianMixture, LogDensityEqualsTheDenseFormula) {
  const GaussianMixture g = truth();
  Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const Vector x = rng.uniform_vector(2, -3.0, 9.0);
    EXPECT_NEAR(g.log_density(x), dense_log_density(g, x), 1e-10) << x.transpose();
  }
  const Matrix X = g.sample(50, 4);
  const Matrix R = g.responsibilities(X);
  EXPECT_LT((R.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
}

TEST(GaussianMixture, EmIncreasesItsObjectiveAtEveryIteration) {
  const Matrix X = truth().sample(600, 5);
  for (Index K : {1, 2, 3, 5}) {
    const GaussianMixture fit = fit_gaussian_mixture(X, config(K));
    const std::vector<double>& h = fit.history();
    ASSERT_GE(h.size(), 2u) << K;
    for (std::size_t t = 1; t < h.size(); ++t) {
      // Rounding only: EM on the MAP objective never goes down.
      EXPECT_GE(h[t], h[t - 1] - 1e-10 * std::abs(h[t - 1])) << "K " << K << " iteration " << t;
    }
    // One component is fitted exactly by its first M-step; more improve on k-means.
    if (K > 1) {
      EXPECT_GT(h.back(), h.front()) << K;
    }
  }
}

TEST(GaussianMixture, RecoversTheParametersOfSeparatedClusters) {
  const GaussianMixture g = truth();
  const Matrix X = g.sample(3000, 6);
  const GaussianMixture fit = fit_gaussian_mixture(X, config(3));
  EXPECT_TRUE(fit.converged());
  for (Index k = 0; k < 3; ++k) {
    Index j = 0;  // the fitted component nearest true component k
    (fit.means().rowwise() - g.means().row(k)).rowwise().squaredNorm().minCoeff(&j);
    EXPECT_LT((fit.means().row(j) - g.means().row(k)).norm(), 0.1) << k;
    EXPECT_NEAR(fit.weights()[j], g.weights()[k], 0.03) << k;
    EXPECT_LT((fit.covariance(j) - g.covariance(k)).cwiseAbs().maxCoeff(), 0.15) << k;
  }
  // Its likelihood is at least the truth's, less sampling noise.
  EXPECT_GT(fit.log_likelihood(X), g.log_likelihood(X) - 1.0);
}

TEST(GaussianMixture, BicPicksTheTrueNumberOfComponents) {
  for (std::uint64_t seed : {7u, 8u, 9u}) {
    const Matrix X = truth().sample(800, seed);
    const BicSelection s = fit_gaussian_mixture_bic(X, 6, config(1, seed));
    EXPECT_EQ(s.n_components, 3) << seed;
    ASSERT_EQ(s.bic.size(), 6u);
    EXPECT_EQ(s.model->n_components(), 3);
    EXPECT_NEAR(s.model->bic(X), s.bic[2], 1e-6 * std::abs(s.bic[2]));
  }
}

TEST(GaussianMixture, TheSameSeedGivesTheSameFit) {
  const Matrix X = truth().sample(300, 10);
  const GaussianMixture a = fit_gaussian_mixture(X, config(3, 11)), b = fit_gaussian_mixture(X, config(3, 11));
  EXPECT_EQ(a.means(), b.means());
  EXPECT_EQ(a.weights(), b.weights());
  EXPECT_EQ(a.history(), b.history());
}

TEST(GaussianMixture, AllRowsEqualIsAClearError) {
  const Matrix X = Matrix::Constant(20, 3, 0.7);
  try {
    fit_gaussian_mixture(X, config(1));
    FAIL() << "identical rows were fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("X: all 20 rows are equal"), std::string::npos) << e.what();
  }
}

TEST(GaussianMixture, MoreComponentsThanDistinctRowsIsAClearError) {
  Matrix X(10, 2);
  for (Index n = 0; n < 10; ++n) X.row(n) << (n % 2), 1.0;  // two distinct rows
  try {
    fit_gaussian_mixture(X, config(3));
    FAIL() << "3 components on 2 distinct rows";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_components"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 distinct rows"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_gaussian_mixture_bic(X, 3, config(1)), std::invalid_argument);
}

TEST(GaussianMixture, FewerRowsThanDimensionsGiveARegularisedModel) {
  Rng rng(12);
  Matrix X(4, 6);
  for (Index n = 0; n < 4; ++n) X.row(n) = rng.normal_vector(6).transpose();
  X.col(5).setConstant(2.0);  // and one dimension without variance
  for (Index K : {1, 2, 4}) {
    const GaussianMixture g = fit_gaussian_mixture(X, config(K));
    for (Index k = 0; k < K; ++k) {
      ASSERT_TRUE(g.covariance(k).allFinite()) << K;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(g.covariance(k)).eigenvalues().minCoeff(), 0.0) << K;
    }
    EXPECT_TRUE(std::isfinite(g.log_likelihood(X))) << K;
  }
}

TEST(GaussianMixture, RejectsBadArgumentsByName) {
  const Matrix X = truth().sample(30, 13);
  Matrix bad = X;
  bad(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_gaussian_mixture(bad, config(2)), std::invalid_argument);
  bad(4, 1) = 1e200;  // its square overflows
  try {
    fit_gaussian_mixture(bad, config(2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("X: values too large"), std::string::npos) << e.what();
  }
  GaussianMixtureConfig c = config(2);
  c.covariance_floor = 0.0;
  EXPECT_THROW(fit_gaussian_mixture(X, c), std::invalid_argument);
  EXPECT_THROW(fit_gaussian_mixture(X.topRows(1), config(1)), std::invalid_argument);

  const GaussianMixture g = truth();
  EXPECT_THROW(g.log_density(Vector::Zero(3)), std::invalid_argument);
  EXPECT_THROW(g.sample(std::int64_t{1} << 40, 0), std::invalid_argument);  // not terabytes
  EXPECT_THROW(g.sample(-1, 0), std::invalid_argument);
  EXPECT_THROW(g.log_density(Vector::Constant(2, std::numeric_limits<double>::infinity())), std::invalid_argument);
  Matrix not_pd(2, 2);
  not_pd << 1.0, 2.0, 2.0, 1.0;
  try {
    GaussianMixture(Vector::Ones(1), Matrix::Zero(1, 2), {not_pd});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("covariances[0]: not positive definite"), std::string::npos) << e.what();
  }
  Matrix asym = Matrix::Identity(2, 2);
  asym(0, 1) = 0.1;
  EXPECT_THROW(GaussianMixture(Vector::Ones(1), Matrix::Zero(1, 2), {asym}), std::invalid_argument);
  EXPECT_THROW(GaussianMixture(Vector::Constant(2, 0.4), Matrix::Zero(2, 2), {asym, asym}), std::invalid_argument);
}

// Demonstration-like rows: four blobs visited in turn along a motion, row n's
// progress through it in [0, 1] (blob b holds progress in [b / 4, (b + 1) / 4)).
struct Motion {
  Matrix X;
  Vector progress;
};
Motion four_blobs_in_turn(Index per_blob, std::uint64_t seed) {
  Rng rng(seed);
  const double centres[4][2] = {{0.0, 0.0}, {5.0, 0.5}, {5.5, 5.0}, {0.5, 5.5}};
  Motion m{Matrix(4 * per_blob, 2), Vector(4 * per_blob)};
  for (Index b = 0; b < 4; ++b) {
    for (Index i = 0; i < per_blob; ++i) {
      const Index n = b * per_blob + i;
      m.X.row(n) << centres[b][0] + 0.5 * rng.normal(), centres[b][1] + 0.5 * rng.normal();
      m.progress[n] = (static_cast<double>(b) + (static_cast<double>(i) + 0.5) / static_cast<double>(per_blob)) / 4.0;
    }
  }
  return m;
}

TEST(GaussianMixture, TheTimeBasedStartKeepsTheMotionsOrder) {
  const Motion m = four_blobs_in_turn(150, 21);
  const GaussianMixture fit = fit_gaussian_mixture_by_progress(m.X, m.progress, config(4));
  // Component k starts as slice k of the motions and, the blobs being apart, stays on blob k.
  for (Index k = 0; k < 4; ++k) {
    const Vector slice_mean = m.X.middleRows(k * 150, 150).colwise().mean().transpose();
    EXPECT_LT((fit.means().row(k).transpose() - slice_mean).norm(), 0.05) << k;
    EXPECT_NEAR(fit.weights()[k], 0.25, 0.01) << k;
  }
  const std::vector<double>& h = fit.history();
  ASSERT_GE(h.size(), 2u);
  for (std::size_t t = 1; t < h.size(); ++t) EXPECT_GE(h[t], h[t - 1] - 1e-10 * std::abs(h[t - 1])) << t;
  // Deterministic: the k-means++ settings do not enter.
  GaussianMixtureConfig other = config(4, 99);
  other.n_init = 7;
  const GaussianMixture again = fit_gaussian_mixture_by_progress(m.X, m.progress, other);
  EXPECT_EQ(again.means(), fit.means());
  // BIC over the time-based fits finds the four blobs.
  const BicSelection s = fit_gaussian_mixture_bic(m.X, 6, config(1), m.progress);
  EXPECT_EQ(s.n_components, 4);
  EXPECT_NEAR(s.model->bic(m.X), s.bic[3], 1e-6 * std::abs(s.bic[3]));
}

TEST(GaussianMixture, TheTimeBasedStartRejectsBadProgressByName) {
  const Motion m = four_blobs_in_turn(20, 22);
  const auto message = [&](const Vector& progress, Index K) {
    try {
      fit_gaussian_mixture_by_progress(m.X, progress, config(K));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(m.progress.head(10), 2).find("progress"), std::string::npos);
  Vector p = m.progress;
  p[3] = 1.5;
  EXPECT_NE(message(p, 2).find("progress"), std::string::npos);
  p[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(p, 2).find("progress"), std::string::npos);
  // Every slice must hold a row: all progress in the first half leaves slice 1 of 2 empty.
  const std::string empty = message(0.49 * m.progress, 2);
  EXPECT_NE(empty.find("progress: no row in slice 1 of 2"), std::string::npos) << empty;
  EXPECT_EQ(message(m.progress, 4), "no error");
}

TEST(GaussianMixture, SavesAndLoadsExactly) {
  const GaussianMixture g = fit_gaussian_mixture(truth().sample(200, 14), config(3));
  const std::string path = test::scratch_path("gaussian_mixture.bin");
  g.save(path);
  const auto back = GaussianMixture::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back->weights(), g.weights());
  EXPECT_EQ(back->means(), g.means());
  for (Index k = 0; k < 3; ++k) EXPECT_EQ(back->covariance(k), g.covariance(k));
  EXPECT_EQ(back->history(), g.history());
  EXPECT_EQ(back->converged(), g.converged());
  EXPECT_EQ(back->log_density(Vector::Zero(2)), g.log_density(Vector::Zero(2)));
}

}  // namespace
}  // namespace myoctl::ds
