// Local Gaussian processes (Nguyen-Tuong, Seeger & Peters, "Model learning
// with local Gaussian process regression", 2009), as the tracking paper uses
// them: a set of at most max_models IncrementalGPs, each responsible for a
// region of the input space around its centre c_k (the mean of its stored
// inputs).
//
// Closeness of x to model k is the kernel similarity to its centre,
//   w_k(x) = k(x, c_k) / sqrt(k(x, x) k(c_k, c_k))   (in [-1, 1]; for the SE
//   kernel exp(-½ Σ_d (x_d - c_kd)²/l_d²), Nguyen-Tuong's weight).
// update(x, y): the closest model learns (x, y) if w > min_closeness;
// otherwise a new model is opened with centre x while there are fewer than
// max_models, and once there are max_models the closest one learns it. A
// model that is full replaces a point by its drop policy (IncrementalGP).
// predict(x): the n_pred closest models are blended with weights w_k:
//   mean     = Σ w_k μ_k(x) / Σ w_k
//   variance = Σ w_k σ_k²(x) / Σ w_k       (the blended variance)
// Weights are clipped at 0; if every selected weight is 0 (x far from all
// centres, the SE weights underflow) the models are averaged equally. With no
// model yet: the prior (mean 0, variance k(x, x)).
//
// Cost: update O(K D) for the closeness plus one IncrementalGP update
// (O(N²), N = max_points_per_model); predict O(K D) plus n_pred predictions.
// All max_models local models (and their storage, max_points_per_model²/2
// doubles each) are allocated at construction, so update and predict never
// allocate; memory that no model uses yet is not touched. Not thread-safe.
#pragma once

#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/kernel.h"

namespace myoctl::gp {

struct LocalGPSetConfig {
  Index max_models = 25;              // K_max >= 1
  Index max_points_per_model = 200;   // N_max of each local model, >= 1
  double min_closeness = 0.5;         // in [0, 1]: threshold w_gen for training a model
  Index n_pred = 2;                   // models blended per prediction, 1 <= n_pred <= max_models
  Index n_outputs = 1;                // M >= 1
  Index n_inputs = 0;                 // D; 0 takes the kernel's
  // Passed to every local IncrementalGP (see incremental_gp.h).
  UpdateMode mode = UpdateMode::kInverse;
  DropPolicy drop = DropPolicy::kOldest;
  Index refactor_every = 1000;
  double check_tolerance = 1e-6;
  double variance_floor = 1e-12;
};

class LocalGPSet final : public OnlineRegressor {
 public:
  // The kernel is copied; its noise_var must be > 0.
  LocalGPSet(const Kernel& kernel, const LocalGPSetConfig& settings);

  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return M_; }
  void update(const VectorRef& x, const VectorRef& y) override;
  // The const predict_into below (no state changes).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    return std::as_const(*this).predict_into(x, mean);
  }
  void save(const std::string& path) const override;
  std::string name() const override { return "local_gp_set"; }
  static std::unique_ptr<LocalGPSet> load(const std::string& path);

  // Mean into `mean` (dim M), returns the blended variance. No allocation.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) const;

  const LocalGPSetConfig& settings() const { return settings_; }
  const Kernel& kernel() const { return *kernel_; }
  // Models opened so far (<= max_models).
  Index n_models() const { return n_models_; }
  // Local model k (0 <= k < n_models()).
  const IncrementalGP& model(Index k) const;
  // Centre of model k (dim D): the mean of its stored inputs.
  Vector centre(Index k) const;
  // Closeness w_k(x) of x to every open model (dim n_models()).
  Vector closeness(const VectorRef& x) const;
  // Total number of stored points.
  Index size() const;

 private:
  // Fills w_ with the closeness to the open models; returns the closest.
  Index compute_closeness(const VectorRef& x) const;

  std::unique_ptr<Kernel> kernel_;
  LocalGPSetConfig settings_;
  Index D_, M_;
  std::vector<std::unique_ptr<IncrementalGP>> models_;  // max_models, allocated up front
  Index n_models_ = 0;
  Matrix centre_sum_;  // (K_max × D) sum of each model's stored inputs
  Matrix centres_;     // (K_max × D) centre_sum_ / size

  mutable Vector w_, mean_k_, xbuf_, cbuf_, old_x_;
  mutable std::vector<Index> order_;
};

}  // namespace myoctl::gp
