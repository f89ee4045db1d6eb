// The tracking paper's online GP: a GP over at most max_points stored points
// that learns one sample at a time in O(N²) (Hartmann et al.; Eq. 6 below is
// the block-inversion update of that paper).
//
// The N stored points share one kernel, one noise variance σ_n² and one
// factorisation of K_y = K(X, X) + σ_n² I across all M outputs (the paper
// shares hyperparameters across muscles): the prediction vector α = K_y⁻¹ Y
// is N×M. Two representations of K_y, chosen by `mode`, behind one interface
// (one private strategy class each: cpp/src/gp/incremental_gp_inverse.cpp,
// incremental_gp_cholesky.cpp):
//
// UpdateMode::kInverse (the paper's): Q = K_y⁻¹, stored packed (half the
//   memory of a square matrix).
//   add      Eq. (6), block inversion with one Schur complement, no matrix
//            inversion: with k = k(x, X), κ = k(x, x) + σ_n², q = Q k,
//            s = κ - kᵀq,
//              Q' = [Q + q qᵀ/s, -q/s; -qᵀ/s, 1/s],
//              α' = [α - q eᵀ/s; eᵀ/s],  e = y - αᵀk (the prediction error).
//   replace  slot i: removing point i is the Sherman–Morrison rank-one
//            downdate Q - u uᵀ/u_i (u = Q e_i, the inverse of Eq. 6) with
//            α - u α_i/u_i; inserting the new point at slot i is Eq. (6) on
//            the reduced set. Both are applied in one rank-2 pass.
//   The rank-one (add) or rank-two (replace) correction of the old block is
//   deferred and fused into the next operation's pass over Q, so that add
//   and replace each read and write the stored Q exactly once: Q is kept as
//   Q_stored + Σ c_r u_r u_rᵀ (rank <= 2), which predict accounts for in O(N).
// UpdateMode::kCholesky: the lower Cholesky factor L of K_y and β = L⁻¹ Y.
//   add      row append: v = L⁻¹k, d = sqrt(κ - vᵀv), L' = [L 0; vᵀ d],
//            β' = [β; (y - βᵀv)/d].
//   replace  deleting row/column p from K_y is a rank-one Cholesky update of
//            the trailing block (Givens rotations, which also update β), then
//            the new point is appended; one read/write pass plus the fused
//            forward substitution.
//   mean = βᵀ(L⁻¹k*), variance = k** - |L⁻¹k*|².
// Which mode: on well-conditioned data both agree with an exact GP to
// ~1e-11 after 20,000 updates. When K_y is ill conditioned (small noise,
// smooth input streams such as robot trajectories) each inverse update
// divides by a Schur complement computed with cancellation, and the inverse
// mode keeps only ~1e-4 relative accuracy of the mean (refactoring does not
// help: one update loses it again), while the Cholesky mode stays at ~1e-9
// (benchmarks/gp_bench.py, "trajectory"). Prefer kCholesky there.
//
// Drop policy (which point update() replaces once full, a constructor
// argument): kOldest, the point stored longest ago; kLeastChange, the point
// whose removal changes the model least: the smallest leave-one-out residual
// |α_j| / (K_y⁻¹)_jj (Csató & Opper's deletion score; |·| the norm over the M
// outputs). In Cholesky mode kLeastChange also keeps α and diag(K_y⁻¹) up to
// date, which costs two more O(N²) triangular solves per add.
//
// Drift control: refactor() rebuilds the representation from the stored
// points (O(N³)); it runs automatically every `refactor_every` updates and
// whenever the cheap O(N (D + M)) check after each update fails. The check
// takes one stored point j in turn (not the one just written, which Eq. 6
// makes consistent by construction) and measures
//   inverse:  |(K_y Q)_jj - 1|  and  |α_j - (Q Y)_j| / Σ_i |Q_ji| |Y_i|,
//   Cholesky: |(L Lᵀ)_jj - K_jj| / K_jj  and  |Y_j - (L β)_j| / (|Y_j| + Σ_i |L_ji| |β_i|)
// (|·| over the M outputs), and fails above
//   max(check_tolerance, 100 × the largest residual right after the last
//   refactor) × check_scale.
// check_scale starts at 1 and grows ×10 each time the check fails within 16
// updates of a refactor: at a conditioning where a single inverse update
// already loses more than the tolerance (low noise, smooth input streams; see
// benchmarks/gp_bench.py), rebuilding cannot help and would only turn every
// update into an O(N³) one. A Schur complement s below σ_n²/2 (exactly,
// s >= σ_n²) also triggers a refactor before the update is applied.
//
// Bounded rebuild (refactor_lag > 0): a rebuild is O(N³) (about 10 ms at
// N = 400 and 1 s at N = 3000 here), far beyond one control period. With a
// lag the update that asks for it only copies the points (O(N (D + M))) and
// starts a worker thread that builds a fresh model of them; the live model
// keeps updating on its drifted representation (and skips its checks) and
// logs each add/replace/remove by position; the worker, once it has fitted,
// replays the logged operations on the fresh model as they arrive (each an
// ordinary O(N²) update, off the control thread). The `refactor_lag`-th
// update after the start closes the log before it changes anything, and the
// fresh factorisation replaces the live one (a swap; the update is then
// applied to it). So the worker has had a whole control period to apply the
// last logged operation, and the swap takes the fresh model at once; the
// update waits only if the worker has not caught up (refactor_wait_seconds()
// counts that time). The live model's old factorisation is freed by the
// next rebuild's worker, not by the update (so with a lag the model holds a
// second factorisation's storage from its first rebuild on: the memory a
// rebuild needs anyway, kept between rebuilds). The swapped-in factorisation is
// bit for bit the one a blocking rebuild at the start followed by the same
// updates would hold. refactor(), fit() and the destructor stop a running
// worker and discard its result. The worker reads only its own copies and
// the log (under the rebuild's own lock), so the threading contract below is
// unchanged.
//
// On 2 cores the worker's O(N³) fit and replay share the memory bus with the
// control thread: the live updates slow down while it runs (benchmarks/
// gp_bench.py, sliding_window, measures the spread).
//
// Predictive variance is the latent variance, clamped at variance_floor >= 0.
//
// Storage for max_points points is allocated at construction; add, replace,
// remove, update and predict never allocate, except when they trigger a
// refactor (which allocates O(N²) temporaries).
//
// Threading (model and workspace, as pinocchio's Model/Data): the const
// methods read the model only, so any number of threads may call them on one
// model at once, each predicting into its own Workspace (make_workspace()).
// The non-const predict_into(x, mean) of OnlineRegressor uses a workspace the
// model owns, and the updates (add, replace, remove, update, fit, refactor)
// write the model: those need exclusive access (no other call running).
//
// The registry's "incremental_gp" (make_regressor; options max_points,
// refactor_every, refactor_lag, mode, drop, variance_floor and the kernel's)
// defaults to max_points 1000 and refactor_lag 400, not this struct's 500 and
// 0: chosen against 500 points on the simulated pick-and-place
// inverse-dynamics stream (tuning seeds 1-3; the README's inverse_dynamics
// section; the tuned learner's window there is 1,000 points). At 1,000
// points a rebuild inside an update took ~240 ms (benchmarks/
// warmup_bench.py), so the default rebuilds in the background (lag 400:
// inverse mode, a 2 ms period; see refactor_lag).
//
// Indices: slot i (0 <= i < size()) names a stored point; add() appends slot
// size(); replace(i) keeps the new point in slot i; remove(i) moves the later
// slots down by one. X() and Y() list the points by slot.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "myoctl/core/online_regressor.h"
#include "myoctl/core/types.h"
#include "myoctl/gp/kernel.h"
#include "myoctl/gp/packed_triangle.h"

