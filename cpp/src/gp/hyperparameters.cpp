#include "myoctl/gp/hyperparameters.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "myoctl/core/errors.h"
#include "myoctl/core/flush_subnormals.h"
#include "myoctl/core/math_constants.h"
#include "myoctl/core/rng.h"
#include "myoctl/gp/lbfgs.h"

namespace myoctl::gp {
namespace {

void check_data(const Kernel& kernel, const MatrixRef& X, const MatrixRef& Y) {
  check_at_least("X rows", X.rows(), 1);
  check_at_least("X columns", X.cols(), 1);
  if (kernel.n_inputs() > 0) check_shape("X", X, -1, kernel.n_inputs());
  check_shape("Y", Y, X.rows(), -1);
  check_at_least("Y columns", Y.cols(), 1);
  check_finite("X", X);
  check_finite("Y", Y);
}

// Either one bound for all P hyperparameters or one each, in natural units,
// finite and > 0; returned as logs (dim P).
Vector log_bounds(const std::string& name, const VectorRef& b, Index P) {
  if (b.size() != 1 && b.size() != P) {
    throw_argument_error(name, "wrong size: expected 1 or " + std::to_string(P) + ", got " + std::to_string(b.size()));
  }
  Vector out(P);
  for (Index p = 0; p < P; ++p) {
    const double v = b.size() == 1 ? b[0] : b[p];
    check_positive(name + "[" + std::to_string(p) + "]", v);
    out[p] = std::log(v);
  }
  return out;
}

}  // namespace

double log_marginal_likelihood(const Kernel& kernel, const MatrixRef& X, const MatrixRef& Y, Vector* grad) {
  check_data(kernel, X, Y);
  const FlushSubnormals flush;  // the gradient's products of tiny kernel values
  const Index n = X.rows(), m = Y.cols();
  const Matrix K = kernel.gram(X);
  Matrix Ky = K;
  Ky.diagonal().array() += kernel.noise_var();
  Eigen::LLT<Matrix> llt(Ky);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("log_marginal_likelihood: K + noise_var*I is not positive definite");
  }
  const Matrix alpha = llt.solve(Y);
  const Matrix& L = llt.matrixLLT();  // lower triangle holds L
  const double lml = -0.5 * Y.cwiseProduct(alpha).sum() -
                     static_cast<double>(m) * L.diagonal().array().log().sum() -
                     0.5 * static_cast<double>(n * m) * kLog2Pi;
  if (grad != nullptr) {
    // ∂/∂θ_p = ½ Σ_ij W_ij ∂(K_y)_ij/∂θ_p with W = α αᵀ - M K_y⁻¹.
    Matrix W = llt.solve(Matrix::Identity(n, n));
    W *= -static_cast<double>(m);
    W.noalias() += alpha * alpha.transpose();
    *grad = 0.5 * kernel.gram_grad_contract(X, K, W);
  }
  return lml;
}

HyperparameterFit fit_hyperparameters(const MatrixRef& X, const MatrixRef& Y, const Kernel& kernel0,
                                      const HyperparameterFitConfig& settings) {
  const FlushSubnormals flush;  // for every evaluation and NLopt's own arithmetic
  check_data(kernel0, X, Y);
  check_at_least("restarts", settings.restarts, 0);
  const Index P = kernel0.n_params();
  const Vector lo = log_bounds("lower", settings.lower, P);
  const Vector hi = log_bounds("upper", settings.upper, P);
  for (Index p = 0; p < P; ++p) {
    if (!(lo[p] <= hi[p])) throw_argument_error("lower", "must be <= upper (hyperparameter " + std::to_string(p) + ")");
  }

  // Minimise -log p(Y | X, θ). Where K_y is not positive definite the
  // objective is +1e300 with a zero gradient: L-BFGS backs off from there.
  const Objective objective = [&](const VectorRef& theta, Eigen::Ref<Vector> g) -> double {
    const std::unique_ptr<Kernel> k = kernel0.with_log_params(theta);
    Vector grad;
    double lml;
    try {
      lml = log_marginal_likelihood(*k, X, Y, &grad);
    } catch (const std::runtime_error&) {
      g.setZero();
      return 1e300;
    }
    if (!std::isfinite(lml) || !grad.allFinite()) {
      g.setZero();
      return 1e300;
    }
    g = -grad;
    return -lml;
  };

  LbfgsConfig ls;
  ls.max_evaluations = settings.max_evaluations;
  ls.ftol_rel = settings.ftol_rel;
  Rng rng(settings.seed);
  HyperparameterFit fit;
  fit.log_marginal_likelihood = -std::numeric_limits<double>::infinity();
  Vector best_theta;
  for (int s = 0; s <= settings.restarts; ++s) {
    Vector start(P);
    if (s == 0) {
      const Vector t0 = kernel0.log_params();
      for (Index p = 0; p < P; ++p) start[p] = std::isfinite(t0[p]) ? std::min(std::max(t0[p], lo[p]), hi[p]) : lo[p];
    } else {
      for (Index p = 0; p < P; ++p) start[p] = rng.uniform(lo[p], hi[p]);
    }
    const LbfgsResult r = minimize_lbfgs(objective, start, lo, hi, ls);
    fit.n_evaluations += r.n_evaluations;
    const double value = r.value >= 1e300 ? -std::numeric_limits<double>::infinity() : -r.value;
    fit.start_values.push_back(value);
    fit.start_status.push_back(r.status);
    if (value > fit.log_marginal_likelihood) {
      fit.log_marginal_likelihood = value;
      best_theta = r.x;
    }
  }
  if (best_theta.size() == 0) {
    throw std::runtime_error("fit_hyperparameters: K + noise_var*I was not positive definite at any point tried");
  }
  fit.kernel = kernel0.with_log_params(best_theta);
  return fit;
}

}  // namespace myoctl::gp
