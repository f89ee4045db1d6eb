#include "myoctl/gp/incremental_gp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "myoctl/core/archive.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/flush_subnormals.h"
#include "incremental_gp_background.h"
#include "incremental_gp_strategy.h"
#include "registry_options.h"

namespace myoctl::gp {
namespace {

constexpr std::uint32_t kVersion = 2;  // 2: refactor_lag
// A check failing within this many updates of a rebuild widens the check.
constexpr Index kStormUpdates = 16;
// Bound of refactor_lag: its log holds lag + 2 points.
constexpr Index kMaxRefactorLag = 100000;

// Rows p+1..n-1 of every column move up to p..n-2.
void shift_rows_up(Matrix& a, Index p, Index n) {
  const Index len = n - 1 - p;
  if (len <= 0) return;
  for (Index c = 0; c < a.cols(); ++c) {
    double* col = a.col(c).data();
    std::memmove(col + p, col + p + 1, sizeof(double) * static_cast<std::size_t>(len));
  }
}

void shift_up(Vector& v, Index p, Index n) {
  const Index len = n - 1 - p;
  if (len > 0) std::memmove(v.data() + p, v.data() + p + 1, sizeof(double) * static_cast<std::size_t>(len));
}

const IncrementalGPConfig& validated(const IncrementalGPConfig& s, const Kernel& kernel) {
  check_at_least("max_points", s.max_points, 1);
  check_at_least("n_outputs", s.n_outputs, 1);
  check_at_least("n_inputs", s.n_inputs, 0);
  if (kernel.n_inputs() > 0 && s.n_inputs > 0 && s.n_inputs != kernel.n_inputs()) {
    throw_argument_error("n_inputs", "is " + std::to_string(s.n_inputs) + " but the kernel is defined for " +
                                         std::to_string(kernel.n_inputs()) + " inputs");
  }
  if (kernel.n_inputs() == 0 && s.n_inputs == 0) {
    throw_argument_error("n_inputs", "must be set (>= 1) for a kernel that accepts any input dimension");
  }
  check_positive("kernel.noise_var", kernel.noise_var());
  check_at_least("refactor_every", s.refactor_every, 0);
  check_in_range("refactor_lag", s.refactor_lag, 0, kMaxRefactorLag);
  check_positive("check_tolerance", s.check_tolerance);
  check_non_negative("variance_floor", s.variance_floor);
  return s;
}

}  // namespace

std::string to_string(UpdateMode m) { return m == UpdateMode::kInverse ? "inverse" : "cholesky"; }
std::string to_string(DropPolicy p) { return p == DropPolicy::kOldest ? "oldest" : "least_change"; }

UpdateMode parse_update_mode(const std::string& name, const std::string& value) {
  if (value == "inverse") return UpdateMode::kInverse;
  if (value == "cholesky") return UpdateMode::kCholesky;
  throw_argument_error(name, "must be 'inverse' or 'cholesky', got '" + value + "'");
}

DropPolicy parse_drop_policy(const std::string& name, const std::string& value) {
  if (value == "oldest") return DropPolicy::kOldest;
  if (value == "least_change") return DropPolicy::kLeastChange;
  throw_argument_error(name, "must be 'oldest' or 'least_change', got '" + value + "'");
}

IncrementalGP::IncrementalGP(const Kernel& kernel, const IncrementalGPConfig& settings)
    : kernel_(kernel.clone()),
      settings_(validated(settings, kernel)),
      strategy_(&Strategy::for_mode(settings.mode)),
      D_(settings.n_inputs > 0 ? settings.n_inputs : kernel.n_inputs()),
      M_(settings.n_outputs),
      C_(settings.max_points),
      X_(C_, D_),
      Y_(C_, M_),
      S_(C_),
      slot_of_pos_(static_cast<std::size_t>(C_)),
      pos_of_slot_(static_cast<std::size_t>(C_)),
      stamp_(static_cast<std::size_t>(C_)),
      check_threshold_(settings.check_tolerance) {
  strategy_->allocate(*this);
  k_.resize(C_);
  v_.resize(C_);
  t_.resize(C_);
  u_.resize(C_);
  work_.resize(C_ + M_);
  xbuf_.resize(D_);
  mbuf_.resize(M_);
  ebuf_.resize(M_);
  ws_ = make_workspace();
  if (settings_.refactor_lag > 0) job_ = std::make_unique<RefactorJob>(*kernel_, settings_, D_);
}

IncrementalGP::Workspace IncrementalGP::make_workspace() const { return Workspace{Vector(C_), Vector(C_)}; }

// ---- checks -----------------------------------------------------------------

void IncrementalGP::check_sample(const VectorRef& x, const VectorRef& y) const {
  check_size("x", x.size(), D_);
  check_size("y", y.size(), M_);
  check_finite("x", x);
  check_finite("y", y);
  if (!std::isfinite(kernel_->self(x))) throw_argument_error("x", "too large: k(x, x) is not finite");
}

void IncrementalGP::check_slot(Index i) const {
  if (i < 0 || i >= n_) {
    throw_argument_error("i", "must be in [0, " + std::to_string(n_) + "), got " + std::to_string(i));
  }
}

// ---- OnlineRegressor ----------------------------------------------------------

void IncrementalGP::update(const VectorRef& x, const VectorRef& y) {
  if (n_ < C_) {
    add(x, y);
  } else {
    check_sample(x, y);
    replace(drop_index(), x, y);
  }
}

void IncrementalGP::check_prediction(const VectorRef& x, const Eigen::Ref<Vector>& mean, const Workspace& ws) const {
  check_size("x", x.size(), D_);
  check_finite("x", x);
  check_size("mean", mean.size(), M_);
  if (ws.k.size() != C_ || ws.v.size() != C_) {
    throw_argument_error("ws", "was not made by make_workspace() of a model with max_points = " + std::to_string(C_));
  }
}

void IncrementalGP::predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  check_prediction(x, mean, ws);
  if (n_ == 0) {
    mean.setZero();
    return;
  }
  kernel_->cross(x, X_.topRows(n_), ws.k.head(n_));
  strategy_->mean(*this, mean, ws);
}

