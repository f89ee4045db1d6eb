#include "myoctl/ds/gaussian_mixture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "myoctl/core/errors.h"
#include "myoctl/core/math_constants.h"
#include "myoctl/core/rng.h"

namespace myoctl::ds {
namespace {

// A dimension with no variance at all (a constant column) gets this fraction
// of the largest one as its scale (for the floor and the k-means++
// distances). Only exactly constant ones: a dimension whose spread is merely
// small next to another's (velocities in m per step beside time in steps) is
// data, scaled by its own spread.
constexpr double kZeroVarianceScale = 1e-6;
// A component whose weight falls below this many samples keeps its mean (its
// weighted mean would be 0 / 0).
constexpr double kMinComponentWeight = 1e-10;

// Turns the log joint densities L (N x K, log w_k + log N(x_n | k)) into
// responsibilities in place; returns sum_n log p(x_n) (log-sum-exp per row).
double normalise_rows(Matrix& L) {
  const Vector top = L.rowwise().maxCoeff();
  L.colwise() -= top;
  L = L.array().exp();
  const Vector sums = L.rowwise().sum();
  L.array().colwise() /= sums.array();
  return (top.array() + sums.array().log()).sum();
}

// Each dimension's variance over the rows of X, zero ones replaced by a
// fraction of the largest. Throws when X has no spread or overflows.
Vector dimension_scales(const MatrixRef& X) {
  const Vector mean = X.colwise().mean().transpose();
  const Vector var = (X.rowwise() - mean.transpose()).array().square().colwise().mean().transpose();
  if (!var.allFinite()) throw_argument_error("X", "values too large: their squares overflow");
  const double top = var.maxCoeff();
  if (!(top > 0.0)) throw_argument_error("X", "all " + std::to_string(X.rows()) + " rows are equal: a mixture needs spread");
  return var.unaryExpr([&](double v) { return v > 0.0 ? v : kZeroVarianceScale * top; });
}

Index distinct_rows(const MatrixRef& X) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(X.rows()));
  for (Index n = 0; n < X.rows(); ++n) {
    for (Index d = 0; d < X.cols(); ++d) rows[static_cast<std::size_t>(n)].push_back(X(n, d));
  }
  std::sort(rows.begin(), rows.end());
  return static_cast<Index>(std::unique(rows.begin(), rows.end()) - rows.begin());
}

// k-means++ seeding (Arthur & Vassilvitskii 2007) and Lloyd iterations on the
// scaled rows Z: the label of each row.
std::vector<Index> kmeans_labels(const Matrix& Z, Index K, Index iterations, Rng& rng) {
  const Index N = Z.rows();
  Matrix centres(K, Z.cols());
  Vector d2(N);
  centres.row(0) = Z.row(static_cast<Index>(rng.integer(static_cast<std::uint64_t>(N))));
  d2 = (Z.rowwise() - centres.row(0)).rowwise().squaredNorm();
  for (Index k = 1; k < K; ++k) {
    const double total = d2.sum();
    if (!(total > 0.0)) {
      throw_argument_error("n_components", std::to_string(K) + " components for X with only " +
                                               std::to_string(distinct_rows(Z)) + " distinct rows");
    }
    double u = rng.uniform() * total;
    Index pick = N - 1;
    for (Index n = 0; n < N; ++n) {
      u -= d2[n];
      if (u < 0.0 && d2[n] > 0.0) {
        pick = n;
        break;
      }
    }
    while (d2[pick] == 0.0) --pick;  // rounding left u >= 0: the last row with weight
    centres.row(k) = Z.row(pick);
    d2 = d2.cwiseMin((Z.rowwise() - centres.row(k)).rowwise().squaredNorm());
  }
  std::vector<Index> labels(static_cast<std::size_t>(N), -1);
  for (Index it = 0; it <= iterations; ++it) {
    bool changed = false;
    for (Index n = 0; n < N; ++n) {
      Index best = 0;
      (centres.rowwise() - Z.row(n)).rowwise().squaredNorm().minCoeff(&best);
      if (labels[static_cast<std::size_t>(n)] != best) {
        labels[static_cast<std::size_t>(n)] = best;
        changed = true;
      }
    }
    if (!changed || it == iterations) break;
    Matrix sums = Matrix::Zero(K, Z.cols());
    Vector counts = Vector::Zero(K);
    for (Index n = 0; n < N; ++n) {
      sums.row(labels[static_cast<std::size_t>(n)]) += Z.row(n);
      counts[labels[static_cast<std::size_t>(n)]] += 1.0;
    }
    for (Index k = 0; k < K; ++k) {
      if (counts[k] > 0.0) centres.row(k) = sums.row(k) / counts[k];  // an empty cluster keeps its centre
    }
  }
  return labels;
}

