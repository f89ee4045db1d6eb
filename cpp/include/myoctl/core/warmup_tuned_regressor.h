// An online learner that tunes its own hyperparameters on its first samples,
// off the update path, then learns on with them: what make_regressor() gives
// for the GP family and LWPR when no hyperparameter is given
// (gp/warmup_tuning.h has the registry options and the tuners).
//
// A learner built with unit hyperparameters is poor on most streams (issue
// 17: a windowed GP with a unit SE kernel reaches 4-11x the nMSE of the same
// GP with an ML-II kernel on our simulated inverse-dynamics streams). Fitting
// hyperparameters is an optimisation of O(W³) per evaluation, up to seconds,
// far beyond one control period, so it runs on a worker thread, in stages:
// early fits on the first samples, refitted each time their number doubles
// (a kernel fitted once on few samples is poor for long: issue 17 measured
// one fit on 100 samples worse than the unit kernel it replaced, 0.27-0.37
// against 0.14-0.16 nMSE, for the 2,000 samples it predicted), and the final
// fit on samples spread over a longer start.
//
//   the warm-up's samples  every sample is learned by the model predicting
//                          now (at first the provisional model: the learner
//                          with the given options; gp/warmup_tuning.h has
//                          the GP family's provisional kernel) and
//                          kept, except one whose x equals the previous
//                          sample's bit for bit (a robot at rest: its repeats
//                          carry nothing to fit; the UR10 recording starts
//                          with 464 of them);
//   early fits             when W1 samples are kept, a worker fits them all
//                          and builds the tuned model (the given options plus
//                          the tuner's), which learns every kept sample, and
//                          the later ones as they come; L1 updates later it
//                          replaces the model predicting; then the same with
//                          the first 2 W1 kept samples and a lag of 2 L1,
//                          4 W1 and 4 L1, ..., for every 2^k W1 < W (an early
//                          fit fits fewer points than the final one); the
//                          next fit starts after the swap of the last;
//   the final fit          when W x S samples are kept (and no early fit is
//                          in flight), the same with every S-th of them (W
//                          fitted) and a lag of L; from then on every sample
//                          is kept until the swap.
//
// A swap happens at a fixed update, whatever the timing (the update of the
// swap waits for the worker if it has not finished: wait_seconds() counts
// that time, none at a control rate when the fit takes less than the lag's
// sample periods, all of the fit when a stream is replayed as fast as
// possible). So predictions are deterministic, and after the final swap the
// model is bit for bit the finally tuned model built up front and fed the
// kept samples. W1 = 0 (or >= W) means no early fit. A tuner that fails (an
// exception on the worker) leaves the model predicting in place and the fit
// is dropped: the final fit's failure makes phase() kFailed and
// tuning_error() says why; learning goes on.
//
// Threading: as every OnlineRegressor, one caller at a time (update and
// predict need exclusive access); a worker touches only its own copies and
// kept rows written before the count it reads under the mutex (the kept
// buffer is append-only). The destructor stops a worker at its next replayed
// row; a tuner still running is waited for (bounded by its own evaluation
// limit).
//
// Allocation: updates and predictions allocate nothing beyond the current
// model's own, except the updates that start a worker (a thread, the fit's
// copies) and those of a swap (the replaced model is freed).
#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"

namespace myoctl {

// The options a tuner found for the samples X (rows x n_inputs) and Y (rows x
// n_outputs), e.g. {"lengthscales": [...], "signal_var": s, "noise_var": n}.
// Runs on the worker thread: it must not touch shared state.
using WarmupTuner = std::function<RegressorOptions(const Matrix& X, const Matrix& Y)>;

struct WarmupTunedConfig {
  std::string model;           // registry name of the learner tuned, e.g. "incremental_gp"
  Index n_inputs = 0;          // >= 1
  Index n_outputs = 0;         // >= 1
  RegressorOptions given;      // the learner's options; a tuned model's are these plus the tuner's
  std::vector<std::string> replaced;  // given options the tuner's replace (e.g. "lengthscale" by "lengthscales")
  // The defaults are the GP family's (gp/warmup_tuning.h has LWPR's).
  Index first_samples = 25;    // W1 >= 0: kept samples of the first early fit (0: none); each next one doubles
  Index first_lag = 25;        // L1 >= 0: updates from the first early fit's start to its swap; doubles too
  Index warmup_samples = 800;  // W >= 1: samples the final fit fits
  Index stride = 2;            // S >= 1: the final fit fits every S-th of the first W x S kept samples
  Index lag = 2500;            // L >= 0: updates from the final fit's start to its swap
};

class WarmupTunedRegressor final : public OnlineRegressor {
 public:
  enum class Phase { kWarmingUp, kTuning, kTuned, kFailed };

