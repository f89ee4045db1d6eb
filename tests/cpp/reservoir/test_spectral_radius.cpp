#include <gtest/gtest.h>

#include <vector>

#include <Eigen/Eigenvalues>

#include "myoctl/core/rng.h"
#include "myoctl/reservoir/spectral_radius.h"

namespace myoctl::reservoir {
namespace {

// Random n x n matrix with `degree` entries per row; kind 0: uniform weights,
// 1: symmetric part of it (real spectrum), 2: normal weights.
SparseMatrix random_matrix(Index n, Index degree, std::uint64_t seed, int kind) {
  Rng rng(seed);
  std::vector<Eigen::Triplet<double, Index>> t;
  for (Index r = 0; r < n; ++r) {
    for (Index j = 0; j < degree; ++j) {
      t.emplace_back(r, static_cast<Index>(rng.integer(static_cast<std::uint64_t>(n))),
                     kind == 2 ? rng.normal() : rng.uniform(-1.0, 1.0));
    }
  }
  SparseMatrix W(n, n);
  W.setFromTriplets(t.begin(), t.end());
  if (kind == 1) {
    const SparseMatrix Wt = W.transpose();
    W = 0.5 * (W + Wt);
  }
  return W;
}

double dense_reference(const SparseMatrix& W) {
  Eigen::EigenSolver<Matrix> solver(Matrix(W), false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(SpectralRadius, ArnoldiMatchesDenseEigenvaluesOnVariedMatrices) {
  SpectralRadiusConfig arnoldi;
  arnoldi.method = SpectralMethod::kArnoldi;
  for (Index n : {Index(150), Index(400)}) {
    for (Index degree : {Index(1), Index(3), Index(20), n}) {
      for (int kind = 0; kind < 3; ++kind) {
        const SparseMatrix W = random_matrix(n, degree, 100 * n + 10 * degree + kind, kind);
        const SpectralRadiusResult r = spectral_radius(W, arnoldi);
        const double reference = dense_reference(W);
        EXPECT_EQ(r.method, SpectralMethod::kArnoldi);
        EXPECT_NEAR(r.radius, reference, 1e-9 * reference) << "n=" << n << " degree=" << degree << " kind=" << kind;
        EXPECT_LE(r.residual, arnoldi.tolerance);
      }
    }
  }
}

TEST(SpectralRadius, DominantComplexPairAndDiagonalMatricesAreExact) {
  // A 2x2 rotation block of radius 3 on top of a diagonal of smaller values:
  // the dominant eigenvalues are the complex pair +-3i.
  const Index n = 200;
  std::vector<Eigen::Triplet<double, Index>> t;
  t.emplace_back(0, 1, 3.0);
  t.emplace_back(1, 0, -3.0);
  for (Index i = 2; i < n; ++i) t.emplace_back(i, i, 2.9 * static_cast<double>(i) / static_cast<double>(n));
  SparseMatrix W(n, n);
  W.setFromTriplets(t.begin(), t.end());
  SpectralRadiusConfig o;
  o.method = SpectralMethod::kArnoldi;
  EXPECT_NEAR(spectral_radius(W, o).radius, 3.0, 1e-12);
  o.method = SpectralMethod::kDense;
  EXPECT_NEAR(spectral_radius(W, o).radius, 3.0, 1e-12);
}

TEST(SpectralRadius, AutoUsesDenseForSmallMatricesAndArnoldiForLargeOnes) {
  EXPECT_EQ(spectral_radius(random_matrix(50, 5, 1, 0)).method, SpectralMethod::kDense);
  EXPECT_EQ(spectral_radius(random_matrix(1200, 5, 1, 0)).method, SpectralMethod::kArnoldi);
}

TEST(SpectralRadius, NonSquareOrNonFiniteMatrixIsRejected) {
  SparseMatrix W(3, 4);
  EXPECT_THROW(spectral_radius(W), std::invalid_argument);
  SparseMatrix V(3, 3);
  V.insert(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(spectral_radius(V), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::reservoir
