// Log marginal likelihood and the hyperparameter fit that maximises it.
//
// For data X (N×D), Y (N×M) and a kernel with log-hyperparameters θ:
//   log p(Y | X, θ) = Σ_m [ -½ y_mᵀ K_y⁻¹ y_m - ½ log|K_y| - ½ N log 2π ]
//   ∂/∂θ_p         = ½ tr((α αᵀ - M K_y⁻¹) ∂K_y/∂θ_p),   α = K_y⁻¹ Y
// (Rasmussen & Williams Eq. 5.8–5.9, summed over the M outputs that share the
// kernel, as scikit-learn sums them).
//
// fit_hyperparameters maximises it over θ inside box bounds with NLopt's
// LD_LBFGS and the analytic gradient: one start from kernel0's θ (clipped into
// the bounds), then `restarts` more from θ drawn uniformly in the bounds with
// the seeded RNG (scikit-learn's n_restarts_optimizer scheme). Deterministic
// for a given seed.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/gp/kernel.h"

namespace myoctl::gp {

// log p(Y | X, θ) for `kernel`; if `grad` is non-null it receives the
// gradient (dim P). O(N³) (plus O(N² D) for the gradient). Throws
// std::runtime_error if K_y is not positive definite, std::invalid_argument
// for bad shapes or non-finite data.
double log_marginal_likelihood(const Kernel& kernel, const MatrixRef& X, const MatrixRef& Y,
                               Vector* grad = nullptr);

struct HyperparameterFitConfig {
  // Random restarts after the start from kernel0, >= 0.
  int restarts = 3;
  // Seed of the restart points.
  std::uint64_t seed = 0;
  // Box bounds on the hyperparameters in natural units (not logs): dim 1
  // (the same bound for every hyperparameter) or dim P. Default 1e-5..1e5,
  // scikit-learn's default bounds.
  Vector lower = Vector::Constant(1, 1e-5);
  Vector upper = Vector::Constant(1, 1e5);
  // Objective evaluations per start, >= 1.
  int max_evaluations = 500;
  // Relative tolerance on the objective (NLopt ftol_rel), > 0.
  double ftol_rel = 1e-12;
};

struct HyperparameterFit {
  std::unique_ptr<Kernel> kernel;           // the best kernel found
  double log_marginal_likelihood = 0.0;     // its log marginal likelihood
  Index n_evaluations = 0;                  // over all starts
  std::vector<double> start_values;         // best value reached from each start
  std::vector<std::string> start_status;    // NLopt's result for each start
};

HyperparameterFit fit_hyperparameters(const MatrixRef& X, const MatrixRef& Y, const Kernel& kernel0,
                                      const HyperparameterFitConfig& settings = {});

}  // namespace myoctl::gp
