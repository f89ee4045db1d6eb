#include "myoctl/core/stream_evaluation.h"

#include <chrono>
#include <stdexcept>

#include "myoctl/core/batch_update.h"
#include "myoctl/core/errors.h"

namespace myoctl {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

StreamEvaluation evaluate_stream(OnlineRegressor& model, const MatrixRef& X, const MatrixRef& Y,
                                 const StreamEvaluationConfig& config) {
  check_shape("X", X, -1, model.n_inputs());
  check_finite("X", X);
  const Index T = X.rows();
  if (config.learn || Y.rows() != 0) {
    check_shape("Y", Y, T, model.n_outputs());
    check_finite("Y", Y);
  }

  StreamEvaluation out;
  out.predictions.resize(T, model.n_outputs());
  if (config.with_variance) out.variances.resize(T);
  out.predict_seconds.resize(static_cast<std::size_t>(T));
  if (config.learn) out.update_seconds.resize(static_cast<std::size_t>(T));
  Vector x(model.n_inputs()), y(model.n_outputs()), mean(model.n_outputs());

  learn_rows_all_or_nothing(
      T,
      [&](Index t) {
        const auto k = static_cast<std::size_t>(t);
        x = X.row(t).transpose();
        const Clock::time_point t0 = Clock::now();
        if (config.with_variance) {
          out.variances[t] = model.predict_into(x, mean);
        } else {
          model.predict_mean_into(x, mean);
        }
        const Clock::time_point t1 = Clock::now();
        out.predict_seconds[k] = seconds_between(t0, t1);
        out.predictions.row(t) = mean.transpose();
        if (!config.learn) return;
        y = Y.row(t).transpose();
        const Clock::time_point t2 = Clock::now();
        model.update(x, y);
        out.update_seconds[k] = seconds_between(t2, Clock::now());
      },
      [] { return false; });
  return out;
}

}  // namespace myoctl
