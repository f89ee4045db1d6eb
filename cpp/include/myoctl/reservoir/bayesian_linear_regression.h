// Recursive Bayesian linear regression: the PC-ESN readout.
//
// Model: y = M^T c + e, e ~ N(0, sigma^2 I) with features c (dim F) and
// outputs y (dim O); prior on each output's weight column N(0, s0^2 I). All
// outputs share the posterior covariance S (F x F), so one sample costs one
// rank-1 update (inverse_dynamics paper Eqs. 9-10, sequential form):
//   k = S c,  d = lambda sigma^2 + c^T k,
//   M <- M + (k / d) (y - M^T c)^T,
//   S <- (S - k k^T / d) / lambda
// With forgetting factor lambda = 1 this is the exact batch posterior
//   S = (I / s0^2 + C^T C / sigma^2)^-1,  M = S C^T Y / sigma^2
// after the samples (rows of C, Y) seen so far.
//
// Forgetting (lambda < 1): regularised forgetting toward the prior. Plain
// exponential forgetting (information J = S^-1 <- lambda J + c c^T / sigma^2)
// discounts the prior too, so in a direction the features never excite J
// decays as lambda^t and S grows as lambda^-t: after a few thousand updates
// S is inf and every prediction NaN ("covariance wind-up"). Directional
// forgetting (Kulhavy 1987) avoids that by forgetting only along c, but has
// no closed-form batch solution to check against. Stabilised forgetting
// (Kulhavy & Zarrop 1993; Lai & Bernstein, GF-RLS, arXiv 2308.04259) adds
// back what the forgetting removed from the prior,
//   J <- lambda J + (1 - lambda) J0 + c c^T / sigma^2,  J0 = I / s0^2,
// which keeps J >= J0 (S <= s0^2 I) and is an exact exponentially weighted,
// ridge-regularised least-squares solution. Adding (1 - lambda) J0 is
// full-rank (O(F^3) in covariance form), so it is spread over the updates:
// update t gives the prior's information to one coordinate, cycling,
//   J <- lambda J + c c^T / sigma^2 + w e_i e_i^T,  i = t mod F,
//   w = F (1 - lambda) / s0^2,
// a second rank-1 step (the pseudo-observation "weight i = 0" with noise
// variance 1 / w), O(F^2) like the data step. After t updates, exactly,
//   J = lambda^t J0 + sum_s lambda^(t-s) (c_s c_s^T / sigma^2 + w e_i(s) e_i(s)^T),
//   M = J^-1 sum_s lambda^(t-s) c_s y_s^T / sigma^2
// (the weighted least-squares solve the tests compare with), and in every
// direction, excited or not, once every coordinate has been refreshed,
//   S <= s0^2 (1 - lambda^F) / (F (1 - lambda) lambda^(F-1)) I
// (about s0^2 I when F (1 - lambda) << 1): the covariance stays bounded for
// ever. The effective memory stays ~ 1 / (1 - lambda) samples; where the data
// excite every direction the estimate is ridge regression with the prior as
// penalty instead of the unregularised one.
//
// An update whose candidate state would not be finite (a finite but huge c or
// y, e.g. 1e200, overflowing c^T S c or the gain) raises
// std::invalid_argument naming the argument before anything changes.
//
// Predictive distribution at c: mean M^T c, variance sigma^2 + c^T S c,
// shared by all outputs.
//
// Cost: update O(F^2 + F O) (one symmetric matrix-vector product and one
// symmetric rank-1 update on the lower triangle of S); predict_mean O(F O);
// predict with variance O(F^2). None of them allocates except
// OnlineRegressor::predict() (its result vector). Not thread-safe, const calls
// included (they share a working buffer): one thread per instance.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "myoctl/core/archive.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"

namespace myoctl::reservoir {

struct BlrConfig {
  Index n_features = 1;     // F, >= 1
  Index n_outputs = 1;      // O, >= 1
  double prior_var = 1.0;   // s0^2, prior variance of each weight, > 0
  double noise_var = 1e-2;  // sigma^2, observation noise variance, > 0 (units of y^2)
  double forgetting = 1.0;  // lambda in (0, 1]; 1 = no forgetting; < 1 = regularised forgetting (above)
};

// Throws std::invalid_argument naming the first field out of range.
void validate(const BlrConfig& config);

class BayesianLinearRegression final : public OnlineRegressor {
 public:
  explicit BayesianLinearRegression(const BlrConfig& config);

