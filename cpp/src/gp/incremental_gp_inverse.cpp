// UpdateMode::kInverse of IncrementalGP: Q = K_y⁻¹ stored packed, with a
// deferred rank <= 2 correction (incremental_gp.h has the equations).
#include <algorithm>
#include <cmath>

#include "incremental_gp_strategy.h"

namespace myoctl::gp {

class IncrementalGP::InverseStrategy final : public IncrementalGP::Strategy {
 public:
  void allocate(IncrementalGP& g) const override {
    g.scores_ = false;  // α and diag(Q) are part of the representation
    g.alpha_.resize(g.C_, g.M_);
    g.U_ = Matrix::Zero(g.C_, 2);
  }

  double explain(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const override {
    const Index n = g.n_;
    mean.noalias() = g.alpha_.topRows(n).transpose() * ws.k.head(n);
    // k*ᵀ Q k* with Q = Q_stored + Σ c_r u_r u_rᵀ.
    double quad = g.S_.symmetric_quadratic_form(n, ws.k);
    for (int r = 0; r < g.pending_.rank; ++r) {
      const double a = g.U_.col(r).head(n).dot(ws.k.head(n));
      quad += g.pending_.c[r] * a * a;
    }
    return quad;
  }

  void mean(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const override {
    mean.noalias() = g.alpha_.topRows(g.n_).transpose() * ws.k.head(g.n_);
  }

  void add(IncrementalGP& g, const VectorRef& x, const VectorRef& y) const override {
    const Index n = g.n_;
    const double kappa = g.kernel_->self(x) + g.kernel_->noise_var();
    g.kernel_->cross(x, g.X_.topRows(n), g.k_.head(n));
    const double s = guarded_schur(g, "IncrementalGP.add: non-finite Schur complement after refactor", [&] {
      // q = Q k (v_), in the same pass that applies the deferred correction.
      g.S_.symmetric_update_and_multiply(n, g.pending_, g.U_, g.k_, g.v_);
      g.pending_.rank = 0;
      const double schur = kappa - g.k_.head(n).dot(g.v_.head(n));  // exactly >= σ_n²
      return std::make_pair(schur, static_cast<bool>(std::isfinite(schur)));
    });
    // Eq. (6): α' = [α - q eᵀ/s; eᵀ/s], e = y - αᵀk.
    insert_alpha(g, n, n, g.v_, y, s);
    // Eq. (6): Q' = [Q + q qᵀ/s, -q/s; -qᵀ/s, 1/s]; the new row now, the
    // rank-one correction of the old block with the next pass.
    g.t_.head(n) = (-1.0 / s) * g.v_.head(n);
    g.S_.set_row(n, g.t_, 1.0 / s);
    g.U_.col(0).head(n) = g.v_.head(n);
    g.U_(n, 0) = 0.0;
    g.pending_.rank = n > 0 ? 1 : 0;
    g.pending_.c[0] = 1.0 / s;
    g.X_.row(n) = x.transpose();
    g.Y_.row(n) = y.transpose();
  }

  // Slots and positions coincide in this mode (replace keeps the position,
  // remove shifts both alike), so slot is the position p.
  void replace(IncrementalGP& g, Index p, const VectorRef& x, const VectorRef& y) const override {
    const Index n = g.n_;
    const double kappa = g.kernel_->self(x) + g.kernel_->noise_var();
    g.kernel_->cross(x, g.X_.topRows(n), g.k_.head(n));
    g.k_[p] = 0.0;  // the point in slot p is leaving
    double c = 0.0;
    const double s = guarded_schur(g, "IncrementalGP.replace: inconsistent inverse after refactor", [&] {
      g.S_.symmetric_update_and_multiply(n, g.pending_, g.U_, g.k_, g.t_);  // t = Q k
      g.pending_.rank = 0;
      g.S_.symmetric_column(p, n, g.u_);  // u = Q e_p
      c = g.u_[p];
      // q = Q_{-p} k = t - u (uᵀk)/c (Sherman–Morrison), entry p dropped.
      const double gamma = g.u_.head(n).dot(g.k_.head(n));
      g.v_.head(n) = g.t_.head(n) - (gamma / c) * g.u_.head(n);
      g.v_[p] = 0.0;
      const double schur = kappa - g.k_.head(n).dot(g.v_.head(n));
      const bool valid = c > 0.0 && std::isfinite(c) && std::isfinite(schur);
      return std::make_pair(schur, valid);
    });
    // Removal: α_r = α - u α_pᵀ/c (row p becomes 0).
    g.ebuf_ = g.alpha_.row(p).transpose();
    for (Index m = 0; m < g.M_; ++m) g.alpha_.col(m).head(n) -= (g.ebuf_[m] / c) * g.u_.head(n);
    // Insertion at p, Eq. (6) on the reduced set: e = y - α_rᵀk.
    insert_alpha(g, n, p, g.v_, y, s);
    g.t_.head(n) = (-1.0 / s) * g.v_.head(n);
    g.S_.set_symmetric_row_col(p, n, g.t_, 1.0 / s);
    // Deferred: the old block gets -u uᵀ/c + q qᵀ/s (both zero at p).
    g.U_.col(0).head(n) = g.u_.head(n);
    g.U_(p, 0) = 0.0;
    g.U_.col(1).head(n) = g.v_.head(n);
    g.pending_.rank = 2;
    g.pending_.c[0] = -1.0 / c;
    g.pending_.c[1] = 1.0 / s;
    g.X_.row(p) = x.transpose();
    g.Y_.row(p) = y.transpose();
  }

  void remove(IncrementalGP& g, Index p) const override {
    const Index n = g.n_;
    g.S_.symmetric_update(n, g.pending_, g.U_);
    g.pending_.rank = 0;
    g.S_.symmetric_column(p, n, g.u_);
    double c = g.u_[p];
    if (!(c > 0.0 && std::isfinite(c))) {
      ++g.n_check_refactors_;
      g.refactor();
      g.S_.symmetric_column(p, n, g.u_);
      c = g.u_[p];
      if (!(c > 0.0 && std::isfinite(c))) throw std::runtime_error("IncrementalGP.remove: inconsistent inverse");
    }
    // Sherman–Morrison downdate: Q_{-p} = Q - u uᵀ/c, α_{-p} = α - u α_pᵀ/c.
    g.ebuf_ = g.alpha_.row(p).transpose();
    for (Index m = 0; m < g.M_; ++m) g.alpha_.col(m).head(n) -= (g.ebuf_[m] / c) * g.u_.head(n);
    g.S_.symmetric_remove(p, n, g.u_, -1.0 / c);
  }

  double check_residual(IncrementalGP& g, Index p) const override {
    const Index n = g.n_;
    g.kernel_->cross(g.xbuf_, g.X_.topRows(n), g.t_.head(n));
    g.t_[p] += g.kernel_->noise_var();  // row p of K_y
    g.S_.symmetric_column(p, n, g.u_);  // column p of Q
    for (int r = 0; r < g.pending_.rank; ++r) {
      g.u_.head(n) += (g.pending_.c[r] * g.U_(p, r)) * g.U_.col(r).head(n);
    }
    // (K_y Q)_pp = 1: dimensionless, and not normalised further, since an
    // error of Q along the small eigenvalues of K_y shows up here only
    // scaled down by them.
    const double r1 = std::abs(g.t_.head(n).dot(g.u_.head(n)) - 1.0);
    // α_p = (Q Y)_p: α consistent with Q (a dot product, so its rounding
    // level is eps Σ_i |Q_pi| |Y_i|).
    g.v_.head(n) = g.Y_.topRows(n).rowwise().norm();
    g.mbuf_.noalias() = g.Y_.topRows(n).transpose() * g.u_.head(n);
    const double r2 =
        ratio((g.alpha_.row(p).transpose() - g.mbuf_).norm(), g.u_.head(n).cwiseAbs().dot(g.v_.head(n)));
    return std::max(r1, r2);
  }

  void factorize(const IncrementalGP&, const Eigen::LLT<Matrix>& llt, const MatrixRef& Y,
                 Factors& f) const override {
    const Index n = Y.rows();
    f.S = llt.solve(Matrix::Identity(n, n));
    f.alpha = llt.solve(Y);
  }

  double inverse_diagonal(const IncrementalGP& g, Index p) const override {
    double qd = g.S_.at(p, p);
    for (int r = 0; r < g.pending_.rank; ++r) qd += g.pending_.c[r] * g.U_(p, r) * g.U_(p, r);
    return qd;
  }
};

const IncrementalGP::Strategy& IncrementalGP::Strategy::inverse() {
  static const InverseStrategy instance;
  return instance;
}

}  // namespace myoctl::gp
