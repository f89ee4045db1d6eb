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
// after the samples (rows of C, Y) seen so far; lambda < 1 discounts a sample
// seen j updates ago by lambda^j (prior included), so the model tracks a
// drifting target (effective memory ~ 1 / (1 - lambda) samples). With lambda
// < 1 and features that do not excite every direction S grows in the unexcited
// directions ("covariance wind-up"): keep lambda close to 1.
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
  double forgetting = 1.0;  // lambda in (0, 1]; 1 = no forgetting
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
  using OnlineRegressor::predict;
  void save(const std::string& path) const override;
  std::string name() const override { return kRegistryName; }

  // Predict-then-learn: writes the prediction made before learning (y, c)
  // into prior_mean (dim n_outputs), returns its predictive variance, then
  // learns. Same cost as update(); does not allocate.
  double update(const VectorRef& c, const VectorRef& y, Eigen::Ref<Vector> prior_mean);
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

  // The same operations on inputs already checked by the caller (PCESN).
  // update_unchecked returns the prior predictive variance and leaves the
  // prior mean in prior_mean() until the next update.
  double update_unchecked(const VectorRef& c, const VectorRef& y);
  const Vector& prior_mean() const { return prior_mean_; }
  double predict_unchecked(const VectorRef& c, Eigen::Ref<Vector> mean) const;
  void predict_mean_unchecked(const VectorRef& c, Eigen::Ref<Vector> mean) const;

 private:
  void check_features(const VectorRef& c) const;

  BlrConfig config_;
  Matrix M_;  // posterior mean (F x O)
  Matrix S_;  // posterior covariance (F x F); only the lower triangle is kept up to date
  std::int64_t count_ = 0;
  // Working buffers.
  Vector k_;             // S c (dim F)
  Vector err_;           // y - M^T c (dim O)
  Vector prior_mean_;    // M^T c before the last update (dim O)
  mutable Vector sc_;    // S c in const predict (dim F)
};

}  // namespace myoctl::reservoir
