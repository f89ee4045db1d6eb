#include "myoctl/gp/warmup_tuning.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "myoctl/core/errors.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/stream_evaluation.h"
#include "myoctl/core/warmup_tuned_regressor.h"
#include "myoctl/gp/hyperparameters.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/lwpr.h"
#include "registry_options.h"

namespace myoctl::gp {
namespace {

// Column standard deviations (population), a constant column 1.
Vector column_scales(const Matrix& A) {
  Vector s(A.cols());
  for (Index j = 0; j < A.cols(); ++j) {
    const double mean = A.col(j).mean();
    const double sd = std::sqrt((A.col(j).array() - mean).square().mean());
    // A column constant up to rounding (a joint at rest) has no scale of its own: 1.
    s[j] = sd > 1e-9 * std::max(1.0, std::abs(mean)) && std::isfinite(sd) ? sd : 1.0;
  }
  return s;
}

double mean_variance(const Matrix& Y) { return column_scales(Y).array().square().mean(); }

// An upper lengthscale bound (x the input's standard deviation) must be finite and above the lower one.
void check_max_lengthscale(const std::string& name, double max, const std::string& min_name, double min) {
  if (!(max > min) || !std::isfinite(max)) throw_argument_error(name, "must be finite and > " + min_name);
}

}  // namespace

double provisional_lengthscale(Index n_inputs) {
  check_at_least("n_inputs", n_inputs, 1);
  return std::sqrt(static_cast<double>(n_inputs));
}

RegressorOptions fit_se_kernel_options(const Matrix& X, const Matrix& Y, const KernelWarmupSettings& settings,
                                       const RegressorOptions& start) {
  check_at_least("X rows", X.rows(), 2);
  check_shape("Y", Y, X.rows(), -1);
  check_at_least("max_evaluations", settings.max_evaluations, 1);
  check_positive("min_lengthscale", settings.min_lengthscale);
  check_max_lengthscale("max_lengthscale", settings.max_lengthscale, "min_lengthscale", settings.min_lengthscale);
  const Index D = X.cols();
  const Vector scale = column_scales(X);
  const double var = mean_variance(Y);
  // The start: the data's scales, or the kernel options given (read as every factory reads them).
  const RegressorOptionReader given("SE kernel start", start, {"lengthscale", "lengthscales", "signal_var", "noise_var"});
  Vector lengthscales = 3.0 * scale;
  if (const std::vector<double>* per_input = given.reals("lengthscales", static_cast<std::size_t>(D), true)) {
    lengthscales = Eigen::Map<const Vector>(per_input->data(), D);
  } else if (given.has("lengthscale")) {
    lengthscales.setConstant(given.real("lengthscale", 1.0));
  }
  double signal = given.real("signal_var", var), noise = given.real("noise_var", 0.1 * var);

  HyperparameterFitConfig fit;
  fit.restarts = 0;
  fit.max_evaluations = settings.max_evaluations;
  fit.lower.resize(D + 2);
  fit.upper.resize(D + 2);
  // In the kernel's parameter order (se_kernel.h): signal variance, lengthscales, noise variance.
  fit.lower << 1e-3 * var, settings.min_lengthscale * scale, 1e-4 * var;
  fit.upper << 1e3 * var, settings.max_lengthscale * scale, 1e3 * var;
  // The start inside the bounds (a given start may lie outside).
  signal = std::clamp(signal, fit.lower[0], fit.upper[0]);
  lengthscales = lengthscales.cwiseMax(fit.lower.segment(1, D)).cwiseMin(fit.upper.segment(1, D));
  noise = std::clamp(noise, fit.lower[D + 1], fit.upper[D + 1]);
  const HyperparameterFit result = fit_hyperparameters(X, Y, SEKernel(lengthscales, signal, noise), fit);
  const auto& k = dynamic_cast<const SEKernel&>(*result.kernel);
  const Vector& l = k.lengthscales();
  return {{"lengthscales", std::vector<double>(l.data(), l.data() + l.size())},
          {"signal_var", k.signal_var()},
          {"noise_var", k.noise_var()}};
}

RegressorOptions choose_lwpr_init_d(const Matrix& X, const Matrix& Y, const RegressorOptions& given,
                                    const std::vector<double>& grid) {
  check_at_least("grid size", static_cast<long long>(grid.size()), 1);
  check_shape("Y", Y, X.rows(), -1);
  const Vector var = column_scales(Y).array().square();
  double best = grid.front(), best_nmse = std::numeric_limits<double>::infinity();
  for (double d : grid) {
    check_positive("grid entry", d);
    RegressorOptions o = given;
    o["hyperparameters"] = std::string("given");
    o["init_d"] = d;
    auto model = make_regressor(LWPR::kRegistryName, X.cols(), Y.cols(), o);
    const StreamEvaluation e = evaluate_stream(*model, X, Y, {});
    const double nmse = ((e.predictions - Y).array().square().colwise().mean().transpose() / var.array()).mean();
    if (nmse < best_nmse) {
      best_nmse = nmse;
      best = d;
    }
  }
  return {{"init_d", best}};
}

namespace detail {

std::unique_ptr<OnlineRegressor> warmup_if_asked(const std::string& model, Index n_inputs, Index n_outputs,
                                                 const RegressorOptions& o, TunedFamily family) {
  const bool kernel = family != TunedFamily::kLwpr;
  const std::vector<std::string> tuned =
      kernel ? std::vector<std::string>{"lengthscale", "lengthscales", "signal_var", "noise_var"}
             : std::vector<std::string>{"init_d"};
  RegressorOptions warm, rest;
  for (const auto& [key, value] : o) {
    (key == "hyperparameters" || key.rfind("warmup_", 0) == 0 ? warm : rest)[key] = value;
  }
  std::vector<std::string> known{"hyperparameters", "warmup_samples", "warmup_stride", "warmup_lag",
                                 "warmup_first_samples", "warmup_first_lag"};
  if (kernel) {
    known.insert(known.end(), {"warmup_evaluations", "warmup_min_lengthscale", "warmup_early_max_lengthscale"});
  }
  const RegressorOptionReader r(model, warm, known);
  const bool any_tuned = std::any_of(tuned.begin(), tuned.end(), [&](const std::string& k) { return o.count(k) > 0; });
  const bool warmup = r.choice(
      "hyperparameters",
      [](const std::string& where, const std::string& name) {
        if (name != "warmup" && name != "given") {
          throw_argument_error(where, "expected \"warmup\" or \"given\", got \"" + name + "\"");
        }
        return name == "warmup";
      },
      !any_tuned);
  if (!warmup) {
    for (const auto& [key, value] : warm) {
      if (key != "hyperparameters") {
        throw_argument_error(model + ": option '" + key + "'", "is for hyperparameters=\"warmup\" only");
      }
    }
    return nullptr;
  }
  WarmupTunedConfig c;
  c.model = model;
  c.n_inputs = n_inputs;
  c.n_outputs = n_outputs;
  c.given = rest;
  c.replaced = tuned;
  if (family == TunedFamily::kLwpr) {  // a fit of LWPR's metric costs O(W) (WarmupTunedConfig has the GP family's)
    c.first_samples = 100;
    c.first_lag = 100;
    c.warmup_samples = 400;
    c.stride = 5;
    c.lag = 500;
  }
  if (family == TunedFamily::kLocalSEKernel) {
    // A kernel fitted on the first 25 or 50 samples partitioned the local GPs poorly for as long as it was in use:
    // against the first early fit on 25 samples (lag 25), one on 100 (lag 50) lowered the local GPs' whole-stream
    // nMSE over the tuned learner's on 10 of 13 stream-seed pairs (tuning seeds 1-3 of the four simulated streams,
    // the UR10 stream), mean 1.29 -> 1.24 (the repeated-trajectory stream 1.48 -> 1.28); 200 (lag 100) was no better.
    c.first_samples = 100;
    c.first_lag = 50;
  }
  c.warmup_samples = r.integer("warmup_samples", c.warmup_samples, 1);
  c.stride = r.integer("warmup_stride", c.stride, 1);
  c.lag = r.integer("warmup_lag", c.lag, 0);
  c.first_samples = r.integer("warmup_first_samples", c.first_samples, 0);
  c.first_lag = r.integer("warmup_first_lag", c.first_lag, 0);
  WarmupTuner tuner;
  if (kernel) {
    if (c.warmup_samples < 2) throw_argument_error(model + ": option 'warmup_samples'", "must be >= 2 for a kernel fit");
    if (c.first_samples == 1) {
      throw_argument_error(model + ": option 'warmup_first_samples'", "must be 0 (none) or >= 2 for a kernel fit");
    }
    KernelWarmupSettings s;
    s.max_evaluations = static_cast<int>(r.integer("warmup_evaluations", s.max_evaluations, 1));
    s.min_lengthscale = r.real("warmup_min_lengthscale", s.min_lengthscale);
    check_positive(model + ": option 'warmup_min_lengthscale'", s.min_lengthscale);
    // The local GPs' early fits bound every lengthscale at 10 x the input's standard deviation: a fit on the first
    // few hundred samples of a trajectory pruned inputs that had not varied on their own yet (on tuning seed 1 of
    // the repeated-trajectory stream, the fit on 400 samples put 8 of 21 lengthscales at the 1000 x bound, among
    // them three the fit on 800 found relevant: 0.9-1.6), and the partition, which measures closeness with the
    // kernel, then merged regions those inputs tell apart. Bounded, the local GPs' whole-stream nMSE over the tuned
    // learner's fell on 7 of 10 tuning stream-seed pairs (seeds 1-5 of the repeated stream 1.30 -> 1.25 on average,
    // pick-and-place seeds 1-2 1.92 -> 1.47, rhythmic seed 1 1.30 -> 1.21, random seed 1 0.99 -> 1.00, UR10 seed 1
    // 0.88 -> 0.86; 3 x was worse than no bound on two, 30 x between). The windowed GP and SSGPR, which partition
    // nothing, keep the final fit's bound.
    const double early_max = r.real("warmup_early_max_lengthscale",
                                    family == TunedFamily::kLocalSEKernel ? 10.0 : s.max_lengthscale);
    check_max_lengthscale(model + ": option 'warmup_early_max_lengthscale'", early_max, "warmup_min_lengthscale",
                          s.min_lengthscale);
    RegressorOptions start;  // the kernel options given: the fit's start
    for (const std::string& key : tuned) {
      if (auto it = rest.find(key); it != rest.end()) start.insert(*it);
    }
    // An early fit has fewer rows than the final one's W (WarmupTunedConfig: early fits on 2^k W1 < W samples).
    tuner = [s, start, early_max, W = c.warmup_samples](const Matrix& X, const Matrix& Y) {
      KernelWarmupSettings fit_settings = s;
      if (X.rows() < W) fit_settings.max_lengthscale = early_max;
      return fit_se_kernel_options(X, Y, fit_settings, start);
    };
    if (!rest.count("lengthscale") && !rest.count("lengthscales")) {
      c.given["lengthscale"] = provisional_lengthscale(n_inputs);  // the provisional model's only: not the fit's start
    }
  } else {
    tuner = [given = rest](const Matrix& X, const Matrix& Y) { return choose_lwpr_init_d(X, Y, given); };
  }
  return std::make_unique<WarmupTunedRegressor>(std::move(c), std::move(tuner));
}

}  // namespace detail

}  // namespace myoctl::gp
