// Hyperparameters from a learner's first samples: the tuners of the
// registry's warm-up (core/warmup_tuned_regressor.h) and its options.
//
// make_regressor("incremental_gp" | "local_gp_set" | "ssgpr" | "lwpr", ...)
// tunes the learner on its first samples unless its hyperparameters are
// given (core/warmup_tuned_regressor.h has the schedule). Registry options
// (every learner of the four; defaults GP family / LWPR):
//   hyperparameters  "warmup" (default when none of the tuned options below is
//                    given) or "given" (default when one is: the learner as
//                    configured, nothing tuned)
//   warmup_samples   W, int >= 1, default 800 / 400: samples the final fit fits
//   warmup_stride    S, int >= 1, default 2 / 5: the final fit fits every S-th
//                    of the first W x S distinct samples (all of them are
//                    learned)
//   warmup_lag       L, int >= 0, default 2500 / 500: samples from the start
//                    of the final fit to its swap (the fit runs on a worker
//                    thread: an 800-point kernel fit and the replay of the
//                    kept samples took about 12 s on this project's machine,
//                    1,500 samples at 125 Hz: the swap then waited 15 ms;
//                    2,500 leaves twice the time, and moved the nMSE of
//                    six learner-stream pairs on tuning seeds 1-2 by at
//                    most 4 %)
//   warmup_first_samples  W1, int >= 0, default 25 (local_gp_set 100) / 100:
//                    the first early fit's samples (all of the first W1
//                    distinct ones; 0: no early fit); the early fits double
//                    (2 W1, 4 W1, ... < W)
//   warmup_first_lag L1, int >= 0, default 25 (local_gp_set 50) / 100:
//                    samples from the start of the first early fit to its
//                    swap; doubles with them
// The GP family's schedule and SSGPR's 300 frequencies were chosen on
// tuning seeds 1-3 of the simulated inverse-dynamics streams and on the
// UR10 stream (issue 17; seeds 100-109 are the held-out results): against
// the former one early fit on 100 samples and a final fit on every 5th of
// 2,000, the local GPs' nMSE over the tuned learner's fell on 10 of the 12
// stream-seed pairs measured (e.g. 2.22 -> 1.38x); 400 points fitted gave a visibly worse kernel
// than 800 (0.099 against 0.059 nMSE from the first sample, sim rhythmic).
// GP family (tuned: the SE kernel "lengthscales", "signal_var", "noise_var";
// a given "lengthscale(s)"/"signal_var"/"noise_var" with hyperparameters =
// "warmup" is the fit's start and the provisional model's kernel; without a
// given lengthscale the provisional model's is provisional_lengthscale(D)):
//   warmup_evaluations      int >= 1, default 100: ML-II objective evaluations
//   warmup_min_lengthscale  > 0, default 0.3: the lower bound of every
//                           lengthscale, in units of that input's standard
//                           deviation over the warm-up samples (the upper
//                           bound: 1000)
//   warmup_early_max_lengthscale  finite, > warmup_min_lengthscale, default
//                           10 for local_gp_set, 1000 for the others: the
//                           upper bound of every lengthscale in the early
//                           fits, in the same units (warmup_tuning.cpp has
//                           why the local GPs' is lower)
// LWPR (tuned: "init_d", from kLwprInitDGrid by the online nMSE of the
// warm-up samples, predicted then learned; the grid is in units of
// 1 / input variance: it assumes inputs of similar scale, as a standardised
// stream).
#pragma once

#include <string>
#include <vector>

#include "myoctl/core/regressor_options.h"
#include "myoctl/core/types.h"

namespace myoctl::gp {

struct KernelWarmupSettings {
  int max_evaluations = 100;     // >= 1
  double min_lengthscale = 0.3;  // > 0, x the input's standard deviation
  double max_lengthscale = 1000.0;  // finite, > min_lengthscale, x the input's standard deviation
};

// The provisional model's isotropic lengthscale when none is given: sqrt(D)
// for D inputs. Why: on a standardised stream the inputs of two samples are
// about sqrt(2 D) apart, so a unit lengthscale makes every kernel value between distinct
// samples about e^-D (the model predicts the prior mean everywhere but at the
// samples themselves), while sqrt(D) keeps it about e^-1 in any dimension.
// Issue 17: on the 21-input simulated repeated-trajectory stream (tuning
// seed 1) the first 50 samples under the unit kernel made 0.0048 of the
// 0.0061 by which SSGPR's default whole-stream nMSE exceeded the tuned one's
// (1.31x); with sqrt(D) 1.09x.
double provisional_lengthscale(Index n_inputs);

// ML-II fit of an SE kernel (one ARD kernel shared by the outputs) to X (W x
// D), Y (W x M), one start: lengthscales 3 x the input's standard deviation
// (an input constant over the sample: 1), signal variance the mean target
// variance, noise variance a tenth of it; bounds lengthscale [min, 1000] x the
// input's standard deviation, signal [1e-3, 1e3] and noise [1e-4, 1e3] x the
// mean target variance. `start` (may be empty; no other option names)
// overrides the start with given "lengthscale(s)", "signal_var",
// "noise_var". Returns {"lengthscales",
// "signal_var", "noise_var"}. Deterministic.
RegressorOptions fit_se_kernel_options(const Matrix& X, const Matrix& Y, const KernelWarmupSettings& settings,
                                       const RegressorOptions& start = {});

// The initial distance metrics LWPR's warm-up tries.
inline const std::vector<double> kLwprInitDGrid{0.05, 0.1, 0.2, 0.5, 1.0, 2.0};

// The init_d of `grid` whose LWPR (the `given` options plus it) has the
// lowest online nMSE (mean over outputs of MSE / target variance) over X, Y,
// each row predicted before it is learned. Returns {"init_d": best}.
RegressorOptions choose_lwpr_init_d(const Matrix& X, const Matrix& Y, const RegressorOptions& given,
                                    const std::vector<double>& grid = kLwprInitDGrid);

}  // namespace myoctl::gp
