#include "myoctl/core/warmup_tuned_regressor.h"

#include <algorithm>
#include <exception>
#include <utility>

#include "myoctl/core/errors.h"
#include "myoctl/core/timer.h"

namespace myoctl {
namespace {

// The learner's options with the tuning switched off (so that the factory
// builds the learner itself, not another warm-up).
RegressorOptions as_given(RegressorOptions options) {
  options["hyperparameters"] = std::string("given");
  return options;
}

constexpr Index kMaxKept = Index{1} << 32;

}  // namespace

std::string to_string(WarmupTunedRegressor::Phase phase) {
  switch (phase) {
    case WarmupTunedRegressor::Phase::kWarmingUp: return "warming up";
    case WarmupTunedRegressor::Phase::kTuning: return "tuning";
    case WarmupTunedRegressor::Phase::kTuned: return "tuned";
    case WarmupTunedRegressor::Phase::kFailed: return "failed";
  }
  return "?";
}

WarmupTunedRegressor::WarmupTunedRegressor(WarmupTunedConfig config, WarmupTuner tuner)
    : config_(std::move(config)), tuner_(std::move(tuner)) {
  const std::string& m = config_.model;
  check_at_least("n_inputs", config_.n_inputs, 1);
  check_at_least("n_outputs", config_.n_outputs, 1);
  check_at_least(m + ": option 'warmup_samples'", config_.warmup_samples, 1);
  check_at_least(m + ": option 'warmup_stride'", config_.stride, 1);
  check_at_least(m + ": option 'warmup_lag'", config_.lag, 0);
  check_at_least(m + ": option 'warmup_first_samples'", config_.first_samples, 0);
  check_at_least(m + ": option 'warmup_first_lag'", config_.first_lag, 0);
  if (config_.warmup_samples > kMaxKept / config_.stride || config_.lag > kMaxKept || config_.first_lag > kMaxKept) {
    throw_argument_error(m + ": options 'warmup_samples' x 'warmup_stride' + 'warmup_lag' (or 'warmup_first_lag')",
                         "too many samples to keep");
  }
  if (!tuner_) throw_argument_error("tuner", "must be callable");
  model_ = make_regressor(m, config_.n_inputs, config_.n_outputs, as_given(config_.given));
  current_ = model_.get();
  kept_X_.resize(final_trigger() + config_.lag, config_.n_inputs);
  kept_Y_.resize(final_trigger() + config_.lag, config_.n_outputs);
  last_x_.resize(config_.n_inputs);
  // An early fit fits fewer points than the final one.
  if (config_.first_samples > 0 && config_.first_samples < config_.warmup_samples) {
    next_early_ = config_.first_samples;
    next_early_lag_ = config_.first_lag;
  }
}

WarmupTunedRegressor::~WarmupTunedRegressor() { stop_worker(); }

void WarmupTunedRegressor::stop_worker() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void WarmupTunedRegressor::update(const VectorRef& x, const VectorRef& y) {
  check_size("x", x.size(), config_.n_inputs);
  check_size("y", y.size(), config_.n_outputs);
  check_finite("x", x);
  check_finite("y", y);
  if (swap_at_ == n_updates_) swap_in_tuned();
  current_->update(x, y);
  if (phase_ == Phase::kWarmingUp) {  // the final fit not started: repeats of x are not kept
    const bool repeat = n_updates_ > 0 && x == last_x_;
    last_x_ = x;
    if (!repeat) keep(x, y);
  } else if (phase_ == Phase::kTuning) {  // the final fit's lag: every sample is kept
    keep(x, y);
  }
  ++n_updates_;
  if (swap_at_ >= 0) return;  // a worker is in flight
  if (phase_ == Phase::kWarmingUp && n_kept_ >= final_trigger()) {
    next_early_ = 0;  // the final fit supersedes any early one not started
    phase_ = Phase::kTuning;
    start_worker(config_.warmup_samples, config_.stride, config_.lag);
  } else if (next_early_ > 0 && n_kept_ >= next_early_) {
    start_worker(next_early_, 1, next_early_lag_);
    next_early_ = 2 * next_early_ < config_.warmup_samples ? 2 * next_early_ : 0;  // < W <= 2^32: no overflow
    next_early_lag_ = std::min(2 * next_early_lag_, kMaxKept);
  }
}

void WarmupTunedRegressor::keep(const VectorRef& x, const VectorRef& y) {
  // Full only while an early fit's lag outlasts the warm-up: those samples are not kept (nor replayed).
  if (n_kept_ == kept_X_.rows()) return;
  kept_X_.row(n_kept_) = x.transpose();
  kept_Y_.row(n_kept_) = y.transpose();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++n_kept_;  // publishes the row: a worker reads rows below the count it saw under the lock
  }
  changed_.notify_one();
}