  // Builds the provisional model: make_regressor(config.model, ..., given +
  // {"hyperparameters": "given"}), whose errors (an unknown option, a bad
  // value) surface here. Throws std::invalid_argument for W < 1, S < 1,
  // W1, L, L1 < 0 or sizes < 1, naming the setting.
  WarmupTunedRegressor(WarmupTunedConfig config, WarmupTuner tuner);
  ~WarmupTunedRegressor() override;

  WarmupTunedRegressor(const WarmupTunedRegressor&) = delete;
  WarmupTunedRegressor& operator=(const WarmupTunedRegressor&) = delete;

  Index n_inputs() const override { return config_.n_inputs; }
  Index n_outputs() const override { return config_.n_outputs; }

  // The stages above. x, y are checked (size, finite) before anything
  // changes; a bad sample raises std::invalid_argument naming it.
  void update(const VectorRef& x, const VectorRef& y) override;
  // The current model's (provisional, then tuned).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override;
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) override;

  // Once finally tuned, saves the tuned model (load_regressor() gives it back
  // as its own class, e.g. an IncrementalGP: the warm-up is over). Before,
  // throws StateError saying so: a worker's state is not archived.
  void save(const std::string& path) const override;
  // The learner's registry name (config.model).
  std::string name() const override { return config_.model; }

  // kWarmingUp until the final fit starts (early fits may have swapped in
  // already: stage()), kTuning while it runs, then kTuned or kFailed.
  Phase phase() const { return phase_; }
  // Swaps done (0: the provisional model predicts); the final fit's is the
  // last (phase() kTuned).
  int stage() const { return stage_; }
  const WarmupTunedConfig& config() const { return config_; }
  Index n_updates() const { return n_updates_; }
  // Samples kept for the fits and the tuned models' replay.
  Index n_kept() const { return n_kept_; }
  // The model that predicts now.
  const OnlineRegressor& current() const { return *current_; }
  // The tuner's options of the model predicting now (empty before a swap).
  const RegressorOptions& tuned_options() const { return tuned_options_; }
  // Wall time of the tuners on the worker, every fit swapped (0 before a swap).
  double tuning_seconds() const { return tuning_seconds_; }
  // Time the updates of the swaps waited for the worker.
  double wait_seconds() const { return wait_seconds_; }
  // Why a tuner failed ("" if none did).
  const std::string& tuning_error() const { return tuning_error_; }

 private:
  // The kept samples a fit of `points` points every `stride`-th reads.
  void start_worker(Index points, Index stride, Index lag);
  void work(Index points, Index stride);
  void swap_in_tuned();
  void keep(const VectorRef& x, const VectorRef& y);
  void stop_worker();
  Index final_trigger() const { return config_.warmup_samples * config_.stride; }

  WarmupTunedConfig config_;
  WarmupTuner tuner_;
  std::unique_ptr<OnlineRegressor> model_;  // the model predicting now
  OnlineRegressor* current_ = nullptr;
  Phase phase_ = Phase::kWarmingUp;
  int stage_ = 0;
  Index next_early_ = 0;      // samples of the next early fit (0: none left)
  Index next_early_lag_ = 0;  // its lag
  Index n_updates_ = 0;
  Index swap_at_ = -1;       // the update of the pending swap (-1: none)

  // Kept samples: (W x S + L) rows, append-only, published by n_kept_ under mutex_.
  Matrix kept_X_, kept_Y_;
  Vector last_x_;  // the previous sample's x (the repeat test, while warming up)

  // Shared with the worker, under mutex_.
  std::mutex mutex_;
  std::condition_variable changed_;
  Index n_kept_ = 0;
  bool closed_ = false;
  bool stop_ = false;
  std::thread worker_;

  // Written by the worker only, read by the caller's thread after join().
  struct WorkerResult {
    std::unique_ptr<OnlineRegressor> model;
    RegressorOptions options;
    std::string error;
    double seconds = 0.0;
  } result_;

  // The caller's thread's: set at the swaps.
  RegressorOptions tuned_options_;
  std::string tuning_error_;
  double tuning_seconds_ = 0.0;
  double wait_seconds_ = 0.0;
};

// "warming up", "tuning", "tuned", "failed".
std::string to_string(WarmupTunedRegressor::Phase phase);

}  // namespace myoctl