namespace myoctl {
class ArchiveWriter;
class ArchiveReader;
}  // namespace myoctl

namespace myoctl::gp {

enum class UpdateMode { kInverse, kCholesky };
enum class DropPolicy { kOldest, kLeastChange };

// "inverse"/"cholesky", "oldest"/"least_change"; the parsers throw
// std::invalid_argument naming `name` and listing the allowed values.
std::string to_string(UpdateMode m);
std::string to_string(DropPolicy p);
UpdateMode parse_update_mode(const std::string& name, const std::string& value);
DropPolicy parse_drop_policy(const std::string& name, const std::string& value);

struct IncrementalGPConfig {
  // Maximum number of stored points N_max, >= 1. Memory: N_max²/2 doubles for
  // the factorisation plus N_max (D + 2M) for points, targets and α/β.
  Index max_points = 500;
  // Output dimension M, >= 1.
  Index n_outputs = 1;
  // Input dimension D; 0 takes the kernel's (a kernel that accepts any D,
  // such as LinearKernel, needs it set).
  Index n_inputs = 0;
  UpdateMode mode = UpdateMode::kInverse;
  DropPolicy drop = DropPolicy::kOldest;
  // Rebuild from scratch after this many add/replace/remove since the last
  // rebuild, >= 0; 0 leaves it to the check.
  Index refactor_every = 1000;
  // Threshold of the cheap consistency check, > 0 (see above).
  double check_tolerance = 1e-6;
  // Background rebuild (see "Bounded rebuild" above), in updates, >= 0. 0:
  // every rebuild runs inside the update that asks for it (O(N³) there). > 0:
  // that update hands a copy of the points to a worker thread and returns;
  // the worker also replays the updates made since, and the `refactor_lag`-th
  // update after it first swaps the rebuilt model in for the drifted
  // representation (waiting for the worker only if it has not caught up). Every update then
  // costs about one ordinary update plus a log entry, and the results are
  // the same whatever the worker's timing. In a loop of period T whose
  // updates take u, choose lag >= fit_time / (T - u) with some margin (the
  // worker fits, then replays the lag's updates): at N = 1000 in inverse
  // mode, T = 2 ms, about 400 (benchmarks/gp_bench.py, sliding_window).
  Index refactor_lag = 0;
  // Lower bound on the predictive variance, >= 0 (squared output units).
  double variance_floor = 1e-12;
};

class IncrementalGP final : public OnlineRegressor {
 public:
  // Per-call scratch of the const prediction (one per thread): two vectors
  // of length max_points. Serves every IncrementalGP of the same max_points.
  struct Workspace {
    Vector k;  // k(x, X) over the stored points
    Vector v;  // L⁻¹ k (Cholesky mode)
  };

