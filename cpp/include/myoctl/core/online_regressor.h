// The one interface every online learner implements (shared/DESIGN.md).
//
// IncrementalGP, LocalGPSet, SSGPR, BayesianLinearRegression and PCESN all
// derive from OnlineRegressor, so an experiment or a C++ controller swaps one
// for another by name through the registry below without other changes.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/regressor_options.h"
#include "myoctl/core/types.h"

namespace myoctl {

// Predictive distribution at one query point.
struct Prediction {
  Vector mean;            // (dim n_outputs)
  double variance = 0.0;  // predictive variance shared by all outputs, >= 0;
                          // 0 for a model without one
};

class OnlineRegressor {
 public:
  virtual ~OnlineRegressor() = default;

  virtual Index n_inputs() const = 0;
  virtual Index n_outputs() const = 0;

  // Learns from one sample: x (dim n_inputs), y (dim n_outputs). The cost per
  // call is bounded and documented by each model. NaN/Inf in x or y raise
  // std::invalid_argument and leave the model unchanged.
  virtual void update(const VectorRef& x, const VectorRef& y) = 0;

  // Learns from the rows of X (T x n_inputs) and Y (T x n_outputs), all or
  // nothing (batch_update.h): every row is checked (sizes, NaN/Inf) before
  // any is learned; a row that fails while being learned re-throws naming
  // the row, after the model is put back as it was before row 0 where the
  // model overrides this (BayesianLinearRegression, PCESN: they copy their
  // state once per call). The default (IncrementalGP, LocalGPSet, SSGPR,
  // whose state is not copyable) keeps rows 0..t-1 and says so in the error.
  // Allocates (a row buffer; the copy of an override).
  virtual void update_sequence(const MatrixRef& X, const MatrixRef& Y);

  // Prediction at x (dim n_inputs): writes the mean into `mean` (dim
  // n_outputs) and returns the predictive variance (>= 0; 0 for a model
  // without one). Never allocates; a wrong size of x or mean, or NaN/Inf
  // in x, raises std::invalid_argument. Not const: a recurrent model
  // (PCESN) advances its internal state on every call, as on a stream.
  virtual double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) = 0;

  // predict_into() into a new Prediction (allocates its mean).
  Prediction predict(const VectorRef& x);

  // The mean of predict_into() alone, into `mean` (dim n_outputs), for a
  // controller that does not use the variance: where the variance dominates
  // the cost it is skipped (IncrementalGP, LocalGPSet: O(N (D + M)) instead
  // of O(N²) per model; BayesianLinearRegression, PCESN: O(F M) instead of
  // O(F²); SSGPR saves nothing: the solve its mean needs gives the variance
  // for O(F) more). The same checks and, for a recurrent model, the same
  // stream step as predict_into(); equal to its mean up to rounding. Never
  // allocates. The default calls predict_into().
  virtual void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) { predict_into(x, mean); }

  // predict_mean_into() into a new vector (allocates it).
  Vector predict_mean(const VectorRef& x);

  // Saves the learned state (see archive.h); load with load_regressor().
  virtual void save(const std::string& path) const = 0;

  // The registry name of this model, e.g. "incremental_gp".
  virtual std::string name() const = 0;
};

// A factory reads its options with a RegressorOptionReader
// (regressor_options.h), which rejects unknown names and wrong types.
using RegressorFactory = std::function<std::unique_ptr<OnlineRegressor>(
    Index n_inputs, Index n_outputs, const RegressorOptions& options)>;
using RegressorLoader =
    std::function<std::unique_ptr<OnlineRegressor>(const std::string& path)>;

// Registers a model under `name`; `archive_type` is the type tag its save()
// writes, so load_regressor() can dispatch on a file. Throws if `name` is taken.
void register_regressor(const std::string& name, const std::string& archive_type,
                        RegressorFactory factory, RegressorLoader loader);

// A new model by registry name; unknown names list the known ones.
std::unique_ptr<OnlineRegressor> make_regressor(const std::string& name, Index n_inputs,
                                                Index n_outputs,
                                                const RegressorOptions& options = {});

// Loads any registered model from a file written by its save().
std::unique_ptr<OnlineRegressor> load_regressor(const std::string& path);

// Names of the registered models, sorted.
std::vector<std::string> registered_regressors();

}  // namespace myoctl