// One EM run from a responsibility matrix R (N x K).
class EmRun {
 public:
  EmRun(const Matrix& X, const Vector& psi_diag, Index K) : X_(X), psi_(psi_diag), K_(K), D_(X.cols()) {
    weights_.resize(K_);
    means_ = Matrix::Zero(K_, D_);
    covariances_.assign(static_cast<std::size_t>(K_), Matrix::Identity(D_, D_));
  }

  void maximise(const Matrix& R) {
    const Index N = X_.rows();
    for (Index k = 0; k < K_; ++k) {
      const double nk = R.col(k).sum();
      weights_[k] = std::max(nk, kMinComponentWeight) / static_cast<double>(N);
      if (nk >= kMinComponentWeight) means_.row(k) = (R.col(k).transpose() * X_) / nk;
      const Matrix centred = (X_.rowwise() - means_.row(k)).array().colwise() * R.col(k).array().sqrt();
      Matrix cov = centred.transpose() * centred;
      cov.diagonal() += psi_;
      covariances_[static_cast<std::size_t>(k)] = cov / std::max(nk, kMinComponentWeight);
    }
    weights_ /= weights_.sum();
  }

  // The model of the current parameters; its responsibilities into R and
  // the objective (header) into *objective.
  GaussianMixture expect(Matrix& R, double* objective_out) const {
    GaussianMixture model(weights_, means_, covariances_);
    const Index N = X_.rows();
    R.resize(N, K_);
    for (Index k = 0; k < K_; ++k) {
      const Matrix& L = model.cholesky(k);
      const Matrix z = L.triangularView<Eigen::Lower>().solve((X_.rowwise() - means_.row(k)).transpose());
      R.col(k) = (std::log(model.weights()[k]) + model.log_normaliser(k) - 0.5 * z.colwise().squaredNorm().array())
                     .transpose();
    }
    double objective = normalise_rows(R);
    for (Index k = 0; k < K_; ++k) {
      const Matrix Linv =
          model.cholesky(k).triangularView<Eigen::Lower>().solve(Matrix::Identity(D_, D_));
      // diag(Sigma^-1) = column norms of L^-1.
      objective -= 0.5 * psi_.dot(Linv.colwise().squaredNorm().transpose());
    }
    *objective_out = objective;
    return model;
  }

 private:
  const Matrix& X_;  // the scaled rows (fit_gaussian_mixture's Z), which outlive the run
  const Vector& psi_;
  Index K_, D_;
  Vector weights_;
  Matrix means_;
  std::vector<Matrix> covariances_;
};

// The mixture fitted to Z = (X - centre) / scale, in the units of X.
GaussianMixture in_data_units(const GaussianMixture& z_model, const Vector& centre, const Vector& scale) {
  const Index K = z_model.n_components();
  Matrix means = z_model.means();
  std::vector<Matrix> covariances;
  covariances.reserve(static_cast<std::size_t>(K));
  for (Index k = 0; k < K; ++k) {
    means.row(k) = (means.row(k).array() * scale.transpose().array()).matrix() + centre.transpose();
    covariances.push_back(scale.asDiagonal() * z_model.covariance(k) * scale.asDiagonal());
  }
  return GaussianMixture(z_model.weights(), means, covariances);
}

}  // namespace

