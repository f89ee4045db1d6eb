// The online-learning protocol as one call: for each row of a stream,
// predict, then (optionally) learn that row, timing each call.
//
// This is how the inverse_dynamics paper (Polydoros et al.) scores a learner
// on a stream, and how a controller uses one: the prediction at row t is made
// before row t is learned, so it is a true out-of-sample prediction; the
// update right after it completes the same stream step (for a recurrent
// model, PCESN, the reservoir steps once per row: OnlineRegressor's
// predict-then-update contract). Running the loop in C++ keeps the binding's
// per-call overhead out of the per-sample times (Table II of the paper).
#pragma once

#include <vector>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"

namespace myoctl {

struct StreamEvaluationConfig {
  bool learn = true;           // update on each row after predicting it; false: predict only (a test set)
  bool with_variance = false;  // predict_into() (mean and variance) instead of predict_mean_into()
};

struct StreamEvaluation {
  Matrix predictions;                   // (T x n_outputs) the mean at row t, predicted before row t was learned
  Vector variances;                     // (T) predictive variance; empty unless with_variance
  std::vector<double> predict_seconds;  // (T) wall-clock time of each prediction
  std::vector<double> update_seconds;   // (T) of each update; empty unless learn
};

// Runs `model` over the rows of X (T x n_inputs) with targets Y (T x
// n_outputs; with learn false, Y may have 0 rows and is not read). Every row
// is checked (shapes, NaN/Inf) before the first is used, so a bad row changes
// nothing. A row that fails inside the model re-throws naming the row; rows
// before it stay learned (models are not copyable in general). Allocates the
// result once, before the loop: the loop itself allocates only what the
// model does.
//
// Threading: the caller owns `model` for the call (the binding holds its lock).
StreamEvaluation evaluate_stream(OnlineRegressor& model, const MatrixRef& X, const MatrixRef& Y,
                                 const StreamEvaluationConfig& config = {});

}  // namespace myoctl
