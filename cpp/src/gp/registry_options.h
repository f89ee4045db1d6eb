// Private to cpp/src/gp: the kernel options every GP model of the registry
// (core/online_regressor.h) takes.
#pragma once

#include <string>
#include <vector>

#include "myoctl/core/errors.h"
#include "myoctl/core/regressor_options.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp::detail {

// The kernel's option names followed by a model's own: its list of known
// options.
inline std::vector<std::string> with_kernel_options(std::vector<std::string> own) {
  own.insert(own.begin(), {"lengthscale", "lengthscales", "signal_var", "noise_var"});
  return own;
}

// An SE kernel: "lengthscales" (one per input) or the isotropic
// "lengthscale" (not both), "signal_var", "noise_var".
inline SEKernel se_kernel_from_options(Index n_inputs, const RegressorOptionReader& o) {
  Vector lengthscales = Vector::Constant(n_inputs, o.real("lengthscale", 1.0));
  if (const std::vector<double>* per_input = o.reals("lengthscales", static_cast<std::size_t>(n_inputs), true)) {
    if (o.has("lengthscale")) {
      throw_argument_error(o.model() + ": option 'lengthscales'", "give it or 'lengthscale', not both");
    }
    lengthscales = Eigen::Map<const Vector>(per_input->data(), n_inputs);
  }
  return SEKernel(lengthscales, o.real("signal_var", 1.0), o.real("noise_var", 0.01));
}

}  // namespace myoctl::gp::detail