double gaussian_log_normaliser(const Matrix& L) {
  return -0.5 * static_cast<double>(L.rows()) * kLog2Pi - L.diagonal().array().log().sum();
}

void validate(const GaussianMixtureConfig& c) {
  check_at_least("n_components", c.n_components, 1);
  check_at_least("max_iterations", c.max_iterations, 1);
  check_non_negative("tolerance", c.tolerance);
  check_positive("covariance_floor", c.covariance_floor);
  check_at_least("n_init", c.n_init, 1);
  check_at_least("kmeans_iterations", c.kmeans_iterations, 0);
}

GaussianMixture::GaussianMixture(const Vector& weights, const Matrix& means, const std::vector<Matrix>& covariances) {
  const Index K = weights.size();
  check_at_least("weights", K, 1);
  check_finite("weights", weights);
  if ((weights.array() <= 0.0).any()) throw_argument_error("weights", "every weight must be > 0");
  const double total = weights.sum();
  if (std::abs(total - 1.0) > 1e-6) throw_argument_error("weights", "sum to " + std::to_string(total) + ", expected 1");
  if (means.rows() != K || means.cols() < 1) {
    throw_argument_error("means", "expected " + std::to_string(K) + " rows (one per weight) and at least one column, got " +
                                      std::to_string(means.rows()) + " x " + std::to_string(means.cols()));
  }
  check_finite("means", means);
  check_size("covariances", static_cast<Index>(covariances.size()), K);
  const Index D = means.cols();
  covariances_.reserve(static_cast<std::size_t>(K));
  for (Index k = 0; k < K; ++k) {
    const Matrix& c = covariances[static_cast<std::size_t>(k)];
    const std::string name = "covariances[" + std::to_string(k) + "]";
    check_shape(name, c, D, D);
    check_finite(name, c);
    const double asym = (c - c.transpose()).cwiseAbs().maxCoeff();
    if (asym > 1e-9 * std::max(c.cwiseAbs().maxCoeff(), 1e-300)) throw_argument_error(name, "not symmetric");
    covariances_.push_back(0.5 * (c + c.transpose()));
  }
  weights_ = weights / total;
  log_weights_ = weights_.array().log();
  means_ = means;
  factorise();
}

void GaussianMixture::factorise() {
  cholesky_.clear();
  log_norm_.clear();
  for (Index k = 0; k < n_components(); ++k) {
    Eigen::LLT<Matrix> llt(covariances_[static_cast<std::size_t>(k)]);
    const Matrix L = llt.matrixL();
    if (llt.info() != Eigen::Success || !L.allFinite() || !(L.diagonal().minCoeff() > 0.0)) {
      throw_argument_error("covariances[" + std::to_string(k) + "]", "not positive definite");
    }
    log_norm_.push_back(gaussian_log_normaliser(L));
    cholesky_.push_back(L);
  }
}

const Matrix& GaussianMixture::covariance(Index k) const {
  if (k < 0 || k >= n_components()) throw_argument_error("k", "component index out of range");
  return covariances_[static_cast<std::size_t>(k)];
}

const Matrix& GaussianMixture::cholesky(Index k) const {
  if (k < 0 || k >= n_components()) throw_argument_error("k", "component index out of range");
  return cholesky_[static_cast<std::size_t>(k)];
}

