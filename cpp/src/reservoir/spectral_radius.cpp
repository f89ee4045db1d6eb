// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen 3.4's blocked
// Householder code (TriangularMatrixVector.h, reached from EigenSolver's
// eigenvectors of a basis of >= 48 vectors). The pragma must precede every
// Eigen include of this file to cover those header lines.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "myoctl/reservoir/spectral_radius.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "myoctl/core/errors.h"
#include "myoctl/core/rng.h"

namespace myoctl::reservoir {
namespace {

using Complex = std::complex<double>;
using ComplexVector = Eigen::VectorXcd;

constexpr Index kDenseFallbackMaxSize = 3000;

double dense_radius(const SparseMatrix& W) {
  const Matrix dense = Matrix(W);
  Eigen::EigenSolver<Matrix> solver(dense, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) throw std::runtime_error("spectral_radius: dense eigenvalue solver failed");
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

// Orthogonalises w against the first `k` columns of V with classical
// Gram-Schmidt applied twice (DGKS), accumulating the coefficients in h.
void orthogonalise(const Matrix& V, Index k, Vector& w, Eigen::Ref<Vector> h) {
  h.setZero();
  for (int pass = 0; pass < 2; ++pass) {
    const Vector c = V.leftCols(k).transpose() * w;
    w.noalias() -= V.leftCols(k) * c;
    h += c;
  }
}

// Thick-restarted Arnoldi iteration. The factorisation kept between cycles is
//   W V_m = V_m H_m + v_m h_m^T,   V_{m+1} orthonormal,
// where, after a restart keeping k vectors, H(0:k, 0:k) = Q^T H_m Q is the
// exact Rayleigh quotient on the wanted Ritz subspace (Q orthonormal basis of
// its real invariant subspace) and row k of H holds the residual couplings.
// Returns false when it did not converge within the allowed cycles.
bool arnoldi_radius(const SparseMatrix& W, const SpectralRadiusConfig& o, SpectralRadiusResult& out) {
  const Index n = W.rows();
  const Index m = std::min(o.krylov_dim, n - 1);
  const Index n_wanted = std::min(o.n_wanted, m / 2);
  Rng rng(o.seed);

  Matrix V = Matrix::Zero(n, m + 1);
  Matrix H = Matrix::Zero(m + 1, m);
  Vector w(n), h(m + 1);
  const double scale = std::max(std::sqrt(W.cwiseAbs2().sum()), std::numeric_limits<double>::min());

  V.col(0) = rng.normal_vector(n).normalized();
  Index k = 0;  // vectors kept from the previous cycle
  for (Index cycle = 0; cycle < o.max_restarts; ++cycle) {
    // Extend the factorisation from k to m columns.
    for (Index j = k; j < m; ++j) {
      w.noalias() = W * V.col(j);
      orthogonalise(V, j + 1, w, h.head(j + 1));
      H.col(j).head(j + 1) += h.head(j + 1);
      double beta = w.norm();
      if (beta <= 1e-13 * scale) {
        // Invariant subspace found: continue with a fresh random direction
        // (the coupling H(j+1, j) is then exactly zero).
        beta = 0.0;
        for (int attempt = 0; attempt < 4 && w.norm() <= 1e-8; ++attempt) {
          w = rng.normal_vector(n);
          orthogonalise(V, j + 1, w, h.head(j + 1));
          w /= std::max(w.norm(), std::numeric_limits<double>::min());
          orthogonalise(V, j + 1, w, h.head(j + 1));
        }
        V.col(j + 1) = w.normalized();
      } else {
        V.col(j + 1) = w / beta;
      }
      H(j + 1, j) = beta;
    }

    // Ritz values of the projected matrix, largest modulus first.
    const Matrix Hm = H.topLeftCorner(m, m);
    Eigen::EigenSolver<Matrix> solver(Hm, /*computeEigenvectors=*/true);
    if (solver.info() != Eigen::Success) return false;
    const ComplexVector theta = solver.eigenvalues();
    const Eigen::MatrixXcd Y = solver.eigenvectors();
    std::vector<Index> order(static_cast<std::size_t>(m));
    std::iota(order.begin(), order.end(), Index{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](Index a, Index b) { return std::abs(theta[a]) > std::abs(theta[b]); });

    // Accept the leading Ritz pair when its true residual is small.
    const Index top = order[0];
    const double theta_abs = std::abs(theta[top]);
    const double estimate = std::abs(H(m, m - 1)) * std::abs(Y(m - 1, top));  // ||W x - theta x||, ||x|| = 1
    if (theta_abs > 0.0 && estimate <= 10.0 * o.tolerance * theta_abs) {
      const Vector xr = V.leftCols(m) * Y.col(top).real();
      const Vector xi = V.leftCols(m) * Y.col(top).imag();
      const Vector rr = W * xr - (theta[top].real() * xr - theta[top].imag() * xi);
      const Vector ri = W * xi - (theta[top].imag() * xr + theta[top].real() * xi);
      const double x_norm = std::sqrt(xr.squaredNorm() + xi.squaredNorm());
      const double residual = std::sqrt(rr.squaredNorm() + ri.squaredNorm()) / (theta_abs * x_norm);
      if (residual <= o.tolerance) {
        out.radius = theta_abs;
        out.method = SpectralMethod::kArnoldi;
        out.restarts = cycle;
        out.residual = residual;
        return true;
      }
    } else if (theta_abs == 0.0 && H(m, m - 1) == 0.0) {
      // W restricted to a whole invariant subspace is nilpotent.
      out.radius = 0.0;
      out.method = SpectralMethod::kArnoldi;
      out.restarts = cycle;
      return true;
    }

    // Real basis of the wanted invariant subspace: the n_wanted largest Ritz
    // values, with complex-conjugate pairs kept whole.
    std::vector<Vector> basis;
    for (Index r = 0; r < m && static_cast<Index>(basis.size()) < n_wanted; ++r) {
      const Index i = order[static_cast<std::size_t>(r)];
      if (std::abs(theta[i].imag()) <= 1e-14 * std::max(theta_abs, 1e-300)) {
        basis.push_back(Y.col(i).real());
      } else if (theta[i].imag() > 0.0) {
        basis.push_back(Y.col(i).real());
        basis.push_back(Y.col(i).imag());
      }
    }
    const Index kept = static_cast<Index>(basis.size());
    Matrix Z(m, kept);
    for (Index c = 0; c < kept; ++c) Z.col(c) = basis[static_cast<std::size_t>(c)];
    // Orthonormal basis Q of span(Z): modified Gram-Schmidt, applied twice.
    Matrix Q = Z;
    for (Index c = 0; c < kept; ++c) {
      for (int pass = 0; pass < 2; ++pass) {
        for (Index p = 0; p < c; ++p) Q.col(c) -= Q.col(p).dot(Q.col(c)) * Q.col(p);
      }
      const double norm = Q.col(c).norm();
      if (!(norm > 1e-10)) return false;  // Ritz vectors (numerically) dependent
      Q.col(c) /= norm;
    }

    // Restart: V_k = V_m Q, v_k = v_m; H_k = Q^T H_m Q, coupling row h_m^T Q.
    const Matrix Vk = V.leftCols(m) * Q;
    const Vector v_next = V.col(m);
    const Matrix T = Q.transpose() * Hm * Q;
    const Eigen::RowVectorXd coupling = H.row(m) * Q;
    V.setZero();
    V.leftCols(kept) = Vk;
    V.col(kept) = v_next;
    H.setZero();
    H.topLeftCorner(kept, kept) = T;
    H.row(kept).head(kept) = coupling;
    k = kept;
  }
  return false;
}

}  // namespace

SpectralRadiusResult spectral_radius(const SparseMatrix& W, const SpectralRadiusConfig& options) {
  if (W.rows() != W.cols()) {
    throw_argument_error("W", "must be square, got " + std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  }
  check_at_least("W rows", W.rows(), 1);
  check_at_least("options.dense_max_size", options.dense_max_size, 0);
  check_at_least("options.krylov_dim", options.krylov_dim, 8);
  check_at_least("options.n_wanted", options.n_wanted, 1);
  check_at_least("options.max_restarts", options.max_restarts, 1);
  check_positive("options.tolerance", options.tolerance);
  for (Index i = 0; i < W.nonZeros(); ++i) {
    if (!std::isfinite(W.valuePtr()[i])) throw_argument_error("W", "must be finite");
  }

  const Index n = W.rows();
  SpectralRadiusResult result;
  const bool dense = options.method == SpectralMethod::kDense ||
                     (options.method == SpectralMethod::kAuto && n <= options.dense_max_size) ||
                     n <= 8;  // too small for a Krylov basis
  if (dense) {
    result.radius = dense_radius(W);
    result.method = SpectralMethod::kDense;
    return result;
  }
  if (arnoldi_radius(W, options, result)) return result;
  if (options.method == SpectralMethod::kAuto && n <= kDenseFallbackMaxSize) {
    result = SpectralRadiusResult{};
    result.radius = dense_radius(W);
    result.method = SpectralMethod::kDense;
    return result;
  }
  throw std::runtime_error("spectral_radius: Arnoldi iteration did not converge in " +
                           std::to_string(options.max_restarts) + " restarts (n = " + std::to_string(n) + ")");
}

}  // namespace myoctl::reservoir