void WarmupTunedRegressor::start_worker(Index points, Index stride, Index lag) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = false;
  }
  swap_at_ = n_updates_ + lag;
  worker_ = std::thread([this, points, stride] { work(points, stride); });
}

void WarmupTunedRegressor::work(Index points, Index stride) {
  WorkerResult r;
  try {
    // Rows below points x stride were kept before the thread started.
    Matrix fit_X(points, config_.n_inputs), fit_Y(points, config_.n_outputs);
    for (Index i = 0; i < points; ++i) {
      fit_X.row(i) = kept_X_.row(i * stride);
      fit_Y.row(i) = kept_Y_.row(i * stride);
    }
    const Timer timer;
    r.options = tuner_(fit_X, fit_Y);
    r.seconds = timer.seconds();
    RegressorOptions options = config_.given;
    for (const std::string& key : config_.replaced) options.erase(key);
    for (const auto& [key, value] : r.options) options[key] = value;
    r.model = make_regressor(config_.model, config_.n_inputs, config_.n_outputs, as_given(std::move(options)));
    Vector x(config_.n_inputs), y(config_.n_outputs);
    Index replayed = 0;
    for (;;) {
      Index available;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return stop_ || closed_ || n_kept_ > replayed; });
        if (stop_) return;
        available = n_kept_;
        if (available == replayed && closed_) break;
      }
      for (; replayed < available; ++replayed) {
        x = kept_X_.row(replayed).transpose();
        y = kept_Y_.row(replayed).transpose();
        r.model->update(x, y);
      }
    }
  } catch (const std::exception& e) {
    r.model.reset();
    r.error = e.what();
  }
  result_ = std::move(r);
}

void WarmupTunedRegressor::swap_in_tuned() {
  const Timer timer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
  worker_.join();
  wait_seconds_ += timer.seconds();
  tuning_seconds_ += result_.seconds;
  swap_at_ = -1;
  const bool final = phase_ == Phase::kTuning;  // an early fit swaps while still warming up
  const bool tuned = result_.model != nullptr;
  if (tuned) {
    model_ = std::move(result_.model);
    current_ = model_.get();
    tuned_options_ = std::move(result_.options);
    ++stage_;
  } else {
    tuning_error_ = std::move(result_.error);
  }
  result_ = WorkerResult{};
  if (final) {
    phase_ = tuned ? Phase::kTuned : Phase::kFailed;
    kept_X_.resize(0, config_.n_inputs);  // nothing more is kept
    kept_Y_.resize(0, config_.n_outputs);
  }
}

double WarmupTunedRegressor::predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
  return current_->predict_into(x, mean);
}

void WarmupTunedRegressor::predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
  current_->predict_mean_into(x, mean);
}

void WarmupTunedRegressor::save(const std::string& path) const {
  if (phase_ != Phase::kTuned) {
    std::string when;
    if (phase_ == Phase::kFailed) {
      when = " (" + tuning_error_ + ")";
    } else if (phase_ == Phase::kTuning) {
      when = ", tuned " + std::to_string(swap_at_ - n_updates_) + " samples from now";
    } else {
      when = ", " + std::to_string(final_trigger() - n_kept_) + " more distinct samples before the final fit";
    }
    throw StateError(config_.model + ": the hyperparameter warm-up is " + to_string(phase_) + when +
                     ": save() needs the tuned model (or give the hyperparameters: hyperparameters=\"given\")");
  }
  current_->save(path);
}

}  // namespace myoctl