double GaussianMixture::log_density(const VectorRef& x) const {
  check_size("x", x.size(), n_dims());
  check_finite("x", x);
  // The whitened residual z = L^-1 (x - mu_k) on the stack up to kStackDims
  // dimensions (a task model has a handful), on the heap beyond.
  constexpr Index kStackDims = 32;
  double zbuf[kStackDims];
  std::vector<double> zheap(n_dims() > kStackDims ? static_cast<std::size_t>(n_dims()) : 0);
  double* z = n_dims() > kStackDims ? zheap.data() : zbuf;
  // log-sum-exp over the components with a running maximum.
  double top = -std::numeric_limits<double>::infinity(), sum = 0.0;
  for (Index k = 0; k < n_components(); ++k) {
    const Matrix& L = cholesky_[static_cast<std::size_t>(k)];
    double q = 0.0;
    for (Index i = 0; i < n_dims(); ++i) {  // forward substitution, accumulating |z|^2
      double s = x[i] - means_(k, i);
      for (Index j = 0; j < i; ++j) s -= L(i, j) * z[j];
      z[i] = s / L(i, i);
      q += z[i] * z[i];
    }
    const double lp = log_weights_[k] + log_norm_[static_cast<std::size_t>(k)] - 0.5 * q;
    if (lp > top) {
      sum = sum * std::exp(top - lp) + 1.0;
      top = lp;
    } else {
      sum += std::exp(lp - top);
    }
  }
  return top + std::log(sum);
}

Vector GaussianMixture::log_density_rows(const MatrixRef& X) const {
  check_shape("X", X, -1, n_dims());
  check_finite("X", X);
  Vector out(X.rows());
  for (Index n = 0; n < X.rows(); ++n) out[n] = log_density(X.row(n).transpose());
  return out;
}

double GaussianMixture::log_likelihood(const MatrixRef& X) const { return log_density_rows(X).sum(); }

Matrix GaussianMixture::responsibilities(const MatrixRef& X) const {
  check_shape("X", X, -1, n_dims());
  check_finite("X", X);
  Matrix R(X.rows(), n_components());
  for (Index k = 0; k < n_components(); ++k) {
    const Matrix z = cholesky_[static_cast<std::size_t>(k)].triangularView<Eigen::Lower>().solve(
        (X.rowwise() - means_.row(k)).transpose());
    R.col(k) = (log_weights_[k] + log_norm_[static_cast<std::size_t>(k)] - 0.5 * z.colwise().squaredNorm().array())
                   .transpose();
  }
  normalise_rows(R);
  return R;
}

Index GaussianMixture::n_parameters() const {
  const Index K = n_components(), D = n_dims();
  return (K - 1) + K * D + K * D * (D + 1) / 2;
}

double GaussianMixture::bic(const MatrixRef& X) const {
  check_at_least("X rows", X.rows(), 1);
  return -2.0 * log_likelihood(X) + static_cast<double>(n_parameters()) * std::log(static_cast<double>(X.rows()));
}

Matrix GaussianMixture::sample(Index n, std::uint64_t seed) const {
  check_at_least("n", n, 0);
  if (static_cast<double>(n) * static_cast<double>(n_dims()) > kMaxLoadDoubles) {
    throw_argument_error("n", std::to_string(n) + " draws of " + std::to_string(n_dims()) +
                                  " values exceed the 2^27 numbers (1 GiB) one call may return");
  }
  Rng rng(seed);
  Matrix out(n, n_dims());
  for (Index i = 0; i < n; ++i) {
    double u = rng.uniform();
    Index k = 0;
    while (k + 1 < n_components() && (u -= weights_[k]) >= 0.0) ++k;
    out.row(i) = (means_.row(k).transpose() + cholesky_[static_cast<std::size_t>(k)] * rng.normal_vector(n_dims()))
                     .transpose();
  }
  return out;
}

void GaussianMixture::save(const std::string& path) const {
  ArchiveWriter w(kArchiveType, kArchiveVersion);
  w.put("n_components", static_cast<std::int64_t>(n_components()));
  w.put("n_dims", static_cast<std::int64_t>(n_dims()));
  w.put("weights", weights_);
  w.put("means", means_);
  for (Index k = 0; k < n_components(); ++k) w.put("covariance." + std::to_string(k), covariances_[static_cast<std::size_t>(k)]);
  w.put("history", Vector(Eigen::Map<const Vector>(history_.data(), static_cast<Index>(history_.size()))));
  w.put("converged", static_cast<std::int64_t>(converged_ ? 1 : 0));
  w.save(path);
}

