// The two factorisations of K_y behind IncrementalGP (UpdateMode::kInverse:
// Q = K_y⁻¹; UpdateMode::kCholesky: L and β = L⁻¹ Y), as one internal
// interface, so that the public class runs the common bookkeeping (checks,
// slot maps, drift control, save/load) without branching on the mode. The
// maths of each operation is documented in incremental_gp.h.
//
// Private to IncrementalGP (a nested class, declared there only by name) and
// to cpp/src/gp: not installed.
//
// A strategy holds no state: the factorisation (S_, alpha_, beta_, qdiag_,
// U_, pending_) stays in the model, so that save/load see one layout in both
// modes and moving a model needs no pointer fix-up. Each mode has one
// immutable instance (for_mode()), shared by every model and thread; the
// model passed in is read (const members) or written (the others) under the
// model's own threading contract. Like the model's updates, the operations
// never allocate except through a refactor.
#pragma once

#include <Eigen/Cholesky>
#include <stdexcept>
#include <utility>

#include "myoctl/gp/incremental_gp.h"

namespace myoctl::gp {

// A representation rebuilt from the stored points (refactor, fit).
struct IncrementalGP::Factors {
  Matrix S;      // inverse: K_y⁻¹; Cholesky: L (lower)
  Matrix alpha;  // K_y⁻¹ Y (when kept)
  Matrix beta;   // L⁻¹ Y (Cholesky)
  Vector qdiag;  // diag(K_y⁻¹) (Cholesky with scores)
};

class IncrementalGP::Strategy {
 public:
  // The instance of `mode` (static storage); inverse() and cholesky() are
  // defined beside their classes.
  static const Strategy& for_mode(UpdateMode mode) {
    return mode == UpdateMode::kInverse ? inverse() : cholesky();
  }
  static const Strategy& inverse();
  static const Strategy& cholesky();

  virtual ~Strategy() = default;

  // Sizes the mode's storage in g and sets g.scores_ (construction only;
  // allocates).
  virtual void allocate(IncrementalGP& g) const = 0;
  // With ws.k.head(n) = k(x*, X) (n = g.n_ >= 1): writes the mean (dim M) and
  // returns the variance the data explain, k*ᵀ K_y⁻¹ k* (the latent variance
  // is k** minus it). No allocation.
  virtual double explain(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const = 0;
  // The mean of explain() alone (same precondition), as cheaply as the
  // mode's factors allow. No allocation.
  virtual void mean(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const = 0;
  // Appends (x, y) at position g.n_ (checked, not full) to the
  // factorisation and to X_, Y_; the caller updates the maps and n_.
  virtual void add(IncrementalGP& g, const VectorRef& x, const VectorRef& y) const = 0;
  // Replaces the point in slot `slot` (checked) by (x, y), maps included;
  // the caller updates the stamp.
  virtual void replace(IncrementalGP& g, Index slot, const VectorRef& x, const VectorRef& y) const = 0;
  // Deletes position p from the factorisation (order n_ -> n_ - 1, later
  // positions move up); the caller moves the point rows and the maps.
  virtual void remove(IncrementalGP& g, Index p) const = 0;
  // The drift residual of stored position p (see incremental_gp.h), with
  // g.xbuf_ = its input. Uses the update scratch.
  virtual double check_residual(IncrementalGP& g, Index p) const = 0;
  // The mode's factors of K_y = llt (order n >= 1) for targets Y (n×M).
  virtual void factorize(const IncrementalGP& g, const Eigen::LLT<Matrix>& llt, const MatrixRef& Y,
                         Factors& f) const = 0;
  // (K_y⁻¹)_pp, the denominator of the least-change drop score.
  virtual double inverse_diagonal(const IncrementalGP& g, Index p) const = 0;

 protected:
  // num/den for a residual that is 0 when both are 0 (nothing to compare).
  static double ratio(double num, double den) { return num == 0.0 ? 0.0 : num / den; }

  // Eq. (6) for α = K_y⁻¹ Y when a point (target y, Schur complement s,
  // q = K_y⁻¹ k over the other points) enters at row `row` of a set whose
  // other points occupy rows 0..n-1 (row itself zero there if row < n):
  // e = y - αᵀk_, α -= q eᵀ/s, α_row = eᵀ/s. Uses mbuf_, ebuf_.
  static void insert_alpha(IncrementalGP& g, Index n, Index row, const Vector& q, const VectorRef& y, double s) {
    g.mbuf_.noalias() = g.alpha_.topRows(n).transpose() * g.k_.head(n);
    g.ebuf_ = y - g.mbuf_;
    for (Index m = 0; m < g.M_; ++m) {
      g.alpha_.col(m).head(n) -= (g.ebuf_[m] / s) * q.head(n);
      g.alpha_(row, m) = g.ebuf_[m] / s;
    }
  }

  // The Schur complement s of an update, guarded against drift:
  // compute() returns {s, valid} (valid: the quantities s is made of are
  // usable, s among them finite). Below σ_n²/2 (exactly, s >= σ_n²) or when
  // invalid, the model is refactored and s computed again; if it is still
  // below, s is clamped to σ_n² (counted), and if still invalid, `what` is
  // thrown (std::runtime_error).
  template <class Compute>
  static double guarded_schur(IncrementalGP& g, const char* what, Compute&& compute) {
    const double sn2 = g.kernel_->noise_var();
    for (int attempt = 0;; ++attempt) {
      const std::pair<double, bool> r = compute();
      if (r.second && r.first >= 0.5 * sn2) return r.first;
      if (attempt == 1) {
        if (!r.second) throw std::runtime_error(what);
        ++g.n_schur_clamps_;
        return sn2;
      }
      ++g.n_check_refactors_;
      g.refactor();
    }
  }
};

}  // namespace myoctl::gp
