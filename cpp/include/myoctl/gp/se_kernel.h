// Squared-exponential kernel with automatic relevance determination (ARD):
//
//   k(x, z) = σ_f² exp(-½ Σ_d (x_d - z_d)² / l_d²)
//
// Eq. (4) of the tracking paper (Hartmann et al.) and Eq. (8) of the pam_vrc
// paper (Büchler et al.), plus observation noise σ_n² on the training
// diagonal. Log-hyperparameters, in this order (the order of scikit-learn's
// ConstantKernel(σ_f²) * RBF(l) + WhiteKernel(σ_n²) `theta`):
//   θ = [log σ_f², log l_1, ..., log l_D, log σ_n²]   (dim D + 2).
//
// A kernel value below the smallest normal double (2.2e-308) is returned as
// 0, not as the subnormal number exp() underflows to: subnormal arithmetic
// is slow (core/flush_subnormals.h), and such a value is hundreds of orders
// of magnitude below any term it is added to.
#pragma once

#include "myoctl/gp/kernel.h"

namespace myoctl::gp {

class SEKernel final : public Kernel {
 public:
  // lengthscales (dim D >= 1, each finite and > 0, in the units of the
  // inputs), signal_var σ_f² (> 0, in squared output units), noise_var σ_n²
  // (>= 0, squared output units).
  SEKernel(const VectorRef& lengthscales, double signal_var, double noise_var);

  const Vector& lengthscales() const { return lengthscales_; }
  double signal_var() const { return signal_var_; }

  std::unique_ptr<Kernel> clone() const override { return std::make_unique<SEKernel>(*this); }
  std::string type() const override { return "SEKernel"; }
  Index n_inputs() const override { return lengthscales_.size(); }
  Index n_params() const override { return lengthscales_.size() + 2; }
  Vector log_params() const override;
  Vector params() const override;
  std::vector<std::string> param_names() const override;
  std::unique_ptr<Kernel> with_log_params(const VectorRef& theta) const override;

 private:
  double eval_impl(const VectorRef& x, const VectorRef& z) const override;
  double self_impl(const VectorRef&) const override { return signal_var_; }
  void cross_impl(const VectorRef& x, const MatrixRef& X, Eigen::Ref<Vector> out) const override;
  void cross_grad_x_impl(const VectorRef& x, const MatrixRef& X, const VectorRef& k, Eigen::Ref<Matrix> J) const override;
  void self_grad_x_impl(const VectorRef&, Eigen::Ref<Vector> g) const override { g.setZero(); }
  void cross_grad_log_params_impl(const VectorRef& x, const MatrixRef& X, Eigen::Ref<Matrix> J) const override;
  Matrix gram_grad_log_param_impl(const MatrixRef& X, const MatrixRef& K, Index p) const override;
  Vector gram_grad_contract_impl(const MatrixRef& X, const MatrixRef& K, const MatrixRef& W) const override;

  Vector lengthscales_;  // l (dim D)
  Vector inv_l_;         // 1 / l
  Vector inv_l2_;        // 1 / l²
  double signal_var_;    // σ_f²
};

}  // namespace myoctl::gp
