// Private to cpp/src/gp: the kernel options every GP model of the registry
// (core/online_regressor.h) takes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/online_regressor.h"

#include "myoctl/core/errors.h"
#include "myoctl/core/regressor_options.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp::detail {

// The kernel's option names followed by a model's own: its list of known
// options.
inline std::vector<std::string> with_kernel_options(std::vector<std::string> own) {
  own.insert(own.begin(), {"hyperparameters", "lengthscale", "lengthscales", "signal_var", "noise_var"});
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

// What a model's warm-up tunes (gp/warmup_tuning.h): an SE kernel, an SE
// kernel that also partitions the inputs into local models (LocalGPSet: its
// first early fit waits for more samples), or LWPR's metric.
enum class TunedFamily { kSEKernel, kLocalSEKernel, kLwpr };

// The registry's warm-up (gp/warmup_tuning.h): a WarmupTunedRegressor of
// `model` when its options ask for one (hyperparameters="warmup", the default
// when none of the family's tuned options is given), else nullptr: the
// factory then builds the model itself (and accepts "hyperparameters").
std::unique_ptr<OnlineRegressor> warmup_if_asked(const std::string& model, Index n_inputs, Index n_outputs,
                                                 const RegressorOptions& options, TunedFamily family);

}  // namespace myoctl::gp::detail