double IncrementalGP::predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  check_prediction(x, mean, ws);
  const Index n = n_;
  const double prior = kernel_->self(x);
  if (n == 0) {
    mean.setZero();
    return std::max(prior, settings_.variance_floor);
  }
  kernel_->cross(x, X_.topRows(n), ws.k.head(n));
  const double var = prior - strategy_->explain(*this, mean, ws);
  return std::max(var, settings_.variance_floor);
}

// ---- add ----------------------------------------------------------------------

void IncrementalGP::add(const VectorRef& x, const VectorRef& y) {
  check_sample(x, y);
  if (n_ == C_) {
    throw std::runtime_error("IncrementalGP.add: the model is full (max_points = " + std::to_string(C_) +
                             "); use replace() or update()");
  }
  finish_background_refactor_if_due();
  strategy_->add(*this, x, y);
  slot_of_pos_[static_cast<std::size_t>(n_)] = n_;
  pos_of_slot_[static_cast<std::size_t>(n_)] = n_;
  stamp_[static_cast<std::size_t>(n_)] = clock_++;
  last_written_ = n_;
  if (refactor_pending()) log_for_background(RefactorJob::kAdd, n_, x, y);
  ++n_;
  after_update();
}

// ---- replace ------------------------------------------------------------------

void IncrementalGP::replace(Index i, const VectorRef& x, const VectorRef& y) {
  check_slot(i);
  check_sample(x, y);
  finish_background_refactor_if_due();
  const Index position = pos_of_slot_[static_cast<std::size_t>(i)];  // before: Cholesky moves it to the end
  strategy_->replace(*this, i, x, y);
  stamp_[static_cast<std::size_t>(i)] = clock_++;
  last_written_ = pos_of_slot_[static_cast<std::size_t>(i)];
  if (refactor_pending()) log_for_background(RefactorJob::kReplace, position, x, y);
  after_update();
}

void IncrementalGP::remove_position_rows(Index p) {
  const Index n = n_;
  shift_rows_up(X_, p, n);
  shift_rows_up(Y_, p, n);
  if (alpha_.size() > 0) shift_rows_up(alpha_, p, n);
  if (qdiag_.size() > 0) shift_up(qdiag_, p, n);
}

// ---- remove -------------------------------------------------------------------