std::unique_ptr<GaussianMixture> GaussianMixture::load(const std::string& path) {
  const ArchiveReader r(path, kArchiveType, kArchiveVersion);
  const Index K = r.get_int("n_components", 1, kMaxArchivedCount);
  const Index D = r.get_int("n_dims", 1, kMaxArchivedCount);
  r.check_allocation("GaussianMixture", static_cast<double>(K) * static_cast<double>(D) * static_cast<double>(D + 2));
  const Vector weights = r.get_vector("weights", K);
  const Matrix means = r.get_matrix("means", K, D);
  std::vector<Matrix> covariances;
  covariances.reserve(static_cast<std::size_t>(K));
  for (Index k = 0; k < K; ++k) covariances.push_back(r.get_matrix("covariance." + std::to_string(k), D, D));
  const Vector history = r.get_vector("history", -1);
  const bool converged = r.get_bool("converged");
  auto model = r.construct("GaussianMixture", [&] { return std::make_unique<GaussianMixture>(weights, means, covariances); });
  model->history_.assign(history.data(), history.data() + history.size());
  model->converged_ = converged;
  return model;
}

namespace {

struct EmFit {
  std::optional<GaussianMixture> model;  // in the units of X
  std::vector<double> history;           // the objective per iteration, in the units of X
  bool converged = false;
};

// EM on the rows of X scaled to unit variance per dimension, from each hard
// assignment that next_labels() gives (n_starts of them; the highest
// objective is kept), mapped back to the units of X.
template <class NextLabels>
EmFit fit_from_starts(const MatrixRef& X, const GaussianMixtureConfig& config, Index n_starts,
                      NextLabels next_labels) {
  const Index N = X.rows(), K = config.n_components;
  // EM runs on the rows scaled to unit variance per dimension, Z = (X - m) / s,
  // and the model is mapped back (mean m + s mu_z, covariance S Sigma_z S):
  // the same fit (EM and the floor are affine-equivariant: the floor is
  // Psi = floor (N / K) var in X, floor (N / K) in Z; the log-likelihoods
  // differ by the constant N sum log s), but well conditioned when the
  // dimensions' scales differ by orders of magnitude (time in steps against
  // velocities in m per step: in X units the Cholesky factors lost the
  // small dimensions and EM collapsed onto one component).
  const Vector var = dimension_scales(X);
  const Vector scale = var.array().sqrt();
  const Vector centre = X.colwise().mean().transpose();
  const Matrix Z = (X.rowwise() - centre.transpose()).array().rowwise() / scale.transpose().array();
  const Vector psi = Vector::Constant(X.cols(), config.covariance_floor * (static_cast<double>(N) / static_cast<double>(K)));
  const double log_jacobian = static_cast<double>(N) * scale.array().log().sum();

  EmFit best;
  double best_objective = -std::numeric_limits<double>::infinity();
  for (Index start = 0; start < n_starts; ++start) {
    const std::vector<Index> labels = next_labels(Z);
    Matrix R = Matrix::Zero(N, K);
    for (Index n = 0; n < N; ++n) R(n, labels[static_cast<std::size_t>(n)]) = 1.0;
    EmRun em(Z, psi, K);
    std::vector<double> history;
    bool converged = false;
    em.maximise(R);
    double objective = 0.0;
    GaussianMixture model = em.expect(R, &objective);
    history.push_back(objective);
    for (Index it = 0; it < config.max_iterations; ++it) {
      em.maximise(R);
      double value = 0.0;
      model = em.expect(R, &value);
      history.push_back(value);
      const double gain = value - objective;
      objective = value;
      if (gain < config.tolerance * static_cast<double>(N)) {
        converged = true;
        break;
      }
    }
    if (!std::isfinite(objective)) throw std::runtime_error("fit_gaussian_mixture: EM reached a non-finite objective");
    if (!best.model || objective > best_objective) {
      best_objective = objective;
      best.model = in_data_units(model, centre, scale);
      for (double& h : history) h -= log_jacobian;
      best.history = std::move(history);
      best.converged = converged;
    }
  }
  return best;
}

void check_fit_arguments(const MatrixRef& X, const GaussianMixtureConfig& config) {
  validate(config);
  check_finite("X", X);
  check_at_least("X rows", X.rows(), 2);
  check_at_least("X columns", X.cols(), 1);
  if (config.n_components > X.rows()) {
    throw_argument_error("n_components", std::to_string(config.n_components) + " components for " +
                                             std::to_string(X.rows()) + " rows of X");
  }
}

}  // namespace

