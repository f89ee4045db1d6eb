// A Gaussian mixture model with full covariances, fitted by EM: the task
// model of the ds_reaching method (Hersch et al.), which encodes
// demonstrations as a joint density of, e.g., (t, x) or (x, v, a) and is then
// conditioned by GaussianMixtureRegression (gaussian_mixture_regression.h).
//
// Density: p(x) = sum_k w_k N(x | mu_k, Sigma_k), K components in D dimensions.
//
// Fitting (fit_gaussian_mixture; fit_gaussian_mixture_by_progress starts
// from slices of the motions instead, below): k-means++ seeding (optionally followed by
// Lloyd iterations) on the data scaled to unit variance per dimension (so
// that a time axis counted in hundreds of steps does not outweigh positions
// in metres), a hard assignment to the nearest seed to start, then EM on the
// data as given. Each of n_init seeds is fitted and the one with the highest
// objective kept. By default the seeding alone, as scikit-learn's
// init_params="k-means++": on demonstration data (curves in task space) it
// reached better optima than seeding + Lloyd (benchmarks/ds_bench.py).
//
// The covariance floor. A component that collapses onto fewer than D + 1
// points has a singular covariance, and its likelihood diverges: the classic
// failure of unregularised EM (a non-PSD or NaN covariance). Each M-step here
// is the MAP estimate under an inverse-Wishart-type prior on each covariance,
//   Sigma_k = (S_k + Psi) / N_k,   Psi = floor * (N / K) * diag(var_d),
// with S_k the responsibility-weighted scatter of component k, N_k its
// weight and var_d the data's variance in dimension d. For a component of
// typical size (N_k = N / K) this adds floor * var_d to the diagonal (the
// usual "reg_covar", but relative to each dimension's scale: the default
// 1e-6 is scikit-learn's reg_covar on standardised data); a small
// component gets a larger floor, never a smaller one: Sigma_k >= Psi / N, so
// every covariance is positive definite whatever the data. Because the floor
// is a prior and not an ad-hoc addition, EM increases
//   objective = sum_n log p(x_n) - 1/2 sum_k tr(Psi Sigma_k^-1)
// monotonically (history() holds it per iteration; the tests check it).
// A dimension with zero variance is given the floor of 1e-6 times the largest
// variance; data whose rows are all equal have no scale and are rejected.
//
// Number of components (fit_gaussian_mixture_bic): BIC = -2 log L + P ln N,
// with P = (K - 1) + K D + K D (D + 1) / 2 free parameters, over K = 1 ..
// max_components; the smallest BIC wins.
//
// Cost: one EM iteration O(N K D^2) plus O(K D^3) factorisations. Evaluation
// (log_density) is O(K D^2) per sample and allocates nothing up to D = 32.
//
// Threading: a GaussianMixture is immutable once built; every const call is
// safe from any number of threads at once.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/archive.h"
#include "myoctl/core/types.h"

namespace myoctl::ds {

struct GaussianMixtureConfig {
  Index n_components = 1;        // K, >= 1, at most the number of distinct rows
  Index max_iterations = 300;    // EM iterations per seed, >= 1
  double tolerance = 1e-8;       // stop when the objective per sample rises by less (nats), >= 0
  double covariance_floor = 1e-6;  // floor, relative to each dimension's variance (above), > 0
  Index n_init = 3;              // seeds tried (the best objective is kept), >= 1
  Index kmeans_iterations = 0;   // Lloyd iterations after the k-means++ seeding, >= 0 (0: seeding only)
  std::uint64_t seed = 0;        // k-means++ draws
};

// Throws std::invalid_argument naming the first field out of range.
void validate(const GaussianMixtureConfig& config);

class GaussianMixture {
 public:
  // A mixture as given: weights (K, positive, summing to 1 within 1e-9; they
  // are renormalised), means (K x D) and covariances (K blocks of D x D,
  // symmetric positive definite), all finite.
  GaussianMixture(const Vector& weights, const Matrix& means, const std::vector<Matrix>& covariances);

  Index n_components() const { return static_cast<Index>(weights_.size()); }
  Index n_dims() const { return means_.cols(); }
  const Vector& weights() const { return weights_; }
  // Row k: mu_k.
  const Matrix& means() const { return means_; }
  const Matrix& covariance(Index k) const;
  const std::vector<Matrix>& covariances() const { return covariances_; }

