// Locally weighted projection regression (LWPR; Vijayakumar, D'Souza and
// Schaal, Neural Computation 17, 2005): the inverse_dynamics paper's first
// baseline, behind the OnlineRegressor interface.
//
// Not a GP, but the same kind of learner as LocalGPSet (local, kernel-
// weighted, nonparametric, Eigen only), so it lives beside it.
//
// Each output is learned on its own, by a set of receptive fields (RFs). RF k
// has a centre c_k and a distance metric D_k = M_k^T M_k (M_k upper
// triangular), and weighs a sample by
//   w_k(x) = exp(-1/2 (x - c_k)^T D_k (x - c_k)).
// Inside an RF, incremental partial least squares (the paper's Table 3):
// with forgetting lambda, weighted means x0, beta0, then for projection
// r = 1..R on the residuals z_r (z_1 = x - x0) and res_r (res_1 = y - beta0)
//   u_r <- lambda u_r + w z_r res_r,   s_r = z_r^T u_r / |u_r|,
//   SS_r <- lambda SS_r + w s_r^2,  SR_r <- lambda SR_r + w s_r res_r,
//   SZ_r <- lambda SZ_r + w z_r s_r,
//   beta_r = SR_r / SS_r,  p_r = SZ_r / SS_r,
//   z_{r+1} = z_r - s_r p_r,  res_{r+1} = res_r - s_r beta_r.
// The RF's prediction is beta0 + sum_r beta_r s_r along the same chain. A
// projection is added while the last one still lowered the RF's mean squared
// residual by more than `add_threshold` (mse_R / mse_{R-1} < add_threshold).
// lambda anneals from `forgetting` toward `final_forgetting` (lambda <-
// tau lambda + (1 - tau) final), as in the paper.
//
// The prediction blends the RFs: y = sum_k w_k y_k / sum_k w_k over the RFs
// with w_k > w_cutoff; with none, the running mean of the targets. Its
// variance (shared by the outputs: the mean over them) is the blend's spread
// sum_k w_k (mse_k + y_k^2) / sum_k w_k - y^2 (mse_k the RF's leave-one-out
// mean squared error).
//
// Structure: a sample that activates no RF above w_gen creates one at x (its
// metric copied from the most activated RF, else sqrt(init_d) I); when two
// RFs are both above w_prune, the one with the larger error is removed. At
// most max_receptive_fields per output, so memory and time per call are
// bounded. At the bound (ours: the paper's LWPR grows without one), such a
// sample re-initialises at x the RF that has gone longest without being the
// most activated RF of a sample (`replace_at_bound`, on by default). Without
// it (the earlier behaviour) no RF is created at the bound and a stream that
// moves on to inputs no RF covers is predicted by the targets' mean from
// then on: on the simulated rhythmic inverse-dynamics stream at init_d = 1
// the 300 RFs were used up after 2,600 of 13,622 samples and the nMSE went
// from 0.03 to about 1.
//
// Distance metric adaptation: M_k descends the leave-one-out cost through the
// new sample's weight (the first-order term of the paper's Eq. 28-30; its
// second-order terms and the meta learning of the rates are not implemented),
// once the RF has 2 n + 10 samples; e_cv is the RF's error on the sample
// before learning it (a true out-of-sample error; the paper uses the
// PRESS-corrected error after),
//   J = sum_i w_i e_cv,i^2 / W + gamma / n sum_ij D_ij^2,
//   dJ/dw = (e_cv^2 - mse) / W,   dw/dM = -w M z z^T,   z = x - c,
//   M <- M - alpha (dJ/dw dw/dM / (mse + eps) + 4 gamma / n M D),
// the error term taken relative to the RF's mse so that alpha does not depend
// on the targets' units; only the upper triangle of M moves, its diagonal
// stays >= 1e-3 sqrt(init_d), and one step changes M by at most 10 % (in the
// Frobenius norm), so a single outlier cannot collapse an RF.
//
// Bounded predictions (the LWPR library's catastrophes: a young RF with a
// tiny SS_r extrapolating, up to 404x the target range on the UR10 stream):
// each RF's prediction is clipped to the range of the targets it has learned,
// widened by `bound` times that range on each side.
//
// Cost per call: O(K n^2) to weigh the K RFs of each output (M_k z), plus
// O(n R + n^2) per activated RF (PLS, metric step). No call allocates: every
// RF's storage is allocated at construction (O(n_outputs K (n^2 + 3 n R))).
// Not thread-safe: one thread per instance.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "myoctl/core/archive.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"

