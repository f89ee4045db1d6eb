#include "myoctl/gp/local_gp_set.h"

#include <algorithm>
#include <numeric>

#include "myoctl/core/archive.h"
#include "myoctl/core/errors.h"
#include "registry_options.h"

namespace myoctl::gp {
namespace {

constexpr std::uint32_t kVersion = 2;  // 2: refactor_lag

IncrementalGPConfig local_settings(const LocalGPSetConfig& s, Index n_inputs) {
  IncrementalGPConfig g = s.model;
  g.n_inputs = n_inputs;
  return g;
}

const LocalGPSetConfig& validated(const LocalGPSetConfig& s, const Kernel& kernel) {
  check_at_least("max_models", s.max_models, 1);
  check_at_least("model.max_points", s.model.max_points, 1);
  check_in_range("min_closeness", s.min_closeness, 0.0, 1.0);
  check_at_least("n_pred", s.n_pred, 1);
  if (s.n_pred > s.max_models) {
    throw_argument_error("n_pred", "must be <= max_models = " + std::to_string(s.max_models) + ", got " +
                                       std::to_string(s.n_pred));
  }
  check_at_least("model.n_outputs", s.model.n_outputs, 1);
  check_at_least("model.n_inputs", s.model.n_inputs, 0);
  if (kernel.n_inputs() == 0 && s.model.n_inputs == 0) {
    throw_argument_error("model.n_inputs", "must be set (>= 1) for a kernel that accepts any input dimension");
  }
  return s;
}

}  // namespace

LocalGPSet::LocalGPSet(const Kernel& kernel, const LocalGPSetConfig& settings)
    : kernel_(kernel.clone()),
      settings_(validated(settings, kernel)),
      D_(settings.model.n_inputs > 0 ? settings.model.n_inputs : kernel.n_inputs()),
      M_(settings.model.n_outputs),
      centre_sum_(settings.max_models, D_),
      centres_(settings.max_models, D_) {
  const IncrementalGPConfig g = local_settings(settings_, D_);
  models_.reserve(static_cast<std::size_t>(settings_.max_models));
  for (Index k = 0; k < settings_.max_models; ++k) models_.push_back(std::make_unique<IncrementalGP>(*kernel_, g));
  old_x_.resize(D_);
  ws_ = make_workspace();
}

LocalGPSet::Workspace LocalGPSet::make_workspace() const {
  return Workspace{Vector(settings_.max_models), std::vector<Index>(static_cast<std::size_t>(settings_.max_models)),
                   Vector(M_), Vector(D_), models_.front()->make_workspace()};
}

Index LocalGPSet::compute_closeness(const VectorRef& x, Workspace& ws) const {
  Index best = 0;
  for (Index k = 0; k < n_models_; ++k) {
    ws.centre = centres_.row(k).transpose();
    ws.w[k] = kernel_->closeness(x, ws.centre);
    if (ws.w[k] > ws.w[best]) best = k;
  }
  return best;
}

void LocalGPSet::update(const VectorRef& x, const VectorRef& y) {
  check_size("x", x.size(), D_);
  check_size("y", y.size(), M_);
  check_finite("x", x);
  check_finite("y", y);
  Index k;
  if (n_models_ == 0) {
    k = -1;
  } else {
    k = compute_closeness(x, ws_);
    if (!(ws_.w[k] > settings_.min_closeness) && n_models_ < settings_.max_models) k = -1;
  }
  if (k < 0) {  // open a new model centred at x
    k = n_models_;
    models_[static_cast<std::size_t>(k)]->add(x, y);
    centre_sum_.row(k) = x.transpose();
    centres_.row(k) = x.transpose();
    ++n_models_;
    return;
  }
  IncrementalGP& g = *models_[static_cast<std::size_t>(k)];
  if (g.size() < g.max_points()) {
    g.add(x, y);
    centre_sum_.row(k) += x.transpose();
  } else {
    const Index i = g.drop_index();
    g.point_into(i, old_x_);
    g.replace(i, x, y);
    centre_sum_.row(k) += (x - old_x_).transpose();
  }
  centres_.row(k) = centre_sum_.row(k) / static_cast<double>(g.size());
}

double LocalGPSet::predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  return blend(x, mean, ws, /*with_variance=*/true);
}

void LocalGPSet::predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  blend(x, mean, ws, /*with_variance=*/false);
}

