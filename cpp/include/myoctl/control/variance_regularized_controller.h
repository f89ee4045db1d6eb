// Variance-regularised control (VRC; the pam_vrc paper, Büchler et al.,
// Eq. 17): every control step, choose the action u (e.g. the two desired
// pressures of an antagonistic PAM pair) that minimises the expected squared
// error of the next state under a learned probabilistic forward model,
//
//   E[e²](u) = Σ_i Q_ii [ (s_des,i − μ_i(x))² + c σ²_i(x) ],  x = [s; u],
//
// with μ, σ² the model's predictive mean and latent variance of output i
// at x (the state features s are fixed within the step). With c = 1 this is
// the expectation (s_des − μ)ᵀ Q (s_des − μ) + tr(Q Σ) of Eq. 17 for a
// diagonal Σ; c = 0 drops the variance term (a mean-model controller), and
// c > 1 keeps the state nearer the data the model knows. The paper writes
// Q_ii = c_i / σ_f^(i); here the weights Q and the variance factor c are
// separate settings (ours: the paper gives no values).
//
// The step is solved with a BoundedMinimizer (NLopt; the paper's LD_MMA by
// default) with the analytic gradient
//   ∂E/∂u = Σ_i Q_ii [ −2 (s_des,i − μ_i) ∂μ_i/∂u + c ∂σ²_i/∂u ],
// within [lower, upper], warm-started from the last action, with caps on
// evaluations and wall time. Every step's solver status is kept; capped and
// failed solves are counted (n_capped, n_failed), never hidden.
//
// Errors: a state or target of the wrong size or not finite raises
// std::invalid_argument naming it and leaves the controller unchanged; an
// exception from the model surfaces from step() with NLopt's status in its
// message, also leaving the last action unchanged.
//
// Allocation: step() allocates nothing itself; NLopt allocates its work
// arrays inside each solve (bounded_minimizer.h).
//
// Threading: not thread-safe (one step at a time); it owns its model.
#pragma once

#include <memory>
#include <string>

#include "myoctl/control/forward_model.h"
#include "myoctl/core/types.h"
#include "myoctl/gp/bounded_minimizer.h"

namespace myoctl::control {

struct VrcConfig {
  // The last n_actions inputs of the forward model are the action, >= 1.
  Index n_actions = 2;
  // Action bounds (dim n_actions, lower <= upper, finite): the paper caps the
  // desired pressures at 3 bar.
  Vector lower = Vector::Zero(2);
  Vector upper = Vector::Constant(2, 3.0);
  // Q_ii >= 0 per output (dim P); empty = all 1.
  Vector error_weights;
  // c >= 0: the weight of the variance term (1 = Eq. 17's expectation).
  double variance_weight = 1.0;
  // The solver (algorithm, caps, tolerances).
  gp::MinimizerConfig solver = default_solver();

  static gp::MinimizerConfig default_solver() {
    gp::MinimizerConfig s;
    s.algorithm = "LD_MMA";
    s.max_evaluations = 60;
    s.max_seconds = 0.02;  // a cap well inside a control period
    s.ftol_rel = 1e-9;
    s.xtol_rel = 1e-6;
    return s;
  }
};

// One step's outcome (owned by the controller, overwritten by the next step).
struct VrcStep {
  Vector action;              // the command (dim n_actions)
  double objective = 0.0;     // E[e²] at the action
  Vector mean, variance;      // the model's prediction of the next state at the action (dim P)
  std::string status;         // NLopt's result, e.g. "XTOL_REACHED", "MAXEVAL_REACHED"
  Index n_evaluations = 0;
  bool capped = false;        // stopped by the evaluation or time cap
  bool failed = false;        // NLopt reported a failure (e.g. ROUNDOFF_LIMITED); the best point is used
  double solve_seconds = 0.0;
};

class VarianceRegularizedController {
 public:
  // model: n_inputs() > n_actions. Throws std::invalid_argument naming the
  // bad setting (bounds, weights, solver).
  VarianceRegularizedController(std::unique_ptr<ForwardModel> model, const VrcConfig& config);
  VarianceRegularizedController(const VarianceRegularizedController&) = delete;
  VarianceRegularizedController& operator=(const VarianceRegularizedController&) = delete;

  Index n_state() const { return D_ - A_; }     // state features s (dim D - n_actions)
  Index n_actions() const { return A_; }
  Index n_outputs() const { return P_; }
  const VrcConfig& config() const { return config_; }
  const ForwardModel& model() const { return *model_; }

  // The action for state features `state` (dim n_state) and desired next
  // state `target` (dim n_outputs).
  const VrcStep& step(const VectorRef& state, const VectorRef& target);

  // E[e²] at (state, target, action) and its gradient with respect to the
  // action (dim n_actions): what step() minimises (tests, error surfaces).
  double objective(const VectorRef& state, const VectorRef& target, const VectorRef& action,
                   Eigen::Ref<Vector> grad);

  // The warm start of the next step (clipped into the bounds); initially the
  // middle of the bounds.
  const Vector& last_action() const { return u_; }
  void set_last_action(const VectorRef& action);

  Index n_steps() const { return n_steps_; }
  Index n_capped() const { return n_capped_; }
  Index n_failed() const { return n_failed_; }

 private:
  void check_state_target(const VectorRef& state, const VectorRef& target) const;
  std::string solve_error(const char* what) const;  // the model's error with NLopt's status
  double evaluate(const VectorRef& u, Eigen::Ref<Vector> grad);  // at x_ (state set), target_

  std::unique_ptr<ForwardModel> model_;
  VrcConfig config_;
  Index D_, A_, P_;
  gp::BoundedMinimizer minimizer_;
  gp::BoundedObjective objective_;  // calls evaluate()
  Vector q_;                        // error weights (dim P)
  Vector x_, target_, u_, u_work_;
  Vector mean_, var_;
  Matrix J_mean_, J_var_;
  VrcStep step_;
  Index n_steps_ = 0, n_capped_ = 0, n_failed_ = 0;
};

}  // namespace myoctl::control