void IncrementalGP::remove(Index i) {
  check_slot(i);
  finish_background_refactor_if_due();
  const Index n = n_;
  const Index p = pos_of_slot_[static_cast<std::size_t>(i)];
  strategy_->remove(*this, p);
  remove_position_rows(p);
  remove_from_maps(i, p);
  n_ = n - 1;
  last_written_ = -1;
  if (refactor_pending()) log_for_background(RefactorJob::kRemove, p, xbuf_, mbuf_);
  after_update();
}

void IncrementalGP::remove_from_maps(Index slot, Index p) {
  const Index n = n_;
  for (Index q = p; q + 1 < n; ++q) slot_of_pos_[static_cast<std::size_t>(q)] = slot_of_pos_[static_cast<std::size_t>(q + 1)];
  for (Index q = 0; q + 1 < n; ++q) {
    Index& s = slot_of_pos_[static_cast<std::size_t>(q)];
    if (s > slot) --s;
    pos_of_slot_[static_cast<std::size_t>(s)] = q;
  }
  for (Index s = slot; s + 1 < n; ++s) stamp_[static_cast<std::size_t>(s)] = stamp_[static_cast<std::size_t>(s + 1)];
}

// ---- drift control --------------------------------------------------------------

void IncrementalGP::after_update() {
  ++updates_since_refactor_;
  if (!drift_control_) return;
  if (swapped_) {
    swapped_ = false;
    return;
  }
  if (refactor_pending()) {
    ++job_->age;  // the live checks wait for the fresh model
    return;
  }
  if (settings_.refactor_every > 0 && updates_since_refactor_ >= settings_.refactor_every) {
    request_refactor();
    return;
  }
  if (n_ == 0) return;
  // The point just written is consistent by construction (Eq. 6 makes row n
  // of K_y Q exact), so the check looks at another one; with the oldest
  // policy the cursor and the replaced slot advance in step and would
  // otherwise always meet.
  Index p = check_cursor_ % n_;
  if (p == last_written_ && n_ > 1) p = (p + 1) % n_;
  ++check_cursor_;
  last_check_ = check_row(p);
  if (!(last_check_ <= check_threshold_ * check_scale_)) {
    // Failing again this soon after a rebuild means the representation
    // cannot hold the tolerance at this conditioning (a single Eq. 6 update
    // already loses that much): widen the check for good rather than turn
    // every update into an O(N³) rebuild. refactor_every still bounds drift.
    if (updates_since_refactor_ < kStormUpdates && n_refactors_ > 0) check_scale_ *= 10.0;
    ++n_check_refactors_;
    request_refactor();
  }
}

void IncrementalGP::request_refactor() {
  if (job_ != nullptr && n_ > 0) {
    start_background_refactor();
  } else {
    commit(factorize(X_.topRows(n_), Y_.topRows(n_)));
  }
}

double IncrementalGP::check_row(Index p) {
  xbuf_ = X_.row(p).transpose();
  return strategy_->check_residual(*this, p);
}

void IncrementalGP::set_check_baseline() {
  double base = 0.0;
  const Index probes = std::min<Index>(4, n_);
  for (Index j = 0; j < probes; ++j) base = std::max(base, check_row((j * n_) / probes));
  check_threshold_ = std::max(settings_.check_tolerance, 100.0 * base);
}

IncrementalGP::Factors IncrementalGP::factorize(const MatrixRef& X, const MatrixRef& Y) const {
  const FlushSubnormals flush;  // an O(N³) rebuild (core/flush_subnormals.h)
  Factors f;
  const Index n = X.rows();
  if (n == 0) return f;
  Matrix K = kernel_->gram(X);
  K.diagonal().array() += kernel_->noise_var();
  Eigen::LLT<Matrix> llt(K);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("IncrementalGP: K + noise_var*I of the stored points is not positive definite");
  }
  strategy_->factorize(*this, llt, Y, f);
  if (!f.S.allFinite()) throw std::runtime_error("IncrementalGP: refactor produced non-finite values");
  return f;
}

void IncrementalGP::commit(Factors&& f) {
  const Index n = n_;
  if (n > 0) {
    S_.assign_lower(f.S);
    if (f.alpha.size() > 0) alpha_.topRows(n) = f.alpha;
    if (f.beta.size() > 0) beta_.topRows(n) = f.beta;
    if (f.qdiag.size() > 0) qdiag_.head(n) = f.qdiag;
  }
  pending_.rank = 0;
  updates_since_refactor_ = 0;
  ++n_refactors_;
  set_check_baseline();
}

