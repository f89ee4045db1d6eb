#include "myoctl/gp/se_kernel.h"

#include <cmath>
#include <limits>

#include "myoctl/core/errors.h"

namespace myoctl::gp {
namespace {

constexpr double kSmallestNormal = std::numeric_limits<double>::min();

}  // namespace

SEKernel::SEKernel(const VectorRef& lengthscales, double signal_var, double noise_var)
    : Kernel(noise_var), lengthscales_(lengthscales), signal_var_(signal_var) {
  check_at_least("lengthscales", lengthscales.size(), 1);
  for (Index d = 0; d < lengthscales.size(); ++d) {
    check_positive("lengthscales[" + std::to_string(d) + "]", lengthscales[d]);
  }
  check_positive("signal_var", signal_var);
  inv_l_ = lengthscales_.cwiseInverse();
  inv_l2_ = inv_l_.cwiseAbs2();
}

Vector SEKernel::log_params() const {
  const Index D = n_inputs();
  Vector t(D + 2);
  t[0] = std::log(signal_var_);
  t.segment(1, D) = lengthscales_.array().log();
  t[D + 1] = noise_var() > 0.0 ? std::log(noise_var()) : -INFINITY;
  return t;
}

Vector SEKernel::params() const {
  const Index D = n_inputs();
  Vector t(D + 2);
  t[0] = signal_var_;
  t.segment(1, D) = lengthscales_;
  t[D + 1] = noise_var();
  return t;
}

std::vector<std::string> SEKernel::param_names() const {
  std::vector<std::string> names{"log_signal_var"};
  for (Index d = 0; d < n_inputs(); ++d) names.push_back("log_lengthscale_" + std::to_string(d));
  names.push_back("log_noise_var");
  return names;
}

std::unique_ptr<Kernel> SEKernel::with_log_params(const VectorRef& theta) const {
  check_size("theta", theta.size(), n_params());
  check_finite("theta", theta);
  const Index D = n_inputs();
  return std::make_unique<SEKernel>(theta.segment(1, D).array().exp().matrix(), std::exp(theta[0]),
                                    std::exp(theta[D + 1]));
}

double SEKernel::eval_impl(const VectorRef& x, const VectorRef& z) const {
  const double k = signal_var_ * std::exp(-0.5 * ((x - z).cwiseProduct(inv_l_)).squaredNorm());
  return k < kSmallestNormal ? 0.0 : k;
}

void SEKernel::cross_impl(const VectorRef& x, const MatrixRef& X, Eigen::Ref<Vector> out) const {
  // r²_i = Σ_d ((X_id - x_d)/l_d)², accumulated one input column at a time
  // (contiguous, vectorised), then out = σ_f² exp(-r²/2).
  out.setZero();
  for (Index d = 0; d < X.cols(); ++d) {
    out.array() += ((X.col(d).array() - x[d]) * inv_l_[d]).square();
  }
  out = signal_var_ * (-0.5 * out.array()).exp();
  out = (out.array() < kSmallestNormal).select(0.0, out);  // no subnormal values (se_kernel.h)
}

void SEKernel::cross_grad_x_impl(const VectorRef& x, const MatrixRef& X, const VectorRef& k, Eigen::Ref<Matrix> J) const {
  // ∂k(x, X_i)/∂x_d = k_i (X_id - x_d) / l_d².
  for (Index d = 0; d < X.cols(); ++d) {
    J.col(d) = (k.array() * (X.col(d).array() - x[d]) * inv_l2_[d]).matrix();
  }
}

void SEKernel::cross_grad_log_params_impl(const VectorRef& x, const MatrixRef& X, Eigen::Ref<Matrix> J) const {
  const Index D = n_inputs();
  Eigen::Ref<Vector> k = J.col(0);  // ∂k/∂log σ_f² = k
  cross(x, X, k);
  for (Index d = 0; d < D; ++d) {  // ∂k/∂log l_d = k (x_d - X_id)² / l_d²
    J.col(1 + d) = (J.col(0).array() * ((X.col(d).array() - x[d]) * inv_l_[d]).square()).matrix();
  }
  J.col(D + 1).setZero();
}

Matrix SEKernel::gram_grad_log_param_impl(const MatrixRef& X, const MatrixRef& K, Index p) const {
  const Index D = n_inputs();
  const Index n = X.rows();
  if (p < 0 || p > D + 1) throw_argument_error("p", "must be in [0, " + std::to_string(D + 1) + "]");
  if (p == 0) return K;
  if (p == D + 1) return noise_var() * Matrix::Identity(n, n);
  const Index d = p - 1;
  Matrix dK(n, n);
  for (Index j = 0; j < n; ++j) {
    dK.col(j) = (K.col(j).array() * ((X.col(d).array() - X(j, d)) * inv_l_[d]).square()).matrix();
  }
  return dK;
}

Vector SEKernel::gram_grad_contract_impl(const MatrixRef& X, const MatrixRef& K, const MatrixRef& W) const {
  const Index D = n_inputs();
  const Index n = X.rows();
  Vector g = Vector::Zero(D + 2);
  Vector b(n);
  for (Index j = 0; j < n; ++j) {
    b = W.col(j).cwiseProduct(K.col(j));  // (W ∘ K)_{:, j}
    g[0] += b.sum();
    for (Index d = 0; d < D; ++d) {
      g[1 + d] += (b.array() * ((X.col(d).array() - X(j, d)) * inv_l_[d]).square()).sum();
    }
  }
  g[D + 1] = noise_var() * W.trace();
  return g;
}

}  // namespace myoctl::gp
