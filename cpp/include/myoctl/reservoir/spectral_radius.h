// The spectral radius max_i |lambda_i(W)| of a sparse square matrix.
//
// The reservoir construction (inverse_dynamics paper, Algorithm 1) divides a
// random sparse matrix by its largest absolute eigenvalue and multiplies by
// the requested radius alpha, so the radius must be accurate: the reservoir
// tests require the scaled matrix's radius to equal alpha to 1e-6 relative.
//
// Two methods:
//  - kDense: all eigenvalues of the dense copy (Eigen's real Schur
//    decomposition). Exact to rounding; O(n^3) time, O(n^2) memory (about
//    0.1 s at n = 300 and 5 s at n = 1000 on one core).
//  - kArnoldi: thick-restarted Arnoldi iteration (Krylov-Schur style restart
//    with the wanted Ritz subspace, Stewart 2001; Morgan 1996) on the sparse
//    matrix. A Ritz pair (theta, x) is accepted only when its *true* residual
//    ||W x - theta x|| / (|theta| ||x||) computed with W itself is below
//    `tolerance`. O(iterations * (nnz + n m^2)) time, O(n m) memory.
//    Kept rather than Spectra's GenEigsSolver (libspectra-dev 1.0.1; issue
//    12) because Spectra measured slower here (2 shared cores; ESN-like
//    matrices with 0.1 n uniform weights per row, fastest of 5 seeded
//    matrices, 3 runs; Spectra with ncv = krylov_dim 60, nev = n_wanted 20,
//    the same seeded start and the same true-residual acceptance):
//    n = 100: 2.5-4.0 ms here vs 3.2-7.4 ms Spectra; n = 600: 22-26 vs
//    46-69 ms; n = 1000: 52-80 vs 98-142 ms; n = 3000: 460 vs 1900 ms. With
//    ncv 20, nev 4 Spectra was faster at n = 600 (13 ms) but at n = 3000
//    converged to an eigenvalue of modulus 10.14521, not the radius 10.14605.
//  - kAuto: kDense for n <= dense_max_size, kArnoldi otherwise; if Arnoldi
//    does not converge, falls back to kDense when n <= 3000 and otherwise
//    throws std::runtime_error (never returns an unconverged value).
#pragma once

#include <cstdint>

#include <Eigen/SparseCore>

#include "myoctl/core/types.h"

namespace myoctl::reservoir {

// Row-major (CSR) storage: y = W x then walks each row once.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, Eigen::Index>;

enum class SpectralMethod { kAuto, kDense, kArnoldi };

struct SpectralRadiusConfig {
  SpectralMethod method = SpectralMethod::kAuto;
  Index dense_max_size = 300;  // kAuto uses kDense up to this size
  Index krylov_dim = 60;       // Arnoldi basis size m per cycle, >= 8
  Index n_wanted = 20;         // Ritz values kept at a restart, in [1, m/2]
  Index max_restarts = 500;    // Arnoldi cycles before giving up
  double tolerance = 1e-12;    // relative true residual of the accepted Ritz pair
  std::uint64_t seed = 12345;  // start vector of the Arnoldi iteration
};

struct SpectralRadiusResult {
  double radius = 0.0;          // max |lambda|, >= 0
  SpectralMethod method = SpectralMethod::kDense;  // the method that produced it
  Index restarts = 0;           // Arnoldi cycles used (0 for kDense)
  double residual = 0.0;        // relative residual of the accepted Ritz pair (0 for kDense)
};

// Spectral radius of the square matrix `W` (n x n, n >= 1, finite entries).
// Throws std::invalid_argument for a non-square W or bad options and
// std::runtime_error if the Arnoldi iteration does not converge (kArnoldi, or
// kAuto above the dense fallback size).
SpectralRadiusResult spectral_radius(const SparseMatrix& W, const SpectralRadiusConfig& options = {});

}  // namespace myoctl::reservoir
