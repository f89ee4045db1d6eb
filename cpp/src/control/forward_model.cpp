#include "myoctl/control/forward_model.h"

#include <string>

#include "myoctl/core/errors.h"

namespace myoctl::control {

GpForwardModel::GpForwardModel(const std::vector<gp::GaussianProcess>& gps) : gps_(gps) {
  check_at_least("gps size", static_cast<Index>(gps_.size()), 1);
  D_ = gps_.front().fitted() ? gps_.front().n_inputs() : 0;
  for (std::size_t i = 0; i < gps_.size(); ++i) {
    const gp::GaussianProcess& g = gps_[i];
    const std::string name = "gps[" + std::to_string(i) + "]";
    if (!g.fitted()) throw_argument_error(name, "is not fitted");
    if (g.n_outputs() != 1) throw_argument_error(name, "must have one output, has " + std::to_string(g.n_outputs()));
    if (g.n_inputs() != D_) {
      throw_argument_error(name, "has " + std::to_string(g.n_inputs()) + " inputs, gps[0] has " + std::to_string(D_));
    }
    ws_.push_back(g.make_workspace());
  }
  mean1_.resize(1);
  jvar_.resize(D_);
  jmean_.resize(1, D_);
}

void GpForwardModel::predict_with_grad(const VectorRef& x, Eigen::Ref<Vector> mean, Eigen::Ref<Vector> variance,
                                       Eigen::Ref<Matrix> J_mean_x, Eigen::Ref<Matrix> J_variance_x) {
  for (std::size_t i = 0; i < gps_.size(); ++i) {
    const Index p = static_cast<Index>(i);
    variance[p] = gps_[i].predict_with_grad_into(x, mean1_, jmean_, jvar_, ws_[i]);
    mean[p] = mean1_[0];
    J_mean_x.row(p) = jmean_.row(0);
    J_variance_x.row(p) = jvar_.transpose();
  }
}

}  // namespace myoctl::control
