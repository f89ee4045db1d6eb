// UpdateMode::kCholesky of IncrementalGP: the lower Cholesky factor L of K_y
// and β = L⁻¹ Y; with the least-change drop policy also α = K_y⁻¹ Y and
// diag(K_y⁻¹) for the drop score (incremental_gp.h has the equations).
#include <algorithm>
#include <cmath>
#include <string>

#include "incremental_gp_strategy.h"

namespace myoctl::gp {

class IncrementalGP::CholeskyStrategy final : public IncrementalGP::Strategy {
 public:
  void allocate(IncrementalGP& g) const override {
    g.scores_ = g.settings_.drop == DropPolicy::kLeastChange;
    g.beta_.resize(g.C_, g.M_);
    if (g.scores_) {
      g.alpha_.resize(g.C_, g.M_);
      g.qdiag_.resize(g.C_);
    }
  }

  double explain(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const override {
    const Index n = g.n_;
    ws.v.head(n) = ws.k.head(n);
    g.S_.solve_lower_in_place(n, ws.v);
    mean.noalias() = g.beta_.topRows(n).transpose() * ws.v.head(n);
    return ws.v.head(n).squaredNorm();
  }

  // α = K_y⁻¹ Y is kept only for the drop score; without it the mean is
  // βᵀ(L⁻¹k*), explain()'s forward solve (its variance term is O(N) more).
  void mean(const IncrementalGP& g, Eigen::Ref<Vector> mean, Workspace& ws) const override {
    if (!g.scores_) {
      explain(g, mean, ws);
      return;
    }
    mean.noalias() = g.alpha_.topRows(g.n_).transpose() * ws.k.head(g.n_);
  }

  void add(IncrementalGP& g, const VectorRef& x, const VectorRef& y) const override {
    const Index n = g.n_;
    const double kappa = g.kernel_->self(x) + g.kernel_->noise_var();
    g.kernel_->cross(x, g.X_.topRows(n), g.k_.head(n));
    const double d2 = guarded_schur(g, "IncrementalGP.add: non-finite Schur complement after refactor", [&] {
      g.v_.head(n) = g.k_.head(n);
      g.S_.solve_lower_in_place(n, g.v_);  // v = L⁻¹ k
      const double schur = kappa - g.v_.head(n).squaredNorm();
      return std::make_pair(schur, static_cast<bool>(std::isfinite(schur)));
    });
    append(g, n, x, y, d2);
  }

  // Deleting position p is a rank-one update of the trailing block of L
  // (Givens rotations, which also update β); the new point is then appended
  // at the end, so the slot moves to the last position.
  void replace(IncrementalGP& g, Index slot, const VectorRef& x, const VectorRef& y) const override {
    const Index n = g.n_;
    const Index p = g.pos_of_slot_[static_cast<std::size_t>(slot)];
    const Index m = n - 1;
    const double sn2 = g.kernel_->noise_var();
    const double kappa = g.kernel_->self(x) + sn2;
    if (g.scores_) downdate_scores(g, p);
    g.remove_position_rows(p);
    // Positions after p move down by one; the slot goes to the end.
    for (Index q = p; q < m; ++q) {
      const Index s = g.slot_of_pos_[static_cast<std::size_t>(q + 1)];
      g.slot_of_pos_[static_cast<std::size_t>(q)] = s;
      g.pos_of_slot_[static_cast<std::size_t>(s)] = q;
    }
    g.slot_of_pos_[static_cast<std::size_t>(m)] = slot;
    g.pos_of_slot_[static_cast<std::size_t>(slot)] = m;
    g.kernel_->cross(x, g.X_.topRows(m), g.k_.head(m));
    g.v_.head(m) = g.k_.head(m);
    // Delete position p from L and β; v = L'⁻¹ k in the same pass.
    g.S_.cholesky_remove(p, n, g.beta_.topRows(n), &g.v_, g.work_);
    g.n_ = m;  // consistent model of m points while the new one is appended
    double d2 = kappa - g.v_.head(m).squaredNorm();
    if (!(d2 >= 0.5 * sn2 && std::isfinite(d2))) {
      ++g.n_check_refactors_;
      g.refactor();
      g.v_.head(m) = g.k_.head(m);
      g.S_.solve_lower_in_place(m, g.v_);
      d2 = kappa - g.v_.head(m).squaredNorm();
      if (!std::isfinite(d2)) {
        // Leave a consistent model of the other m points rather than a broken
        // one: the slot (now at position m) leaves the maps.
        g.n_ = n;
        g.remove_from_maps(slot, m);
        g.n_ = m;
        throw std::runtime_error("IncrementalGP.replace: non-finite Schur complement after refactor; slot " +
                                 std::to_string(slot) + " was removed");
      }
      if (d2 < 0.5 * sn2) {
        d2 = sn2;
        ++g.n_schur_clamps_;
      }
    }
    append(g, m, x, y, d2);
    g.n_ = n;
  }

  void remove(IncrementalGP& g, Index p) const override {
    if (g.scores_) downdate_scores(g, p);
    g.S_.cholesky_remove(p, g.n_, g.beta_.topRows(g.n_), nullptr, g.work_);
  }

  double check_residual(IncrementalGP& g, Index p) const override {
    const Index len = p + 1;
    for (Index j = 0; j < len; ++j) g.t_[j] = g.S_.at(p, j);  // row p of L
    const double kpp = g.kernel_->self(g.xbuf_) + g.kernel_->noise_var();
    const double r1 = std::abs(g.t_.head(len).squaredNorm() - kpp) / kpp;
    g.v_.head(len) = g.beta_.topRows(len).rowwise().norm();
    g.mbuf_.noalias() = g.beta_.topRows(len).transpose() * g.t_.head(len);
    const double r2 = ratio((g.Y_.row(p).transpose() - g.mbuf_).norm(),
                            g.Y_.row(p).norm() + g.t_.head(len).cwiseAbs().dot(g.v_.head(len)));
    return std::max(r1, r2);
  }

  void factorize(const IncrementalGP& g, const Eigen::LLT<Matrix>& llt, const MatrixRef& Y,
                 Factors& f) const override {
    const Index n = Y.rows();
    f.S = llt.matrixL();
    f.beta = llt.matrixL().solve(Y);
    if (g.scores_) {
      f.alpha = llt.solve(Y);
      const Matrix Linv = llt.matrixL().solve(Matrix::Identity(n, n));
      f.qdiag = Linv.colwise().squaredNorm().transpose();
    }
  }

  double inverse_diagonal(const IncrementalGP& g, Index p) const override { return g.qdiag_[p]; }

 private:
  // Row append at position pos with v_ = L⁻¹ k and Schur complement d2:
  // L' = [L 0; vᵀ d], β' = [β; (y - βᵀv)/d], d = sqrt(d2).
  static void append(IncrementalGP& g, Index pos, const VectorRef& x, const VectorRef& y, double d2) {
    const double d = std::sqrt(d2);
    g.mbuf_.noalias() = g.beta_.topRows(pos).transpose() * g.v_.head(pos);
    g.beta_.row(pos) = ((y - g.mbuf_) / d).transpose();
    if (g.scores_) append_scores(g, pos, y, d2);
    g.S_.set_row(pos, g.v_, d);
    g.X_.row(pos) = x.transpose();
    g.Y_.row(pos) = y.transpose();
  }

  // With scores: α and diag(K_y⁻¹) after appending a point at position pos
  // (k_ = k(x, X) over positions 0..pos-1, v_ = L⁻¹ k_, L of order pos, s
  // the Schur complement).
  static void append_scores(IncrementalGP& g, Index pos, const VectorRef& y, double s) {
    // q = K_y⁻¹ k = L⁻ᵀ v; then Eq. (6) for α and diag(K_y⁻¹).
    g.t_.head(pos) = g.v_.head(pos);
    g.S_.solve_lower_transposed_in_place(pos, g.t_);
    insert_alpha(g, pos, pos, g.t_, y, s);
    g.qdiag_.head(pos) += (1.0 / s) * g.t_.head(pos).cwiseAbs2();
    g.qdiag_[pos] = 1.0 / s;
  }

  // With scores: u_ = K_y⁻¹ e_p, then α and diag(K_y⁻¹) of the set without
  // p (rows != p).
  static void downdate_scores(IncrementalGP& g, Index p) {
    const Index n = g.n_;
    g.u_.head(n).setZero();
    g.u_[p] = 1.0;
    g.S_.solve_lower_in_place(n, g.u_, p);
    g.S_.solve_lower_transposed_in_place(n, g.u_);  // u = K_y⁻¹ e_p
    const double c = g.u_[p];
    g.ebuf_ = g.alpha_.row(p).transpose();
    for (Index m = 0; m < g.M_; ++m) g.alpha_.col(m).head(n) -= (g.ebuf_[m] / c) * g.u_.head(n);
    g.qdiag_.head(n) -= (1.0 / c) * g.u_.head(n).cwiseAbs2();
  }
};

const IncrementalGP::Strategy& IncrementalGP::Strategy::cholesky() {
  static const CholeskyStrategy instance;
  return instance;
}

}  // namespace myoctl::gp