void IncrementalGP::refactor() {
  cancel_background_refactor();
  commit(factorize(X_.topRows(n_), Y_.topRows(n_)));
}

void IncrementalGP::fit(const MatrixRef& X, const MatrixRef& Y) {
  check_at_least("X rows", X.rows(), 1);
  if (X.rows() > C_) {
    throw_argument_error("X", "has " + std::to_string(X.rows()) + " rows, more than max_points = " + std::to_string(C_));
  }
  check_shape("X", X, -1, D_);
  check_shape("Y", Y, X.rows(), M_);
  check_finite("X", X);
  check_finite("Y", Y);
  cancel_background_refactor();
  Factors f = factorize(X, Y);
  const Index n = X.rows();
  X_.topRows(n) = X;
  Y_.topRows(n) = Y;
  for (Index i = 0; i < n; ++i) {
    slot_of_pos_[static_cast<std::size_t>(i)] = i;
    pos_of_slot_[static_cast<std::size_t>(i)] = i;
    stamp_[static_cast<std::size_t>(i)] = clock_++;
  }
  n_ = n;
  commit(std::move(f));
}

// ---- drop policy --------------------------------------------------------------------

Index IncrementalGP::drop_index() const {
  if (n_ == 0) throw StateError("IncrementalGP.drop_index: no point stored");
  if (settings_.drop == DropPolicy::kOldest) {
    Index best = 0;
    for (Index s = 1; s < n_; ++s) {
      if (stamp_[static_cast<std::size_t>(s)] < stamp_[static_cast<std::size_t>(best)]) best = s;
    }
    return best;
  }
  // Smallest leave-one-out residual |α_p| / (K_y⁻¹)_pp.
  Index best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (Index p = 0; p < n_; ++p) {
    const double score = alpha_.row(p).norm() / strategy_->inverse_diagonal(*this, p);
    if (score < best_score) {
      best_score = score;
      best = p;
    }
  }
  return slot_of_pos_[static_cast<std::size_t>(best)];
}

// ---- accessors --------------------------------------------------------------------

Matrix IncrementalGP::X() const {
  Matrix out(n_, D_);
  for (Index s = 0; s < n_; ++s) out.row(s) = X_.row(pos_of_slot_[static_cast<std::size_t>(s)]);
  return out;
}

Matrix IncrementalGP::Y() const {
  Matrix out(n_, M_);
  for (Index s = 0; s < n_; ++s) out.row(s) = Y_.row(pos_of_slot_[static_cast<std::size_t>(s)]);
  return out;
}

void IncrementalGP::point_into(Index i, Eigen::Ref<Vector> out) const {
  check_slot(i);
  check_size("out", out.size(), D_);
  out = X_.row(pos_of_slot_[static_cast<std::size_t>(i)]).transpose();
}

// ---- save / load --------------------------------------------------------------------

namespace {

Vector indices_to_vector(const std::vector<Index>& v, Index n) {
  Vector out(n);
  for (Index i = 0; i < n; ++i) out[i] = static_cast<double>(v[static_cast<std::size_t>(i)]);
  return out;
}

}  // namespace