GaussianMixture fit_gaussian_mixture(const MatrixRef& X, const GaussianMixtureConfig& config) {
  check_fit_arguments(X, config);
  Rng rng(config.seed);
  EmFit fit = fit_from_starts(X, config, config.n_init, [&](const Matrix& Z) {
    return kmeans_labels(Z, config.n_components, config.kmeans_iterations, rng);
  });
  fit.model->history_ = std::move(fit.history);
  fit.model->converged_ = fit.converged;
  return std::move(*fit.model);
}

GaussianMixture fit_gaussian_mixture_by_progress(const MatrixRef& X, const VectorRef& progress,
                                                 const GaussianMixtureConfig& config) {
  check_fit_arguments(X, config);
  check_size("progress", progress.size(), X.rows());
  check_finite("progress", progress);
  check_in_range("progress", progress.minCoeff(), 0.0, 1.0);
  check_in_range("progress", progress.maxCoeff(), 0.0, 1.0);
  const Index K = config.n_components;
  std::vector<Index> labels(static_cast<std::size_t>(X.rows()));
  std::vector<Index> count(static_cast<std::size_t>(K), 0);
  for (Index n = 0; n < X.rows(); ++n) {
    const Index k = std::min(static_cast<Index>(progress[n] * static_cast<double>(K)), K - 1);
    labels[static_cast<std::size_t>(n)] = k;
    ++count[static_cast<std::size_t>(k)];
  }
  for (Index k = 0; k < K; ++k) {
    if (count[static_cast<std::size_t>(k)] == 0) {
      throw_argument_error("progress", "no row in slice " + std::to_string(k) + " of " + std::to_string(K) +
                                           " ([" + std::to_string(static_cast<double>(k) / K) + ", " +
                                           std::to_string(static_cast<double>(k + 1) / K) + "))");
    }
  }
  EmFit fit = fit_from_starts(X, config, 1, [&](const Matrix&) { return labels; });
  fit.model->history_ = std::move(fit.history);
  fit.model->converged_ = fit.converged;
  return std::move(*fit.model);
}

BicSelection fit_gaussian_mixture_bic(const MatrixRef& X, Index max_components, const GaussianMixtureConfig& config,
                                      const Vector& progress) {
  check_at_least("max_components", max_components, 1);
  check_finite("X", X);
  check_at_least("X rows", X.rows(), 2);
  const Index distinct = distinct_rows(X);
  if (max_components > distinct) {
    throw_argument_error("max_components", std::to_string(max_components) + " exceeds the " + std::to_string(distinct) +
                                               " distinct rows of X");
  }
  BicSelection out;
  double best = std::numeric_limits<double>::infinity();
  for (Index K = 1; K <= max_components; ++K) {
    GaussianMixtureConfig c = config;
    c.n_components = K;
    auto model = std::make_unique<GaussianMixture>(progress.size() == 0 ? fit_gaussian_mixture(X, c)
                                                                         : fit_gaussian_mixture_by_progress(X, progress, c));
    const double b = model->bic(X);
    out.bic.push_back(b);
    if (b < best) {
      best = b;
      out.model = std::move(model);
      out.n_components = K;
    }
  }
  return out;
}

}  // namespace myoctl::ds
