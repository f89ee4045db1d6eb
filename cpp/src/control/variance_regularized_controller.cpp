#include "myoctl/control/variance_regularized_controller.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "myoctl/core/errors.h"

namespace myoctl::control {
namespace {

const VrcConfig& validated(const VrcConfig& c, const ForwardModel* model) {
  if (model == nullptr) throw_argument_error("model", "must not be null");
  check_at_least("n_actions", c.n_actions, 1);
  if (model->n_inputs() <= c.n_actions) {
    throw_argument_error("n_actions", "must be below the model's " + std::to_string(model->n_inputs()) +
                                          " inputs (the state features come first)");
  }
  check_size("lower", c.lower.size(), c.n_actions);
  check_size("upper", c.upper.size(), c.n_actions);
  check_finite("lower", c.lower);
  check_finite("upper", c.upper);
  if (c.error_weights.size() > 0) {
    check_size("error_weights", c.error_weights.size(), model->n_outputs());
    check_finite("error_weights", c.error_weights);
    if ((c.error_weights.array() < 0.0).any()) throw_argument_error("error_weights", "must be >= 0");
  }
  check_non_negative("variance_weight", c.variance_weight);
  return c;
}

}  // namespace

VarianceRegularizedController::VarianceRegularizedController(std::unique_ptr<ForwardModel> model,
                                                             const VrcConfig& config)
    : model_(std::move(model)),
      config_(validated(config, model_.get())),
      D_(model_->n_inputs()),
      A_(config_.n_actions),
      P_(model_->n_outputs()),
      minimizer_(config_.lower, config_.upper, config_.solver) {
  q_ = config_.error_weights.size() > 0 ? config_.error_weights : Vector::Ones(P_);
  x_ = Vector::Zero(D_);
  target_ = Vector::Zero(P_);
  u_ = 0.5 * (config_.lower + config_.upper);
  u_work_ = u_;
  mean_.resize(P_);
  var_.resize(P_);
  J_mean_.resize(P_, D_);
  J_var_.resize(P_, D_);
  step_.action = u_;
  step_.mean = Vector::Zero(P_);
  step_.variance = Vector::Zero(P_);
  step_.status.reserve(32);
  objective_ = [this](const VectorRef& u, Eigen::Ref<Vector> grad) { return evaluate(u, grad); };
}

void VarianceRegularizedController::check_state_target(const VectorRef& state, const VectorRef& target) const {
  check_size("state", state.size(), D_ - A_);
  check_size("target", target.size(), P_);
  check_finite("state", state);
  check_finite("target", target);
}

double VarianceRegularizedController::evaluate(const VectorRef& u, Eigen::Ref<Vector> grad) {
  x_.tail(A_) = u;
  model_->predict_with_grad(x_, mean_, var_, J_mean_, J_var_);
  const double c = config_.variance_weight;
  double value = 0.0;
  if (grad.size() > 0) grad.setZero();
  for (Index i = 0; i < P_; ++i) {
    const double e = target_[i] - mean_[i];
    value += q_[i] * (e * e + c * var_[i]);
    if (grad.size() > 0) grad.noalias() += q_[i] * (-2.0 * e * J_mean_.row(i).tail(A_) + c * J_var_.row(i).tail(A_)).transpose();
  }
  return value;
}

double VarianceRegularizedController::objective(const VectorRef& state, const VectorRef& target,
                                                const VectorRef& action, Eigen::Ref<Vector> grad) {
  check_state_target(state, target);
  check_size("action", action.size(), A_);
  check_finite("action", action);
  check_size("grad", grad.size(), A_);
  x_.head(D_ - A_) = state;
  target_ = target;
  return evaluate(action, grad);
}

void VarianceRegularizedController::set_last_action(const VectorRef& action) {
  check_size("action", action.size(), A_);
  check_finite("action", action);
  u_ = action.cwiseMax(config_.lower).cwiseMin(config_.upper);
}

std::string VarianceRegularizedController::solve_error(const char* what) const {
  return "VarianceRegularizedController.step: NLopt " + minimizer_.last_status() + " (" + config_.solver.algorithm +
         "): the forward model threw: " + what;
}

const VrcStep& VarianceRegularizedController::step(const VectorRef& state, const VectorRef& target) {
  check_state_target(state, target);
  x_.head(D_ - A_) = state;
  target_ = target;
  u_work_ = u_;  // warm start; u_ changes only when the solve returns
  gp::MinimizeResult r;
  try {
    r = minimizer_.minimize(objective_, u_work_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(solve_error(e.what()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(solve_error(e.what()));
  }
  u_ = u_work_;
  ++n_steps_;
  if (r.capped) ++n_capped_;
  if (r.failed) ++n_failed_;
  // The prediction at the chosen action (the minimiser's last call may have
  // been elsewhere).
  x_.tail(A_) = u_;
  model_->predict_with_grad(x_, mean_, var_, J_mean_, J_var_);
  step_.action = u_;
  step_.objective = r.value;
  step_.mean = mean_;
  step_.variance = var_;
  step_.status = r.status;
  step_.n_evaluations = r.n_evaluations;
  step_.capped = r.capped;
  step_.failed = r.failed;
  step_.solve_seconds = r.seconds;
  return step_;
}

}  // namespace myoctl::control
