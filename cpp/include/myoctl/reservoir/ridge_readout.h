// Batch ridge regression on collected states: the readout of the tracking
// paper's "no GP" ablation and the classic offline ESN readout.
//
// fit(X, Y) with X (N x F, one state per row) and Y (N x O) solves
//   W = argmin ||Yc - Xc W||^2 + ridge ||W||^2,   (Xc^T Xc + ridge I) W = Xc^T Yc
// where Xc, Yc are centred by their column means when fit_intercept (the
// intercept is then mean(Y) - mean(X) W and is not penalised) and are X, Y
// otherwise. Cost O(N F^2 + F^3) per fit; predict O(F O).
#pragma once

#include <cstdint>
#include <string>

#include "myoctl/core/archive.h"
#include "myoctl/core/types.h"

namespace myoctl::reservoir {

struct RidgeConfig {
  Index n_features = 1;       // F, >= 1
  Index n_outputs = 1;        // O, >= 1
  double ridge = 1e-6;        // Tikhonov weight, >= 0 (0 = least squares; needs X^T X non-singular)
  bool fit_intercept = true;  // learn an unpenalised constant per output
};

void validate(const RidgeConfig& config);

class RidgeReadout {
 public:
  explicit RidgeReadout(const RidgeConfig& config);

  const RidgeConfig& config() const { return config_; }
  Index n_features() const { return config_.n_features; }
  Index n_outputs() const { return config_.n_outputs; }
  bool fitted() const { return fitted_; }

  // Replaces the weights by the solution on X (N x F, N >= 1) and Y (N x O).
  // Throws std::invalid_argument for bad shapes or NaN/Inf and
  // std::runtime_error if the regularised normal matrix is singular.
  void fit(const MatrixRef& X, const MatrixRef& Y);

  // x W + intercept for one state x (dim F) into out (dim O); no allocation.
  // Before fit() both predicts throw StateError ("not fitted").
  void predict(const VectorRef& x, Eigen::Ref<Vector> out) const;
  // Row-wise for X (N x F) -> (N x O).
  Matrix predict(const MatrixRef& X) const;

  const Matrix& weights() const { return W_; }         // F x O (zero before fit)
  const Vector& intercept() const { return intercept_; }  // dim O (zero before fit)

  void save(const std::string& path) const;
  static RidgeReadout load(const std::string& path);

  static constexpr const char* kArchiveType = "RidgeReadout";
  static constexpr std::uint32_t kArchiveVersion = 1;

 private:
  RidgeConfig config_;
  Matrix W_;
  Vector intercept_;
  bool fitted_ = false;
  void check_fitted() const;
};

}  // namespace myoctl::reservoir