  // log p(x) for one point x (dim D); no allocation up to D = 32.
  double log_density(const VectorRef& x) const;
  // log p of each row of X (N x D).
  Vector log_density_rows(const MatrixRef& X) const;
  // sum_n log p(x_n).
  double log_likelihood(const MatrixRef& X) const;
  // Responsibilities p(k | x_n) (N x K), each row summing to 1.
  Matrix responsibilities(const MatrixRef& X) const;
  // -2 log L(X) + P ln N (N = rows of X).
  double bic(const MatrixRef& X) const;
  // (K - 1) + K D + K D (D + 1) / 2.
  Index n_parameters() const;
  // n samples drawn from the mixture (n x D, at most 2^27 numbers),
  // deterministic per seed.
  Matrix sample(Index n, std::uint64_t seed) const;

  // The lower Cholesky factor of Sigma_k and log N(. | mu_k, Sigma_k)'s
  // constant -1/2 (D ln 2 pi + ln det Sigma_k): for the regression.
  const Matrix& cholesky(Index k) const;
  double log_normaliser(Index k) const { return log_norm_[static_cast<std::size_t>(k)]; }

  // What fit_gaussian_mixture recorded (empty for a mixture given directly):
  // the objective (above) after each EM iteration of the kept seed, and
  // whether EM stopped by tolerance rather than max_iterations.
  const std::vector<double>& history() const { return history_; }
  bool converged() const { return converged_; }

  void save(const std::string& path) const;
  static std::unique_ptr<GaussianMixture> load(const std::string& path);

  static constexpr const char* kArchiveType = "GaussianMixture";
  static constexpr std::uint32_t kArchiveVersion = 1;

 private:
  friend GaussianMixture fit_gaussian_mixture(const MatrixRef& X, const GaussianMixtureConfig& config);
  friend GaussianMixture fit_gaussian_mixture_by_progress(const MatrixRef& X, const VectorRef& progress,
                                                          const GaussianMixtureConfig& config);
  void factorise();  // cholesky_, log_norm_ from covariances_; throws if one is not positive definite

  Vector weights_;
  Vector log_weights_;
  Matrix means_;
  std::vector<Matrix> covariances_;
  std::vector<Matrix> cholesky_;
  std::vector<double> log_norm_;
  std::vector<double> history_;
  bool converged_ = false;
};

// log N(x | mu, Sigma)'s constant, -1/2 (D ln 2 pi + ln det Sigma), from the
// lower Cholesky factor L of Sigma (D x D, positive diagonal).
double gaussian_log_normaliser(const Matrix& L);

// EM fit of X (N x D, finite, N >= 2) with config.n_components components.
// Throws std::invalid_argument naming X (rows all equal, fewer distinct rows
// than components, values too large to square) or the config field.
GaussianMixture fit_gaussian_mixture(const MatrixRef& X, const GaussianMixtureConfig& config);

// Time-based initialisation, for demonstrations (Calinon's, as in PbDlib's
// init_GMM_timeBased): EM starts once from the hard assignment of row n to
// component min(floor(progress_n K), K - 1), progress_n in [0, 1] how far
// through its motion row n lies; the components start as consecutive slices
// of the motions instead of k-means++ clusters. Deterministic:
// config.n_init, kmeans_iterations and seed are not used. Throws as
// fit_gaussian_mixture, and naming progress (its size is not X's rows, a
// value outside [0, 1] or not finite, a slice with no row).
GaussianMixture fit_gaussian_mixture_by_progress(const MatrixRef& X, const VectorRef& progress,
                                                 const GaussianMixtureConfig& config);

// The BIC choice of K in 1 .. max_components (each fitted with `config` but
// its n_components): the winner, and the BIC of every K tried (bic[K - 1]).
// With progress (one value per row of X) every K is fitted by
// fit_gaussian_mixture_by_progress; empty: by fit_gaussian_mixture.
struct BicSelection {
  std::unique_ptr<GaussianMixture> model;
  std::vector<double> bic;
  Index n_components = 0;
};
BicSelection fit_gaussian_mixture_bic(const MatrixRef& X, Index max_components, const GaussianMixtureConfig& config,
                                      const Vector& progress = Vector());

}  // namespace myoctl::ds