  const BlrConfig& config() const { return config_; }
  Index n_features() const { return config_.n_features; }

  // OnlineRegressor: x = c (dim n_features), y (dim n_outputs).
  Index n_inputs() const override { return config_.n_features; }
  Index n_outputs() const override { return config_.n_outputs; }
  void update(const VectorRef& c, const VectorRef& y) override;
  // predict(c, mean) below.
  double predict_into(const VectorRef& c, Eigen::Ref<Vector> mean) override { return predict(c, mean); }
  void predict_mean_into(const VectorRef& c, Eigen::Ref<Vector> mean) override { predict_mean(c, mean); }
  using OnlineRegressor::predict;
  void save(const std::string& path) const override;
  std::string name() const override { return kRegistryName; }

  // Predict-then-learn: writes the prediction made before learning (y, c)
  // into prior_mean (dim n_outputs), returns its predictive variance, then
  // learns. Same cost as update(); does not allocate.
  double update(const VectorRef& c, const VectorRef& y, Eigen::Ref<Vector> prior_mean);
  // Predict-then-learn over the rows of C (T x n_features) and Y (T x
  // n_outputs), all or nothing (core/batch_update.h; copies the model once):
  // returns the prior means (T x n_outputs) and, when variances is non-null,
  // their variances (dim T). The OnlineRegressor form drops both.
  Matrix update_sequence(const MatrixRef& C, const MatrixRef& Y, Vector* variances);
  void update_sequence(const MatrixRef& C, const MatrixRef& Y) override { update_sequence(C, Y, nullptr); }
  // Mean into `mean` (dim n_outputs); returns the predictive variance.
  double predict(const VectorRef& c, Eigen::Ref<Vector> mean) const;
  // Mean only, O(F O).
  void predict_mean(const VectorRef& c, Eigen::Ref<Vector> mean) const;

  // Posterior mean of the weights M (n_features x n_outputs).
  const Matrix& weights() const { return M_; }
  // Posterior covariance S (n_features x n_features, symmetric; a copy).
  Matrix covariance() const;
  std::int64_t n_updates() const { return count_; }

  static std::unique_ptr<BayesianLinearRegression> load(const std::string& path);
  void write_entries(ArchiveWriter& w, const std::string& prefix) const;
  static std::unique_ptr<BayesianLinearRegression> read_entries(const ArchiveReader& r, const std::string& prefix,
                                                                const std::string& path);

  static constexpr const char* kRegistryName = "bayesian_linear_regression";
  static constexpr const char* kArchiveType = "BayesianLinearRegression";
  static constexpr std::uint32_t kArchiveVersion = 1;

  // The same operations on inputs already checked (size, finiteness) by the
  // caller (PCESN). update_unchecked = prepare_update + commit_update.
  // prepare_update computes the step for (c, y) into the working buffers and
  // throws std::invalid_argument if its result would not be finite, changing
  // nothing; commit_update applies it (never throws) and returns the prior
  // predictive variance; the prior mean stays in prior_mean() until the next
  // update. Between the two calls no other call may touch the model.
  double update_unchecked(const VectorRef& c, const VectorRef& y);
  // c_name: the argument blamed when c is too large (PCESN builds c from u).
  void prepare_update(const VectorRef& c, const VectorRef& y, const char* c_name = "c");
  double commit_update();
  const Vector& prior_mean() const { return prior_mean_; }
  double predict_unchecked(const VectorRef& c, Eigen::Ref<Vector> mean) const;
  void predict_mean_unchecked(const VectorRef& c, Eigen::Ref<Vector> mean) const;

 private:
  void check_features(const VectorRef& c) const;
  void add_prior_pseudo_observation();

  BlrConfig config_;
  Matrix M_;  // posterior mean (F x O)
  Matrix S_;  // posterior covariance (F x F); only the lower triangle is kept up to date
  std::int64_t count_ = 0;
  // Working buffers.
  double csc_ = 0.0;     // c^T S c of the prepared update
  double d_ = 1.0;       // lambda sigma^2 + c^T S c of the prepared update
  Vector k_;             // S c (dim F)
  Vector err_;           // y - M^T c (dim O)
  Vector prior_mean_;    // M^T c before the last update (dim O)
  mutable Vector sc_;    // S c in const predict (dim F)
};

}  // namespace myoctl::reservoir
