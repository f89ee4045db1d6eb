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
  Index n_features = 200;      // F >= 1 random frequencies (2F features)
  Index n_outputs = 1;         // M >= 1
  std::uint64_t seed = 0;      // of the frequencies
  double variance_floor = 1e-12;  // >= 0
};

class SSGPR final : public OnlineRegressor {
 public:
  // The kernel's noise_var must be > 0.
  SSGPR(const SEKernel& kernel, const SSGPRConfig& settings);

  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return M_; }
  void update(const VectorRef& x, const VectorRef& y) override;
  // The const predict_into below (no state changes).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    return std::as_const(*this).predict_into(x, mean);
  }
  void save(const std::string& path) const override;
  std::string name() const override { return "ssgpr"; }
  static std::unique_ptr<SSGPR> load(const std::string& path);

  // Mean into `mean` (dim M); returns the variance. No allocation.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) const;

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
  void features_into(const VectorRef& x, Eigen::Ref<Vector> phi) const;

  SEKernel kernel_;
  SSGPRConfig settings_;
  Index D_, M_, F_;
  Matrix omega_;   // (F×D)
  double scale_;   // sqrt(σ_f²/F)
  PackedLower L_;  // order 2F
  Matrix c_;       // (2F × M)
  Index n_samples_ = 0;
  mutable Vector phi_, z_, work_, ybuf_;
};

}  // namespace myoctl::gp
