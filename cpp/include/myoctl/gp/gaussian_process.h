// Exact Gaussian-process regression (Rasmussen & Williams, Alg. 2.1).
//
// fit(X, Y) factorises K_y = K(X, X) + σ_n² I = L Lᵀ (Cholesky) and solves
// α = K_y⁻¹ Y (N×M): every output is an independent GP with the shared
// kernel and a zero prior mean. Then, at a query x (dim D), with
// k* = k(x, X) (dim N):
//   mean     μ(x)  = αᵀ k*                       (dim M)
//   variance σ²(x) = k(x, x) - k*ᵀ K_y⁻¹ k*      (latent f, shared by all
//                                                outputs; add noise_var for a
//                                                new observation)
// σ² is clamped at `variance_floor` (>= 0), so it is never negative even when
// rounding makes the difference slightly negative at a training input.
//
// predict_with_grad adds the derivatives with respect to x that the VRC
// controller feeds to NLopt MMA (pam_vrc paper):
//   J_mean_x = αᵀ J_k_x               (M×D)
//   J_var_x  = ∇k(x,x) - 2 J_k_xᵀ K_y⁻¹ k*   (dim D; 0 where the floor is hit)
// with J_k_x (N×D) the kernel's cross_grad_x.
//
// fit allocates; predict_into and predict_with_grad_into do not.
//
// Threading (model and workspace): the const methods only read the model, so
// several threads may predict on one fitted GP at once; the allocation-free
// const calls take a caller-owned Workspace (make_workspace(), one per
// thread), and predict, predict_batch and predict_with_grad make their own.
// The workspace-less predict_into / predict_with_grad_into use the model's
// own workspace (non-const: not concurrently with any other call), and fit
// writes the model (exclusive access).
#pragma once

#include <memory>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"
#include "myoctl/gp/kernel.h"

namespace myoctl::gp {

// Prediction at one query point with derivatives with respect to the input.
struct PredictionWithGrad {
  Vector mean;           // (dim M)
  double variance = 0;   // latent variance, >= variance_floor
  Matrix J_mean_x;       // (M×D) ∂mean/∂x
  Vector J_var_x;        // (dim D) ∂variance/∂x
};

class GaussianProcess {
 public:
  // Per-call scratch of the const predictions (one per thread), sized for
  // the fitted model (N points, D inputs): refit changes N, so a workspace
  // made before a refit is rejected by the next call.
  struct Workspace {
    Vector k;   // k(x, X) (N)
    Vector v;   // L⁻¹ k, then K_y⁻¹ k (N)
    Matrix Jk;  // ∂k(x, X_i)/∂x (N×D)
  };

  explicit GaussianProcess(const Kernel& kernel, double variance_floor = 1e-12);
  GaussianProcess(const GaussianProcess& other);
  GaussianProcess& operator=(const GaussianProcess& other);
  GaussianProcess(GaussianProcess&&) noexcept = default;
  GaussianProcess& operator=(GaussianProcess&&) noexcept = default;

  // X (N×D, N >= 1, D = kernel.n_inputs() unless the kernel takes any D),
  // Y (N×M, M >= 1), both finite. O(N³). Throws std::runtime_error if K_y is
  // not positive definite (duplicate inputs with noise_var = 0).
  void fit(const MatrixRef& X, const MatrixRef& Y);

  bool fitted() const { return n_ > 0; }
  const Kernel& kernel() const { return *kernel_; }
  double variance_floor() const { return variance_floor_; }
  Index n_points() const { return n_; }
  Index n_inputs() const { return X_.cols(); }
  Index n_outputs() const { return alpha_.cols(); }
  const Matrix& X() const { return X_; }
  const Matrix& Y() const { return Y_; }
  const Matrix& alpha() const { return alpha_; }  // K_y⁻¹ Y (N×M)

