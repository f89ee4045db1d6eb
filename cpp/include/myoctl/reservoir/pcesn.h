// PC-ESN: principal-component echo state network (inverse_dynamics paper).
//
//   u (dim n_inputs) -> HebbianPCA (Eq. 4) -> g (dim n_components)
//   g, fed-back output -> reservoir (Eq. 5, Algorithm 1) -> x (dim n_units)
//   c = [x; g; 1] (dim F = n_units + n_components + 1)
//   -> BayesianLinearRegression readout (Eqs. 9-10): y = M^T c
// With n_components = 0 there is no PCA layer: g = u (the ablation of the
// paper's Fig. 3) and F = n_units + n_inputs + 1.
//
// On a stream, every call advances the network by one step:
//  - update(u, y): predict-then-learn. The PCA layer projects u, then learns
//    from it; the reservoir steps on the projection; the prediction made
//    before learning is returned (exactly what predict(u) would have said:
//    the honest online error), then the readout learns y. The fed-back output
//    of the next step is the target y (teacher forcing).
//  - predict(u): the PCA layer only projects u (no learning), the reservoir
//    steps, the readout predicts; the fed-back output of the next step is the
//    prediction itself.
// The natural control loop, predict(u) to act and then update(u, y) once the
// target of the same sample is known, is one stream step, not two: an
// update(u, y) whose u equals, bit for bit, the u of the call just before it,
// a predict(), completes that prediction's step (the reservoir does not step
// again; the PCA layer and the readout learn from the features predict()
// used; the prior mean returned is predict()'s mean), so the loop gives
// exactly what update(u, y) alone gives. A predict on another u, or
// reset_state, in between leaves nothing to complete (so does loading: a
// loaded model has no prediction pending), and update() steps as usual. A stream whose input really repeats (a robot
// at rest) is still stepped once per sample: only an update completes a
// prediction, and only the one directly after it.
// Output feedback is on when esn.feedback_scale > 0; the outputs y are then fed
// into the reservoir through W_fb, so they should be O(1) in size.
//
// Cost per call, with F features: update O(nnz(W) + F^2 + F O); predict
// O(nnz(W) + F O) for the mean, + O(F^2) for the variance. No call
// allocates except the Prediction returned by the OnlineRegressor interface.
// An update or prediction that a part rejects (a finite u or y too large
// for the arithmetic) raises std::invalid_argument naming u or y and changes
// no part: each part checks its candidate state before any part commits.
// Not thread-safe: one thread per instance.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"
#include "myoctl/reservoir/activation.h"
#include "myoctl/reservoir/bayesian_linear_regression.h"
#include "myoctl/reservoir/echo_state_network.h"
#include "myoctl/reservoir/hebbian_pca.h"

namespace myoctl::reservoir {

// The reservoir settings a PC-ESN starts from (EsnConfig's own defaults are
// those of a standalone network). With unit-variance layer outputs a unit's
// input drive has std ~ input_scale * sqrt(K / 3).
inline EsnConfig pcesn_reservoir_defaults() {
  EsnConfig e;
  e.n_units = 300;
  e.spectral_radius = 0.9;
  e.input_scale = 0.2;
  e.sparsity = 0.02;  // ~ 12 connections per unit at 600 units
  e.leak_rate = 1.0;
  e.activation = Activation::kTanh;
  e.feedback_scale = 0.1;  // W_fb entries uniform in [-s, s]; 0 = no output feedback
  e.bias_scale = 0.2;
  e.seed = 0;
  return e;
}

struct PcesnConfig {
  Index n_inputs = 1;   // D, >= 1
  Index n_outputs = 1;  // O, >= 1
  Index n_components = 0;  // K in [0, D]; 0 = no PCA layer
  // Reservoir (Eq. 5; EsnConfig has the meaning of each field). Two fields
  // follow from the rest, and PCESN sets them (config() shows the values
  // used): esn.n_inputs = K, or D without a PCA layer; esn.n_feedback = O
  // when esn.feedback_scale > 0 (output feedback on), else 0. esn.seed also
  // seeds the PCA layer's initial weights.
  EsnConfig esn = pcesn_reservoir_defaults();
  // PCA layer (HebbianPcaConfig); used when n_components > 0.
  double pca_learning_rate = 1e-3;
  double pca_decay = 1e-3;
  Activation pca_activation = Activation::kLinear;
  // Readout (BlrConfig).
  double prior_var = 1.0;
  double noise_var = 1e-2;
  double forgetting = 1.0;
};

// Throws std::invalid_argument naming the first field out of range.
void validate(const PcesnConfig& config);

class PCESN final : public OnlineRegressor {
 public:
  explicit PCESN(const PcesnConfig& config);