double LocalGPSet::blend(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws, bool with_variance) const {
  check_size("x", x.size(), D_);
  check_finite("x", x);
  check_size("mean", mean.size(), M_);
  if (ws.w.size() != settings_.max_models || static_cast<Index>(ws.order.size()) != settings_.max_models ||
      ws.mean_k.size() != M_ || ws.centre.size() != D_) {
    throw_argument_error("ws", "was not made by make_workspace() of a set with these settings");
  }
  if (n_models_ == 0) {
    mean.setZero();
    return with_variance ? std::max(kernel_->self(x), settings_.model.variance_floor) : 0.0;
  }
  compute_closeness(x, ws);
  const Index n_sel = std::min(settings_.n_pred, n_models_);
  std::iota(ws.order.begin(), ws.order.begin() + n_models_, Index{0});
  const Vector& w = ws.w;
  std::partial_sort(ws.order.begin(), ws.order.begin() + n_sel, ws.order.begin() + n_models_,
                    [&w](Index a, Index b) { return w[a] > w[b] || (w[a] == w[b] && a < b); });
  double total = 0.0;
  for (Index j = 0; j < n_sel; ++j) total += std::max(w[ws.order[static_cast<std::size_t>(j)]], 0.0);
  const bool equal = !(total > 0.0);
  mean.setZero();
  double var = 0.0;
  for (Index j = 0; j < n_sel; ++j) {
    const Index k = ws.order[static_cast<std::size_t>(j)];
    const double wk = equal ? 1.0 / static_cast<double>(n_sel) : std::max(w[k], 0.0) / total;
    if (wk == 0.0) continue;
    const IncrementalGP& model = *models_[static_cast<std::size_t>(k)];
    if (with_variance) {
      var += wk * model.predict_into(x, ws.mean_k, ws.gp);
    } else {
      model.predict_mean_into(x, ws.mean_k, ws.gp);
    }
    mean += wk * ws.mean_k;
  }
  return with_variance ? std::max(var, settings_.model.variance_floor) : 0.0;
}

const IncrementalGP& LocalGPSet::model(Index k) const {
  if (k < 0 || k >= n_models_) {
    throw_argument_error("k", "must be in [0, " + std::to_string(n_models_) + "), got " + std::to_string(k));
  }
  return *models_[static_cast<std::size_t>(k)];
}

Vector LocalGPSet::centre(Index k) const {
  model(k);  // range check
  return centres_.row(k).transpose();
}

Vector LocalGPSet::closeness(const VectorRef& x) const {
  check_size("x", x.size(), D_);
  check_finite("x", x);
  if (n_models_ == 0) return Vector();
  Workspace ws = make_workspace();
  compute_closeness(x, ws);
  return ws.w.head(n_models_);
}

Index LocalGPSet::size() const {
  Index n = 0;
  for (Index k = 0; k < n_models_; ++k) n += models_[static_cast<std::size_t>(k)]->size();
  return n;
}

double LocalGPSet::refactor_wait_seconds() const {
  double total = 0.0;
  for (Index k = 0; k < n_models_; ++k) total += models_[static_cast<std::size_t>(k)]->refactor_wait_seconds();
  return total;
}

void LocalGPSet::save(const std::string& path) const {
  ArchiveWriter w("LocalGPSet", kVersion);
  kernel_->save(w, "kernel.");
  const LocalGPSetConfig& s = settings_;
  w.put("max_models", static_cast<std::int64_t>(s.max_models));
  w.put("max_points_per_model", static_cast<std::int64_t>(s.model.max_points));
  w.put("min_closeness", s.min_closeness);
  w.put("n_pred", static_cast<std::int64_t>(s.n_pred));
  w.put("n_outputs", static_cast<std::int64_t>(M_));
  w.put("n_inputs", static_cast<std::int64_t>(D_));
  w.put("mode", to_string(s.model.mode));
  w.put("drop", to_string(s.model.drop));
  w.put("refactor_every", static_cast<std::int64_t>(s.model.refactor_every));
  w.put("refactor_lag", static_cast<std::int64_t>(s.model.refactor_lag));
  w.put("check_tolerance", s.model.check_tolerance);
  w.put("variance_floor", s.model.variance_floor);
  w.put("n_models", static_cast<std::int64_t>(n_models_));
  w.put("centre_sum", Matrix(centre_sum_.topRows(n_models_)));
  w.put("centres", Matrix(centres_.topRows(n_models_)));
  for (Index k = 0; k < n_models_; ++k) models_[static_cast<std::size_t>(k)]->save_to(w, "model." + std::to_string(k) + ".");
  w.save(path);
}