namespace myoctl::gp {

struct LwprConfig {
  Index n_inputs = 1;                 // n >= 1
  Index n_outputs = 1;                // >= 1
  double init_d = 1.0;                // a new RF's metric D = init_d I (no RF to copy from), > 0, 1 / input units^2
  double learning_rate = 1.0;         // alpha of the metric step, >= 0 (0: metrics fixed)
  double penalty = 1e-6;              // gamma, >= 0
  double w_gen = 0.1;                 // in (0, 1): below this everywhere, a sample creates an RF
  double w_prune = 0.9;               // in (w_gen, 1]: two RFs above this: the worse one goes (1: never)
  double w_cutoff = 1e-3;             // in (0, w_gen): RFs below this are not updated or blended
  double forgetting = 0.999;          // initial lambda in (0, 1]
  double final_forgetting = 0.99999;  // lambda's limit in [forgetting, 1]
  double forgetting_tau = 0.9999;     // annealing rate in [0, 1]
  double add_threshold = 0.5;         // in (0, 1]
  Index init_projections = 2;         // R of a new RF, >= 1 (at most max_projections are used)
  Index max_projections = 0;          // in [1, n]; 0 = n
  Index max_receptive_fields = 200;   // per output, >= 1
  double bound = 1.0;                 // >= 0: an RF predicts within its targets' range +- bound * range
  bool replace_at_bound = true;       // at max_receptive_fields, an uncovered sample replaces the RF
                                      // least recently the most activated (false: it creates none)
};

// Throws std::invalid_argument naming the first field out of range.
void validate(const LwprConfig& config);

class LWPR final : public OnlineRegressor {
 public:
  explicit LWPR(const LwprConfig& config);

  const LwprConfig& config() const { return config_; }
  Index n_inputs() const override { return config_.n_inputs; }
  Index n_outputs() const override { return config_.n_outputs; }
  void update(const VectorRef& x, const VectorRef& y) override;
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override;
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) override;
  using OnlineRegressor::predict;
  void save(const std::string& path) const override;
  std::string name() const override { return kRegistryName; }
  static std::unique_ptr<LWPR> load(const std::string& path);

  // Receptive fields of output `output` (in [0, n_outputs)).
  Index n_receptive_fields(Index output) const;
  // RF `k` (in [0, n_receptive_fields(output))) of `output`: its centre (n),
  // distance metric D = M^T M (n x n), number of projections and weighted
  // sample count W.
  Vector center(Index output, Index k) const;
  Matrix distance_metric(Index output, Index k) const;
  Index n_projections(Index output, Index k) const;
  double weight_sum(Index output, Index k) const;
  std::int64_t n_updates() const { return n_updates_; }

  static constexpr const char* kRegistryName = "lwpr";
  static constexpr const char* kArchiveType = "LWPR";
  static constexpr std::uint32_t kArchiveVersion = 2;  // 2: replace_at_bound, last_won

 private:
  // One receptive field; its storage is allocated once (max R columns).
  struct Field {
    Vector c, x0;
    Matrix M;                       // upper triangular, D = M^T M
    Matrix U, P, SZ;                // n x R_max
    Vector beta, SS, SR, SSE;       // R_max
    double beta0 = 0.0, W = 0.0, lambda = 0.0, sum_e_cv2 = 0.0;
    double y_min = 0.0, y_max = 0.0;
    std::int64_t n_data = 0;
    Index n_reg = 0;
    std::int64_t last_won = 0;      // the last update (n_updates_) at which it was the most activated RF
  };
  struct Output {
    std::vector<Field> fields;      // max_receptive_fields slots
    Index n_fields = 0;             // the first n_fields are live
    double mean = 0.0, m2 = 0.0;    // running mean and sum of squares (Welford) of the targets
  };

  void check_x(const VectorRef& x) const;
  const Field& field(Index output, Index k) const;
  void init_field(Field& f, const VectorRef& x, const Matrix* metric) const;
  // w of every live field of output o at x into w_ (dim n_fields).
  void weigh(const Output& out, const VectorRef& x);
  // The field's prediction at x, clipped to its bound.
  double field_predict(const Field& f, const VectorRef& x);
  // Learns (x, y) with weight w; e_cv is the field's error on it before (its leave-one-out error).
  void field_update(Field& f, const VectorRef& x, double y, double w, double e_cv);
  void metric_step(Field& f, const VectorRef& x, double w, double e_cv2);
  static double field_mse(const Field& f) { return f.W > 0.0 ? f.sum_e_cv2 / f.W : 0.0; }
  void remove_field(Output& out, Index k);
  // The slot an uncovered sample gets: the next free one, else (replace_at_bound) the live RF other
  // than `best` least recently the most activated; -1: none.
  Index slot_for_new_field(const Output& out, Index best) const;
  double blend(Index o, const VectorRef& x, double* variance);
  Index max_r() const;

  LwprConfig config_;
  std::vector<Output> outputs_;
  std::int64_t n_updates_ = 0;
  // Working buffers (sized at construction).
  Vector w_, z_, zr_, tmp_;
  Matrix G_, D_;
  Matrix metric_;  // a new RF's metric, copied before its slot is re-initialised
};

}  // namespace myoctl::gp