  // The registry's "esn": an online echo state network with a Bayesian
  // readout, which is a PC-ESN without its PCA layer (config.n_components
  // must be 0; the paper's Fig. 3 ablation). It differs only in its name()
  // ("esn") and archive type ("OnlineESN"), so that it saves and loads back
  // as what it was made.
  static std::unique_ptr<PCESN> online_esn(const PcesnConfig& config);
  // True for a model made by online_esn() (or loaded from its archive).
  bool is_online_esn() const { return online_esn_; }

  const PcesnConfig& config() const { return config_; }
  Index n_inputs() const override { return config_.n_inputs; }
  Index n_outputs() const override { return config_.n_outputs; }
  Index n_features() const { return blr_->n_features(); }
  std::string name() const override { return online_esn_ ? kEsnRegistryName : kRegistryName; }

  // OnlineRegressor: one stream step each (see the file comment).
  void update(const VectorRef& u, const VectorRef& y) override;
  // predict(u, mean, true) below.
  double predict_into(const VectorRef& u, Eigen::Ref<Vector> mean) override {
    return predict(u, mean, /*with_variance=*/true);
  }
  void predict_mean_into(const VectorRef& u, Eigen::Ref<Vector> mean) override {
    predict(u, mean, /*with_variance=*/false);
  }
  using OnlineRegressor::predict;
  void save(const std::string& path) const override;

  // Predict-then-learn: writes the prediction made before learning y into
  // prior_mean (dim n_outputs) and returns its predictive variance.
  double update(const VectorRef& u, const VectorRef& y, Eigen::Ref<Vector> prior_mean);
  // Prediction mean into `mean` (dim n_outputs); returns the predictive
  // variance, or NaN when with_variance is false (saves the O(F^2) part).
  double predict(const VectorRef& u, Eigen::Ref<Vector> mean, bool with_variance);

  // Sequences (rows are stream steps, T x n_inputs and T x n_outputs).
  // update_sequence returns the prior means (T x O) and, when variances is
  // non-null, their variances (dim T); it is all or nothing
  // (core/batch_update.h: a failing row is named and the whole model, stream
  // state included, is put back; costs one copy of the model per call).
  // predict_sequence returns the means.
  Matrix update_sequence(const MatrixRef& U, const MatrixRef& Y, Vector* variances);
  void update_sequence(const MatrixRef& U, const MatrixRef& Y) override { update_sequence(U, Y, nullptr); }
  Matrix predict_sequence(const MatrixRef& U, Vector* variances = nullptr);

  // Reservoir state and fed-back output back to zero; learned weights kept.
  // Drops a prediction waiting for its update (see the file comment).
  void reset_state();

  // True when the last call was a predict() that an update() on the same
  // input would complete (see the file comment).
  bool prediction_pending() const { return pending_; }

  const EchoStateNetwork& reservoir() const { return esn_; }
  // The PCA layer, or nullptr when n_components == 0.
  const HebbianPCA* pca() const { return pca_ ? &*pca_ : nullptr; }
  const BayesianLinearRegression& readout() const { return *blr_; }
  // Features c of the last step (dim n_features).
  const Vector& features() const { return c_; }
  // The output fed back at the next step (dim n_outputs).
  const Vector& fed_back_output() const { return last_output_; }

  // Loads a PCESN or an online ESN archive (either type).
  static std::unique_ptr<PCESN> load(const std::string& path);

  static constexpr const char* kRegistryName = "pcesn";
  static constexpr const char* kArchiveType = "PCESN";
  static constexpr const char* kEsnRegistryName = "esn";
  static constexpr const char* kEsnArchiveType = "OnlineESN";
  static constexpr std::uint32_t kArchiveVersion = 1;

 private:
  struct Parts {
    PcesnConfig config;
    EchoStateNetwork esn;
    std::optional<HebbianPCA> pca;
    std::unique_ptr<BayesianLinearRegression> blr;
    Vector last_output;
  };
  // Validates the config first, then draws the parts in a fixed order.
  static Parts make_parts(const PcesnConfig& config);
  explicit PCESN(Parts parts);
  void check_inputs(const VectorRef& u) const;
  // Layer outputs g_, the reservoir's candidate step, features c_ from it;
  // nothing changes until the parts commit.
  void prepare(const double* u);

  PcesnConfig config_;
  bool online_esn_ = false;  // made by online_esn(): name and archive type
  EchoStateNetwork esn_;
  std::optional<HebbianPCA> pca_;
  std::unique_ptr<BayesianLinearRegression> blr_;
  // Working buffers.
  Vector g_;            // layer outputs fed to the reservoir (dim K or D)
  Vector c_;            // readout features (dim F)
  Vector last_output_;  // fed-back output (dim O)
  Vector mean_;         // prediction (dim O)
  // The step of the last predict(), which an update() on the same input
  // completes: its input, and whether it is still waiting.
  Vector pending_u_;    // (dim D)
  bool pending_ = false;
  Vector u_buf_;        // one input row of a sequence (dim D)
  Vector y_buf_;        // one target row of a sequence (dim O)
};

}  // namespace myoctl::reservoir