std::unique_ptr<LocalGPSet> LocalGPSet::load(const std::string& path) {
  ArchiveReader r(path, "LocalGPSet", kVersion);
  const std::unique_ptr<Kernel> kernel = load_kernel(r, "kernel.");
  LocalGPSetConfig s;
  s.max_models = r.get_int("max_models", 1, kMaxArchivedCount);
  s.model.max_points = r.get_int("max_points_per_model", 1, kMaxArchivedCount);
  s.min_closeness = r.get_double("min_closeness", 0.0, 1.0);
  s.n_pred = r.get_int("n_pred", 1, kMaxArchivedCount);
  s.model.n_outputs = r.get_int("n_outputs", 1, kMaxArchivedCount);
  s.model.n_inputs = r.get_int("n_inputs", 0, kMaxArchivedCount);
  s.model.mode = r.get_parsed("mode", [](const std::string& v) { return parse_update_mode("mode", v); });
  s.model.drop = r.get_parsed("drop", [](const std::string& v) { return parse_drop_policy("drop", v); });
  s.model.refactor_every = r.get_int("refactor_every", 0, kMaxArchivedCount);
  s.model.refactor_lag = r.get_int("refactor_lag", 0, kMaxArchivedCount);
  s.model.check_tolerance = r.get_double("check_tolerance", 0.0, kMaxFinite);
  s.model.variance_floor = r.get_double("variance_floor", 0.0, kMaxFinite);
  // The constructor makes all max_models local models at their capacity
  // (IncrementalGPConfig's memory formula each): bound that first.
  const double K = static_cast<double>(s.max_models), C = static_cast<double>(s.model.max_points);
  const double D = static_cast<double>(s.model.n_inputs > 0 ? s.model.n_inputs : kernel->n_inputs());
  const double M = static_cast<double>(s.model.n_outputs);
  r.check_allocation("LocalGPSet", K * (C * (C + 1.0) / 2.0 + C * (D + 3.0 * M + 8.0) + 2.0 * D + 4.0));
  auto set = r.construct("LocalGPSet", [&] { return std::make_unique<LocalGPSet>(*kernel, s); });
  const Index n_models = r.get_int("n_models", 0, s.max_models);
  set->centre_sum_.topRows(n_models) = r.get_matrix("centre_sum", n_models, set->D_);
  set->centres_.topRows(n_models) = r.get_matrix("centres", n_models, set->D_);
  for (Index k = 0; k < n_models; ++k) {
    auto m = IncrementalGP::load_from(r, "model." + std::to_string(k) + ".", path);
    if (m->max_points() != s.model.max_points || m->n_outputs() != set->M_ || m->n_inputs() != set->D_ ||
        m->size() < 1) {
      r.fail("LocalGPSet: local model " + std::to_string(k) + " does not match the settings");
    }
    set->models_[static_cast<std::size_t>(k)] = std::move(m);
  }
  set->n_models_ = n_models;
  return set;
}

namespace {

[[maybe_unused]] const bool kRegistered = [] {
  register_regressor(
      "local_gp_set", "LocalGPSet",
      [](Index n_inputs, Index n_outputs, const RegressorOptions& o) -> std::unique_ptr<OnlineRegressor> {
        if (auto tuned = detail::warmup_if_asked("local_gp_set", n_inputs, n_outputs, o,
                                                 detail::TunedFamily::kLocalSEKernel)) {
          return tuned;
        }
        const RegressorOptionReader r("local_gp_set", o,
                                      detail::with_kernel_options({"max_models", "max_points_per_model", "min_closeness",
                                                                   "n_pred", "refactor_every", "refactor_lag", "mode",
                                                                   "drop", "variance_floor"}));
        LocalGPSetConfig s;
        s.max_models = r.integer("max_models", s.max_models, 1);
        s.model.max_points = r.integer("max_points_per_model", s.model.max_points, 1);
        s.min_closeness = r.real("min_closeness", s.min_closeness);
        s.n_pred = r.integer("n_pred", s.n_pred, 1);
        s.model.n_outputs = n_outputs;
        s.model.refactor_every = r.integer("refactor_every", s.model.refactor_every, 0);
        s.model.refactor_lag = r.integer("refactor_lag", s.model.refactor_lag, 0);
        s.model.mode = r.choice("mode", parse_update_mode, s.model.mode);
        s.model.drop = r.choice("drop", parse_drop_policy, s.model.drop);
        s.model.variance_floor = r.real("variance_floor", s.model.variance_floor);
        return std::make_unique<LocalGPSet>(detail::se_kernel_from_options(n_inputs, r), s);
      },
      [](const std::string& path) -> std::unique_ptr<OnlineRegressor> { return LocalGPSet::load(path); });
  return true;
}();

}  // namespace

}  // namespace myoctl::gp
