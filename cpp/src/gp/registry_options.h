// Private to cpp/src/gp: the kernel options every GP model of the registry
// (core/online_regressor.h) takes.
#pragma once

#include "myoctl/core/regressor_options.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp::detail {

// An isotropic SE kernel: "lengthscale", "signal_var", "noise_var".
inline SEKernel se_kernel_from_options(Index n_inputs, const RegressorOptionReader& o) {
  return SEKernel(Vector::Constant(n_inputs, o.real("lengthscale", 1.0)), o.real("signal_var", 1.0),
                  o.real("noise_var", 0.01));
}

}  // namespace myoctl::gp::detail