void IncrementalGP::save_to(ArchiveWriter& w, const std::string& prefix) const {
  const Index n = n_;
  kernel_->save(w, prefix + "kernel.");
  w.put(prefix + "max_points", static_cast<std::int64_t>(C_));
  w.put(prefix + "n_outputs", static_cast<std::int64_t>(M_));
  w.put(prefix + "n_inputs", static_cast<std::int64_t>(D_));
  w.put(prefix + "mode", to_string(settings_.mode));
  w.put(prefix + "drop", to_string(settings_.drop));
  w.put(prefix + "refactor_every", static_cast<std::int64_t>(settings_.refactor_every));
  w.put(prefix + "refactor_lag", static_cast<std::int64_t>(settings_.refactor_lag));
  w.put(prefix + "check_tolerance", settings_.check_tolerance);
  w.put(prefix + "variance_floor", settings_.variance_floor);
  w.put(prefix + "n", static_cast<std::int64_t>(n));
  w.put(prefix + "X", Matrix(X_.topRows(n)));
  w.put(prefix + "Y", Matrix(Y_.topRows(n)));
  w.put(prefix + "S", S_.packed(n));
  if (alpha_.size() > 0) w.put(prefix + "alpha", Matrix(alpha_.topRows(n)));
  if (beta_.size() > 0) w.put(prefix + "beta", Matrix(beta_.topRows(n)));
  if (scores_) w.put(prefix + "qdiag", Vector(qdiag_.head(n)));
  if (U_.size() > 0) w.put(prefix + "U", Matrix(U_.topRows(n)));
  w.put(prefix + "pending_rank", static_cast<std::int64_t>(pending_.rank));
  w.put(prefix + "pending_c0", pending_.c[0]);
  w.put(prefix + "pending_c1", pending_.c[1]);
  w.put(prefix + "slot_of_pos", indices_to_vector(slot_of_pos_, n));
  Vector stamps(n);
  for (Index s = 0; s < n; ++s) stamps[s] = static_cast<double>(stamp_[static_cast<std::size_t>(s)]);
  w.put(prefix + "stamps", stamps);
  w.put(prefix + "clock", static_cast<std::int64_t>(clock_));
  w.put(prefix + "updates_since_refactor", static_cast<std::int64_t>(updates_since_refactor_));
  w.put(prefix + "n_refactors", static_cast<std::int64_t>(n_refactors_));
  w.put(prefix + "n_check_refactors", static_cast<std::int64_t>(n_check_refactors_));
  w.put(prefix + "n_schur_clamps", static_cast<std::int64_t>(n_schur_clamps_));
  w.put(prefix + "check_cursor", static_cast<std::int64_t>(check_cursor_));
  w.put(prefix + "last_written", static_cast<std::int64_t>(last_written_));
  w.put(prefix + "check_threshold", check_threshold_);
  w.put(prefix + "check_scale", check_scale_);
  w.put(prefix + "last_check", last_check_);
}

void IncrementalGP::save(const std::string& path) const {
  ArchiveWriter w("IncrementalGP", kVersion);
  save_to(w, "");
  w.save(path);
}

std::unique_ptr<IncrementalGP> IncrementalGP::load_from(const ArchiveReader& r, const std::string& prefix,
                                                        const std::string& /*path: r names it*/) {
  const auto key = [&](const char* name) { return prefix + name; };
  const std::unique_ptr<Kernel> kernel = load_kernel(r, key("kernel."));
  IncrementalGPConfig s;
  s.max_points = r.get_int(key("max_points"), 1, kMaxArchivedCount);
  s.n_outputs = r.get_int(key("n_outputs"), 1, kMaxArchivedCount);
  s.n_inputs = r.get_int(key("n_inputs"), 0, kMaxArchivedCount);
  s.mode = r.get_parsed(key("mode"), [](const std::string& v) { return parse_update_mode("mode", v); });
  s.drop = r.get_parsed(key("drop"), [](const std::string& v) { return parse_drop_policy("drop", v); });
  s.refactor_every = r.get_int(key("refactor_every"), 0, kMaxArchivedCount);
  s.refactor_lag = r.get_int(key("refactor_lag"), 0, kMaxRefactorLag);
  s.check_tolerance = r.get_double(key("check_tolerance"), 0.0, kMaxFinite);
  s.variance_floor = r.get_double(key("variance_floor"), 0.0, kMaxFinite);
  // The capacity is not bounded by the file: bound what it allocates (the
  // header's memory formula) before constructing.
  const double C = static_cast<double>(s.max_points), M = static_cast<double>(s.n_outputs);
  const double D = static_cast<double>(s.n_inputs > 0 ? s.n_inputs : kernel->n_inputs());
  r.check_allocation("IncrementalGP '" + prefix + "'", C * (C + 1.0) / 2.0 + C * (D + 3.0 * M + 8.0));
  auto gp = r.construct("IncrementalGP '" + prefix + "'",
                              [&] { return std::make_unique<IncrementalGP>(*kernel, s); });
  const Index n = r.get_int(key("n"), 0, gp->C_);
  const Index Dm = gp->D_, Mm = gp->M_;
  gp->X_.topRows(n) = r.get_matrix(key("X"), n, Dm);
  gp->Y_.topRows(n) = r.get_matrix(key("Y"), n, Mm);
  gp->S_.assign_packed(n, r.get_vector(key("S"), n * (n + 1) / 2));
  if (gp->alpha_.size() > 0) gp->alpha_.topRows(n) = r.get_matrix(key("alpha"), n, Mm);
  if (gp->beta_.size() > 0) gp->beta_.topRows(n) = r.get_matrix(key("beta"), n, Mm);
  if (gp->U_.size() > 0) gp->U_.topRows(n) = r.get_matrix(key("U"), n, 2);
  if (gp->scores_) gp->qdiag_.head(n) = r.get_vector(key("qdiag"), n);
  // A pending low-rank correction exists only in inverse mode (U).
  gp->pending_.rank = static_cast<int>(r.get_int(key("pending_rank"), 0, gp->U_.size() > 0 ? 2 : 0));
  gp->pending_.c[0] = r.get_double(key("pending_c0"), -kMaxFinite, kMaxFinite);
  gp->pending_.c[1] = r.get_double(key("pending_c1"), -kMaxFinite, kMaxFinite);
  const std::vector<Index> sop = r.get_permutation(key("slot_of_pos"), n);
  // Every stamp was drawn from the clock before it advanced.
  gp->clock_ = r.get_int(key("clock"), n, kMaxArchivedCount);
  const std::vector<std::int64_t> stamps = r.get_integers(key("stamps"), n, 0, gp->clock_ - 1);
  for (Index q = 0; q < n; ++q) {
    const Index slot = sop[static_cast<std::size_t>(q)];
    gp->slot_of_pos_[static_cast<std::size_t>(q)] = slot;
    gp->pos_of_slot_[static_cast<std::size_t>(slot)] = q;
    gp->stamp_[static_cast<std::size_t>(q)] = stamps[static_cast<std::size_t>(q)];
  }
  gp->n_ = n;
  gp->updates_since_refactor_ = r.get_int(key("updates_since_refactor"), 0, kMaxArchivedCount);
  gp->n_refactors_ = r.get_int(key("n_refactors"), 0, kMaxArchivedCount);
  gp->n_check_refactors_ = r.get_int(key("n_check_refactors"), 0, kMaxArchivedCount);
  gp->n_schur_clamps_ = r.get_int(key("n_schur_clamps"), 0, kMaxArchivedCount);
  gp->check_cursor_ = r.get_int(key("check_cursor"), 0, kMaxArchivedCount);
  gp->last_written_ = r.get_int(key("last_written"), -1, n - 1);
  gp->check_threshold_ = r.get_double(key("check_threshold"), kMinPositive, kMaxFinite);
  gp->check_scale_ = r.get_double(key("check_scale"), 1.0, kMaxFinite);
  gp->last_check_ = r.get_double(key("last_check"), 0.0, kMaxFinite);
  return gp;
}

