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
// allocate; memory that no model uses yet is not touched.
//
// Threading (model and workspace): the const methods only read the set, so
// several threads may predict on one set at once, each with its own
// Workspace (make_workspace()). The non-const predict_into(x, mean) uses a
// workspace the set owns, and update writes the set: both need exclusive
// access.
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
  // Maximum number of local models K_max, >= 1 (all allocated at construction).
  Index max_models = 25;
  // In [0, 1]: a sample less close than this to every centre opens a new
  // model (the tracking paper's w_gen).
  double min_closeness = 0.5;
  // Models blended per prediction, 1 <= n_pred <= max_models.
  Index n_pred = 2;
  // The settings of every local IncrementalGP (incremental_gp.h):
  // max_points is N_max of each local model (default 200, smaller than a
  // lone GP's: the set spreads its points over many models), n_outputs M
  // and n_inputs D (0 takes the kernel's) are the set's.
  IncrementalGPConfig model = [] {
    IncrementalGPConfig c;
    c.max_points = 200;
    return c;
  }();
};

class LocalGPSet final : public OnlineRegressor {
 public:
  // Per-call scratch of the const prediction (one per thread).
  struct Workspace {
    Vector w;                   // closeness to each model (max_models)
    std::vector<Index> order;   // models by closeness (max_models)
    Vector mean_k;              // one local model's mean (M)
    Vector centre;              // one centre as a contiguous vector (D)
    IncrementalGP::Workspace gp;  // shared by the local models (same max_points)
  };

  // The kernel is copied; its noise_var must be > 0.
  LocalGPSet(const Kernel& kernel, const LocalGPSetConfig& settings);

  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return M_; }
  void update(const VectorRef& x, const VectorRef& y) override;
  // The const predict_into below with the set's own workspace (so not
  // concurrently with any other call on this set).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    return std::as_const(*this).predict_into(x, mean, ws_);
  }
  // The const predict_mean_into below with the set's own workspace.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    std::as_const(*this).predict_mean_into(x, mean, ws_);
  }
  void save(const std::string& path) const override;
  std::string name() const override { return "local_gp_set"; }
  static std::unique_ptr<LocalGPSet> load(const std::string& path);

  // A workspace for the const predict_into (allocates O(max_models +
  // max_points_per_model) doubles).
  Workspace make_workspace() const;
  // Mean into `mean` (dim M), returns the blended variance. No allocation;
  // `ws` (from make_workspace() of a set with these settings, else
  // std::invalid_argument) is written. Thread-safe with one workspace per
  // thread.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;
  // The blended mean alone: each local model's mean-only prediction
  // (IncrementalGP::predict_mean_into), so O(K D + n_pred N (D + M)) instead
  // of O(n_pred N²). Equal to predict_into's mean up to rounding; the same
  // checks, workspace and threading.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;

  const LocalGPSetConfig& settings() const { return settings_; }
  const Kernel& kernel() const { return *kernel_; }
  // Models opened so far (<= max_models).
  Index n_models() const { return n_models_; }
  // Local model k (0 <= k < n_models()).
  const IncrementalGP& model(Index k) const;
  // Centre of model k (dim D): the mean of its stored inputs.
  Vector centre(Index k) const;
  // Closeness w_k(x) of x to every open model (dim n_models()). Allocates.
  Vector closeness(const VectorRef& x) const;
  // Total number of stored points.
  Index size() const;
  // The local models' IncrementalGP::refactor_wait_seconds(), summed.
  double refactor_wait_seconds() const;

 private:
  // Fills ws.w with the closeness to the open models; returns the closest.
  Index compute_closeness(const VectorRef& x, Workspace& ws) const;
  // predict_into (with_variance) or predict_mean_into: the one blend of both.
  // Returns the blended variance, or 0 without it.
  double blend(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws, bool with_variance) const;

  std::unique_ptr<Kernel> kernel_;
  LocalGPSetConfig settings_;
  Index D_, M_;
  std::vector<std::unique_ptr<IncrementalGP>> models_;  // max_models, allocated up front
  Index n_models_ = 0;
  Matrix centre_sum_;  // (K_max × D) sum of each model's stored inputs
  Matrix centres_;     // (K_max × D) centre_sum_ / size

  Vector old_x_;  // scratch of update (D)
  Workspace ws_;  // of update and the non-const predict_into
};

}  // namespace myoctl::gp
