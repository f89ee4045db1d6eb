// Sparse-spectrum GP regression, learned online (Lázaro-Gredilla et al. 2010;
// incremental form of Gijsberts & Metta, "Real-time model learning using
// incremental sparse spectrum Gaussian process regression", 2013): the
// baseline the inverse_dynamics paper (Polydoros et al.) compares with.
//
// F random frequencies ω_j ~ N(0, diag(1/l²)) of the SE kernel (Bochner's
// theorem) give the features (dim 2F)
//   φ(x) = sqrt(σ_f²/F) [cos(ω_1ᵀx) … cos(ω_Fᵀx), sin(ω_1ᵀx) … sin(ω_Fᵀx)],
// with φ(x)ᵀφ(z) → k(x, z) as F grows. Bayesian linear regression on φ with
// weight prior N(0, I) and noise σ_n²:
//   A = σ_n² I + Σ φ φᵀ = L Lᵀ,   c = L⁻¹ Σ φ yᵀ   (2F × M)
//   mean(x) = cᵀ z,  variance(x) = σ_n² zᵀz,  z = L⁻¹ φ(x)   (latent variance)
// update() is the rank-one Cholesky update of L with φ by Givens rotations,
// which carry c along (PackedLower::cholesky_update): O(F²) + O(F M), no
// allocation; predict() is one triangular solve, O(F²). The frequencies are
// drawn from `seed` at construction (same seed, same model).
//
// Threading (model and workspace): the const methods only read the model, so
// several threads may predict on one model at once, each with its own
// Workspace (make_workspace()). The non-const predict_into(x, mean) uses a
// workspace the model owns, and update writes the model: both need exclusive
// access.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <string>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"
#include "myoctl/gp/packed_triangle.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::gp {

struct SSGPRConfig {
  // F >= 1 random frequencies (2F features). 300: with an ML-II kernel of
  // short lengthscales (21 standardised inputs of an inverse-dynamics stream)
  // 200 frequencies drifted to 3x the nMSE of 300 over 13,000 samples (issue 17).
  Index n_features = 300;
  Index n_outputs = 1;         // M >= 1
  std::uint64_t seed = 0;      // of the frequencies
  double variance_floor = 1e-12;  // >= 0
};

class SSGPR final : public OnlineRegressor {
 public:
  // Per-call scratch of the const prediction (one per thread).
  struct Workspace {
    Vector phi;     // φ(x), then L⁻¹ φ (2F)
    Vector angles;  // ωᵀx (F)
  };

  // The kernel's noise_var must be > 0.
  SSGPR(const SEKernel& kernel, const SSGPRConfig& settings);

  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return M_; }
  void update(const VectorRef& x, const VectorRef& y) override;
  // The const predict_into below with the model's own workspace (so not
  // concurrently with any other call on this model).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    return std::as_const(*this).predict_into(x, mean, ws_);
  }
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    std::as_const(*this).predict_mean_into(x, mean, ws_);
  }
  void save(const std::string& path) const override;
  std::string name() const override { return "ssgpr"; }
  static std::unique_ptr<SSGPR> load(const std::string& path);

  // A workspace for the const predict_into (allocates 3F doubles).
  Workspace make_workspace() const;
  // Mean into `mean` (dim M); returns the variance. No allocation; `ws`
  // (from make_workspace() of a model with this n_features, else
  // std::invalid_argument) is written. Thread-safe with one workspace per
  // thread.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;
  // The mean alone, for the OnlineRegressor interface: it costs what
  // predict_into costs (the O(F²) solve z = L⁻¹ φ gives both; the variance is
  // |z|², O(F) more). Equal to predict_into's mean.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
    predict_into(x, mean, ws);
  }

  const SEKernel& kernel() const { return kernel_; }
  const SSGPRConfig& settings() const { return settings_; }
  Index n_features() const { return F_; }
  Index n_samples() const { return n_samples_; }
  // The frequencies (F×D), in inverse input units.
  const Matrix& frequencies() const { return omega_; }
  // The features φ(x) (dim 2F).
  Vector features(const VectorRef& x) const;
  // Posterior mean of the weights, A⁻¹ Σ φ yᵀ (2F × M).
  Matrix weights() const;

 private:
  // φ(x) into phi (2F), with angles (F) as scratch.
  void features_into(const VectorRef& x, Eigen::Ref<Vector> phi, Eigen::Ref<Vector> angles) const;

  SEKernel kernel_;
  SSGPRConfig settings_;
  Index D_, M_, F_;
  Matrix omega_;   // (F×D)
  double scale_;   // sqrt(σ_f²/F)
  PackedLower L_;  // order 2F
  Matrix c_;       // (2F × M)
  Index n_samples_ = 0;
  Vector work_, ybuf_;  // scratch of update (2F, M)
  Workspace ws_;        // of update and the non-const predict_into
};

}  // namespace myoctl::gp