std::unique_ptr<IncrementalGP> IncrementalGP::load(const std::string& path) {
  ArchiveReader r(path, "IncrementalGP", kVersion);
  return load_from(r, "", path);
}

// ---- registry -------------------------------------------------------------------------

namespace {

[[maybe_unused]] const bool kRegistered = [] {
  register_regressor(
      "incremental_gp", "IncrementalGP",
      [](Index n_inputs, Index n_outputs, const RegressorOptions& o) -> std::unique_ptr<OnlineRegressor> {
        if (auto tuned = detail::warmup_if_asked("incremental_gp", n_inputs, n_outputs, o, detail::TunedFamily::kSEKernel)) {
          return tuned;
        }
        const RegressorOptionReader r("incremental_gp", o,
                                      detail::with_kernel_options({"max_points", "refactor_every", "refactor_lag",
                                                                   "mode", "drop", "variance_floor"}));
        IncrementalGPConfig s;
        s.max_points = 1000;  // the registry's defaults (incremental_gp.h says why)
        s.refactor_lag = 400;
        s.max_points = r.integer("max_points", s.max_points, 1);
        s.n_outputs = n_outputs;
        s.refactor_every = r.integer("refactor_every", s.refactor_every, 0);
        s.refactor_lag = r.integer("refactor_lag", s.refactor_lag, 0);
        s.mode = r.choice("mode", parse_update_mode, s.mode);
        s.drop = r.choice("drop", parse_drop_policy, s.drop);
        s.variance_floor = r.real("variance_floor", s.variance_floor);
        return std::make_unique<IncrementalGP>(detail::se_kernel_from_options(n_inputs, r), s);
      },
      [](const std::string& path) -> std::unique_ptr<OnlineRegressor> { return IncrementalGP::load(path); });
  return true;
}();

}  // namespace

}  // namespace myoctl::gp
