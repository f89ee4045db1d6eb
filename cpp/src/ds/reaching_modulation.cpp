#include "myoctl/ds/reaching_modulation.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "myoctl/core/errors.h"

namespace myoctl::ds {

void validate(const ReachingModulationConfig& c) {
  check_in_range("alpha", c.alpha, 0.0, 1.0);
  check_positive("alpha", c.alpha);
  check_positive("beta", c.beta);
  check_in_range("alpha_gamma", c.alpha_gamma, 0.0, 1.0);
  check_positive("alpha_gamma", c.alpha_gamma);
  check_in_range("gamma0", c.gamma0, 0.0, 1.0);
  check_in_range("min_joint_weight", c.min_joint_weight, 0.0, 1.0);
  check_positive("min_joint_weight", c.min_joint_weight);
}

ReachingModulation::ReachingModulation(const Vector& joint_weight, const Vector& task_weight,
                                       const ReachingModulationConfig& config)
    : config_(config),
      joint_weight_(joint_weight),
      task_weight_(task_weight),
      // Sized here, not move-assigned in the body: Eigen's LLT(Index) leaves
      // its info field unset until compute(), and moving that unset enum is
      // undefined behaviour (UBSan: "not a valid value for type
      // 'ComputationInfo'", make test-sanitize).
      llt_(joint_weight.size()) {
  validate(config_);
  check_at_least("joint_weight size", joint_weight.size(), 1);
  check_at_least("task_weight size", task_weight.size(), 1);
  check_finite("joint_weight", joint_weight);
  check_finite("task_weight", task_weight);
  if (!(joint_weight.minCoeff() > 0.0)) throw_argument_error("joint_weight", "every weight must be > 0");
  if (!(task_weight.minCoeff() > 0.0)) throw_argument_error("task_weight", "every weight must be > 0");
  const Index n = n_joints(), m = n_task();
  spring_ = Vector::Zero(n);
  rhs_.resize(n);
  weighted_task_.resize(m);
  normal_.resize(n, n);
  weighted_jacobian_.resize(m, n);
  reset();
}

void ReachingModulation::reset() {
  gamma_ = config_.gamma0;
  gamma_d_ = 0.0;
}

void ReachingModulation::step(const VectorRef& theta, const VectorRef& theta_d, const VectorRef& theta_goal,
                              const VectorRef& x_d_model, const MatrixRef& J_x_theta, Eigen::Ref<Vector> out) {
  const Index n = n_joints(), m = n_task();
  check_size("theta", theta.size(), n);
  check_size("theta_d", theta_d.size(), n);
  check_size("theta_goal", theta_goal.size(), n);
  check_size("x_d_model", x_d_model.size(), m);
  check_shape("J_x_theta", J_x_theta, m, n);
  check_size("out", out.size(), n);
  check_finite("theta", theta);
  check_finite("theta_d", theta_d);
  check_finite("theta_goal", theta_goal);
  check_finite("x_d_model", x_d_model);
  check_finite("J_x_theta", J_x_theta);

  // Eq. 5, one step.
  spring_ = theta_d + config_.alpha * (config_.beta * (theta_goal - theta) - theta_d);
  // Eqs. 9-12: the normal equations of the weighted least-squares blend.
  const double wx = std::max(gamma_, 0.0), wt = std::max(1.0 - gamma_, config_.min_joint_weight);
  weighted_jacobian_ = (wx * task_weight_).asDiagonal() * J_x_theta;  // W_x J
  normal_.noalias() = J_x_theta.transpose() * weighted_jacobian_;
  normal_.diagonal() += wt * joint_weight_;
  weighted_task_ = (wx * task_weight_).cwiseProduct(x_d_model);
  rhs_ = (wt * joint_weight_).cwiseProduct(spring_);
  rhs_.noalias() += J_x_theta.transpose() * weighted_task_;
  llt_.compute(normal_);
  if (llt_.info() != Eigen::Success) {
    throw std::runtime_error("ReachingModulation::step: the blend's normal matrix is not positive definite");
  }
  out = llt_.solve(rhs_);
  if (!out.allFinite()) throw_argument_error("J_x_theta", "the blended step is not finite (values too large)");
  // Eq. 6, one step.
  const double gamma_dd = config_.alpha_gamma * (-gamma_d_ - 0.25 * config_.alpha_gamma * gamma_);
  gamma_d_ += gamma_dd;
  gamma_ += gamma_d_;
}

}  // namespace myoctl::ds