  // Mean (dim M) and latent variance at x (dim D). Throws StateError
  // before fit.
  Prediction predict(const VectorRef& x) const;
  // A workspace for the fitted model (allocates O(N D)).
  Workspace make_workspace() const;
  // The same into `mean` (dim M); returns the variance. No allocation. `ws`
  // must be made by make_workspace() of this fit (else std::invalid_argument).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;
  // The same with the model's own workspace.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
    return std::as_const(*this).predict_into(x, mean, ws_);
  }
  // The mean alone, αᵀ k(X, x): O(N (D + M)) instead of the O(N²) solve of
  // the variance (benchmarks/gp_bench.py, mean_only). Equal to predict_into's
  // mean; the same checks and workspace; no allocation.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;
  // The same with the model's own workspace.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
    std::as_const(*this).predict_mean_into(x, mean, ws_);
  }
  // The same into a new vector (allocates it and a workspace).
  Vector predict_mean(const VectorRef& x) const;
  // Means (Nq×M) and variances (dim Nq) at the Nq rows of Xq.
  std::pair<Matrix, Vector> predict_batch(const MatrixRef& Xq) const;
  // Means alone (Nq×M): O(Nq N (D + M)) instead of O(Nq N²).
  Matrix predict_mean_batch(const MatrixRef& Xq) const;
  PredictionWithGrad predict_with_grad(const VectorRef& x) const;
  // The same into caller storage (mean dim M, J_mean_x M×D, J_var_x dim D);
  // returns the variance. No allocation; `ws` as for predict_into.
  double predict_with_grad_into(const VectorRef& x, Eigen::Ref<Vector> mean, Eigen::Ref<Matrix> J_mean_x,
                                Eigen::Ref<Vector> J_var_x, Workspace& ws) const;
  // The same with the model's own workspace.
  double predict_with_grad_into(const VectorRef& x, Eigen::Ref<Vector> mean, Eigen::Ref<Matrix> J_mean_x,
                                Eigen::Ref<Vector> J_var_x) {
    return std::as_const(*this).predict_with_grad_into(x, mean, J_mean_x, J_var_x, ws_);
  }

  // Leave-one-out means (Rasmussen & Williams, Eq. 5.12): row i is the mean
  // at X_i of the GP with the same kernel fitted to every point but i,
  //   μ₋ᵢ = T_i − [K_y⁻¹ T]_i / [K_y⁻¹]_ii,
  // for targets T (N×M', finite; T = the fitted Y gives the fit's own
  // leave-one-out predictions). The same numbers as N refits on N − 1
  // points (to rounding), from the one factorisation: O(N³ + N² M').
  // Needs N >= 2 (StateError before fit, std::invalid_argument for T).
  Matrix leave_one_out_means(const MatrixRef& T) const;
  // Leave-one-out predictive variances of the targets (R&W Eq. 5.12, dim N):
  //   σ²₋ᵢ = 1 / [K_y⁻¹]_ii,
  // the variance at X_i of the GP fitted to every point but i, the noise
  // included (as for predicting an observation, not the latent function).
  // O(N³); needs N >= 2 (StateError before fit).
  Vector leave_one_out_variances() const;

  // log p(Y | X, θ) summed over outputs:
  //   -½ Σ_m y_mᵀ α_m - M Σ_i log L_ii - ½ N M log 2π
  double log_marginal_likelihood() const;
  // Its gradient with respect to the kernel's log-hyperparameters (dim P). O(N³).
  Vector log_marginal_likelihood_grad() const;

  // Versioned archive (type "GaussianProcess"): kernel, X, Y, L, α.
  void save(const std::string& path) const;
  static GaussianProcess load(const std::string& path);

 private:
  void require_fitted(const char* what) const;
  void check_workspace(const Workspace& ws) const;
  // Fitted, and the arguments of a prediction (sizes, finiteness, workspace).
  void check_prediction(const char* what, const VectorRef& x, const Eigen::Ref<Vector>& mean,
                        const Workspace& ws) const;

  std::unique_ptr<Kernel> kernel_;
  double variance_floor_;
  Index n_ = 0;
  Matrix X_, Y_;
  Matrix L_;      // lower Cholesky factor of K_y (N×N)
  Matrix alpha_;  // K_y⁻¹ Y (N×M)
  Workspace ws_;  // of the non-const predict_into / predict_with_grad_into, sized by fit
};

}  // namespace myoctl::gp