  // The kernel is copied. Its noise_var must be > 0 (the updates divide by
  // Schur complements bounded below by it).
  IncrementalGP(const Kernel& kernel, const IncrementalGPConfig& settings);
  // Waits for a background rebuild still running (refactor_lag > 0).
  ~IncrementalGP() override;
  IncrementalGP(const IncrementalGP&) = delete;
  IncrementalGP& operator=(const IncrementalGP&) = delete;

  // ---- OnlineRegressor ----------------------------------------------------
  Index n_inputs() const override { return D_; }
  Index n_outputs() const override { return M_; }
  // add() while size() < max_points, else replace(drop_index(), x, y). O(N²).
  void update(const VectorRef& x, const VectorRef& y) override;
  // The const predict_into below with the model's own workspace (so not
  // concurrently with any other call on this model).
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    return std::as_const(*this).predict_into(x, mean, ws_);
  }
  // The const predict_mean_into below with the model's own workspace.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) override {
    std::as_const(*this).predict_mean_into(x, mean, ws_);
  }
  void save(const std::string& path) const override;
  std::string name() const override { return "incremental_gp"; }

  // ---- the online GP --------------------------------------------------------
  // Appends (x, y) (dims D, M, finite) as slot size(). O(N²). Throws
  // std::runtime_error when size() == max_points.
  void add(const VectorRef& x, const VectorRef& y);
  // Replaces the point in slot i (0 <= i < size()) by (x, y). O(N²).
  void replace(Index i, const VectorRef& x, const VectorRef& y);
  // Deletes the point in slot i; later slots move down by one. O(N²).
  void remove(Index i);
  // Replaces all stored points by the rows of X (N×D, 1 <= N <= max_points)
  // and Y (N×M), in slot order, oldest first. O(N³). On failure the model is
  // unchanged.
  void fit(const MatrixRef& X, const MatrixRef& Y);
  // Rebuilds the representation from the stored points, now (a background
  // rebuild in flight is discarded). O(N³); allocates.
  void refactor();
  // The slot the drop policy would replace now. O(N) or O(N M). StateError
  // with no point stored.
  Index drop_index() const;

  // A workspace for the const predict_into (allocates 2 max_points doubles).
  Workspace make_workspace() const;
  // Mean into `mean` (dim M) and the returned latent variance at x (dim D).
  // O(N²) for the variance, O(N (D + M)) for the rest; no allocation. With
  // no point stored: the prior (mean 0, variance k(x, x)). `ws` is written
  // (made by make_workspace() of a model with this max_points, else
  // std::invalid_argument); thread-safe with one workspace per thread.
  double predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;
  // The mean alone, α_ᵀ k: O(N (D + M)), without the O(N²) of the variance,
  // in inverse mode and in Cholesky mode with the least-change policy (which
  // keeps α); plain Cholesky mode keeps only β = L⁻¹ Y, so its mean still
  // costs the O(N²/2) forward solve. Equal to predict_into's mean up to
  // rounding; the same checks, workspace and threading.
  void predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const;

  Index size() const { return n_; }
  Index max_points() const { return settings_.max_points; }
  const Kernel& kernel() const { return *kernel_; }
  const IncrementalGPConfig& settings() const { return settings_; }
  // The stored inputs (size()×D) and targets (size()×M) by slot (copies).
  Matrix X() const;
  Matrix Y() const;
  // Input of slot i into out (dim D). No allocation.
  void point_into(Index i, Eigen::Ref<Vector> out) const;

  // Diagnostics.
  Index n_refactors() const { return n_refactors_; }              // all rebuilds
  Index n_check_refactors() const { return n_check_refactors_; }  // rebuilds the check asked for
  Index updates_since_refactor() const { return updates_since_refactor_; }
  double last_check_residual() const { return last_check_; }
  // The check's current threshold (see above).
  double check_threshold() const { return check_threshold_ * check_scale_; }
  // Updates whose Schur complement was still below σ_n²/2 right after a
  // refactor (rounding at the limit of double precision) and was set to σ_n²,
  // its exact lower bound.
  Index n_schur_clamps() const { return n_schur_clamps_; }
  // A background rebuild is in flight (refactor_lag > 0): started, not yet
  // swapped in.
  bool refactor_pending() const;
  // Seconds the caller's thread has waited, in all, for a background
  // rebuild that was not finished when its result was due (updates arriving
  // faster than real time, or an overloaded machine; 0 in a paced loop).
  double refactor_wait_seconds() const { return refactor_wait_seconds_; }

  // Saves/loads under key prefix `prefix` of an open archive (LocalGPSet
  // stores its local models this way).
  void save_to(ArchiveWriter& w, const std::string& prefix) const;
  static std::unique_ptr<IncrementalGP> load_from(const ArchiveReader& r, const std::string& prefix,
                                                  const std::string& path);
  static std::unique_ptr<IncrementalGP> load(const std::string& path);

 private:
  // The factorisation of the mode (incremental_gp_strategy.h, private to the
  // class): the mode-specific part of every operation, on this model's
  // state, so that the methods here hold no branch on the mode.
  class Strategy;
  class InverseStrategy;
  class CholeskyStrategy;
  struct Factors;
  Factors factorize(const MatrixRef& X, const MatrixRef& Y) const;
  void commit(Factors&& f);
  void check_sample(const VectorRef& x, const VectorRef& y) const;
  // The arguments of a prediction: sizes, finiteness, the workspace's size.
  void check_prediction(const VectorRef& x, const Eigen::Ref<Vector>& mean, const Workspace& ws) const;
  void check_slot(Index i) const;
  // Counts the update, then refactors if refactor_every says so or the check
  // of the next stored point fails.
  void after_update();
  // A rebuild the drift control asks for: in the background with a lag, else now.
  void request_refactor();
  double check_row(Index p);
  void set_check_baseline();
  void remove_position_rows(Index p);  // X_, Y_, α_, qdiag_ rows p+1.. move up
  void remove_from_maps(Index slot, Index p);
  // Background rebuild (refactor_lag > 0; incremental_gp_background.cpp).
  struct RefactorJob;
  void start_background_refactor();
  // At the start of an add/replace/remove, after its checks: the swap, when
  // the rebuild in flight is due (its `refactor_lag`-th update).
  void finish_background_refactor_if_due();
  // No more operations; `discard`: stop replaying. Returns whether the worker
  // had fitted and applied every logged operation (it touches `fresh` no more).
  bool close_background_log(bool discard);
  void cancel_background_refactor();
  void log_for_background(int kind, Index position, const VectorRef& x, const VectorRef& y);
  void adopt_factorisation(IncrementalGP& fresh);
  Index slot_at(Index position) const { return slot_of_pos_[static_cast<std::size_t>(position)]; }

  std::unique_ptr<Kernel> kernel_;
  IncrementalGPConfig settings_;
  const Strategy* strategy_;  // of settings_.mode; static storage, stateless
  Index D_, M_, C_;
  bool scores_ = false;  // α and diag(K_y⁻¹) kept in Cholesky mode (kLeastChange)
  Index n_ = 0;

  // Points in storage (position) order; C_ rows, the first n_ used.
  Matrix X_, Y_;
  // Inverse mode: Q_stored; Cholesky mode: L.
  PackedLower S_;
  Matrix alpha_;  // K_y⁻¹ Y (C×M): inverse mode, and Cholesky mode with scores
  Matrix beta_;   // L⁻¹ Y (C×M): Cholesky mode
  Vector qdiag_;  // diag(K_y⁻¹) (C): Cholesky mode with scores
  Matrix U_;      // (C×2) pending correction vectors (inverse mode)
  PendingUpdate pending_;

  std::vector<Index> slot_of_pos_, pos_of_slot_;
  std::vector<std::int64_t> stamp_;  // by slot: insertion time
  std::int64_t clock_ = 0;

  Index updates_since_refactor_ = 0;
  Index n_refactors_ = 0, n_check_refactors_ = 0, n_schur_clamps_ = 0;
  Index check_cursor_ = 0;
  Index last_written_ = -1;  // position of the point the last update wrote
  double check_threshold_;
  double check_scale_ = 1.0;
  double last_check_ = 0.0;

  std::unique_ptr<RefactorJob> job_;  // refactor_lag > 0 only
  bool drift_control_ = true;         // off in a background rebuild's fresh model
  double refactor_wait_seconds_ = 0.0;
  bool swapped_ = false;  // the present update swapped a rebuild in: no drift check after it

  // Scratch of the updates, sized at construction.
  Vector k_, v_, t_, u_, work_, xbuf_, mbuf_, ebuf_;
  Workspace ws_;  // of the non-const predict_into
};

}  // namespace myoctl::gp
