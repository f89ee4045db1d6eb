// A learned forward model for model-predictive control: the next state (or
// its change) predicted from an input x = [state features; action], with
// the predictive variance and both derivatives with respect to x.
//
// GpForwardModel is the pam_vrc paper's model: one exact GP per output, each
// with its own (ARD) kernel and hyperparameters, all on the same inputs.
//
// Threading: predict_with_grad writes the model's scratch (not thread-safe);
// one model per controller.
#pragma once

#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/gp/gaussian_process.h"

namespace myoctl::control {

class ForwardModel {
 public:
  virtual ~ForwardModel() = default;
  virtual Index n_inputs() const = 0;   // D
  virtual Index n_outputs() const = 0;  // P
  // At x (dim D, finite, unchecked here: the controller checks): the mean
  // (dim P), the latent variance of each output (dim P) and their Jacobians
  // (P×D each). No allocation. May throw (std::runtime_error).
  virtual void predict_with_grad(const VectorRef& x, Eigen::Ref<Vector> mean, Eigen::Ref<Vector> variance,
                                 Eigen::Ref<Matrix> J_mean_x, Eigen::Ref<Matrix> J_variance_x) = 0;
};

class GpForwardModel final : public ForwardModel {
 public:
  // gps: one fitted single-output GaussianProcess per output (>= 1), all
  // with the same input dimension. Copied. Throws std::invalid_argument
  // naming the offending index.
  explicit GpForwardModel(const std::vector<gp::GaussianProcess>& gps);

  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return static_cast<Index>(gps_.size()); }
  void predict_with_grad(const VectorRef& x, Eigen::Ref<Vector> mean, Eigen::Ref<Vector> variance,
                         Eigen::Ref<Matrix> J_mean_x, Eigen::Ref<Matrix> J_variance_x) override;

  const gp::GaussianProcess& gp(Index i) const { return gps_.at(static_cast<std::size_t>(i)); }

 private:
  std::vector<gp::GaussianProcess> gps_;
  std::vector<gp::GaussianProcess::Workspace> ws_;
  Index D_ = 0;
  Vector mean1_, jvar_;
  Matrix jmean_;
};

}  // namespace myoctl::control
