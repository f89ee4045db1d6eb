#include "myoctl/reservoir/ridge_readout.h"

#include <stdexcept>

#include <Eigen/Cholesky>

#include "myoctl/core/errors.h"

namespace myoctl::reservoir {

void validate(const RidgeConfig& c) {
  check_at_least("n_features", c.n_features, 1);
  check_at_least("n_outputs", c.n_outputs, 1);
  check_non_negative("ridge", c.ridge);
}

RidgeReadout::RidgeReadout(const RidgeConfig& config) : config_(config) {
  validate(config_);
  W_ = Matrix::Zero(config_.n_features, config_.n_outputs);
  intercept_ = Vector::Zero(config_.n_outputs);
}

void RidgeReadout::fit(const MatrixRef& X, const MatrixRef& Y) {
  check_shape("X", X, -1, config_.n_features);
  check_shape("Y", Y, X.rows(), config_.n_outputs);
  check_at_least("X rows", X.rows(), 1);
  check_finite("X", X);
  check_finite("Y", Y);
  const Index F = config_.n_features;
  Vector x_mean = Vector::Zero(F);
  Vector y_mean = Vector::Zero(config_.n_outputs);
  if (config_.fit_intercept) {
    x_mean = X.colwise().mean().transpose();
    y_mean = Y.colwise().mean().transpose();
  }
  const Matrix Xc = X.rowwise() - x_mean.transpose();
  const Matrix Yc = Y.rowwise() - y_mean.transpose();
  Matrix A = Matrix::Zero(F, F);
  A.selfadjointView<Eigen::Lower>().rankUpdate(Xc.transpose());
  A.diagonal().array() += config_.ridge;
  const Eigen::LLT<Matrix, Eigen::Lower> llt(A);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("RidgeReadout: X^T X + ridge I is not positive definite (use ridge > 0)");
  }
  Matrix W = llt.solve(Xc.transpose() * Yc);
  if (!W.allFinite()) throw std::runtime_error("RidgeReadout: the solution is not finite (use a larger ridge)");
  W_ = std::move(W);
  intercept_ = y_mean - W_.transpose() * x_mean;
  fitted_ = true;
}

void RidgeReadout::check_fitted() const {
  // Before fit() the weights are zero placeholders: a prediction from them
  // would be a silent, wrong zero.
  if (!fitted_) throw StateError("RidgeReadout: not fitted: call fit() before predict()");
}

void RidgeReadout::predict(const VectorRef& x, Eigen::Ref<Vector> out) const {
  check_fitted();
  check_size("x", x.size(), config_.n_features);
  check_size("out", out.size(), config_.n_outputs);
  check_finite("x", x);
  out = intercept_;
  out.noalias() += W_.transpose() * x;
}

Matrix RidgeReadout::predict(const MatrixRef& X) const {
  check_fitted();
  check_shape("X", X, -1, config_.n_features);
  check_finite("X", X);
  Matrix out = X * W_;
  out.rowwise() += intercept_.transpose();
  return out;
}

void RidgeReadout::save(const std::string& path) const {
  ArchiveWriter w(kArchiveType, kArchiveVersion);
  w.put("n_features", static_cast<std::int64_t>(config_.n_features));
  w.put("n_outputs", static_cast<std::int64_t>(config_.n_outputs));
  w.put("ridge", config_.ridge);
  w.put("fit_intercept", static_cast<std::int64_t>(config_.fit_intercept ? 1 : 0));
  w.put("fitted", static_cast<std::int64_t>(fitted_ ? 1 : 0));
  w.put("W", W_);
  w.put("intercept", intercept_);
  w.save(path);
}

RidgeReadout RidgeReadout::load(const std::string& path) {
  ArchiveReader r(path, kArchiveType, kArchiveVersion);
  RidgeConfig c;
  c.n_features = r.get_int("n_features", 1, kMaxArchivedCount);
  c.n_outputs = r.get_int("n_outputs", 1, kMaxArchivedCount);
  c.ridge = r.get_double("ridge", 0.0, kMaxFinite);
  c.fit_intercept = r.get_bool("fit_intercept");
  // The weights first: their entry bounds the sizes the constructor allocates.
  Matrix W = r.get_matrix("W", c.n_features, c.n_outputs);
  Vector intercept = r.get_vector("intercept", c.n_outputs);
  RidgeReadout model = r.construct("RidgeReadout", [&] { return RidgeReadout(c); });
  model.W_ = std::move(W);
  model.intercept_ = std::move(intercept);
  model.fitted_ = r.get_bool("fitted");
  return model;
}

}  // namespace myoctl::reservoir
