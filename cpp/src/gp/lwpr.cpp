#include "myoctl/gp/lwpr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "myoctl/core/errors.h"
#include "registry_options.h"

namespace myoctl::gp {
namespace {

constexpr double kTinyStat = 1e-300;   // SS_r below this: the projection has seen nothing yet
constexpr double kRelativeEps = 1e-12;  // added to an RF's mse in the metric step's normaliser
constexpr double kMaxMetricStep = 0.1;  // largest relative change of M per step (Frobenius)
constexpr double kMaxStorageDoubles = static_cast<double>(1 << 27);  // 1 GiB of fields

const bool registered = [] {
  register_regressor(
      LWPR::kRegistryName, LWPR::kArchiveType,
      [](Index n_inputs, Index n_outputs, const RegressorOptions& o) -> std::unique_ptr<OnlineRegressor> {
        if (auto tuned = detail::warmup_if_asked(LWPR::kRegistryName, n_inputs, n_outputs, o,
                                                 detail::TunedFamily::kLwpr)) {
          return tuned;
        }
        const RegressorOptionReader r(
            LWPR::kRegistryName, o,
            {"hyperparameters", "init_d", "learning_rate", "penalty", "w_gen", "w_prune", "w_cutoff", "forgetting", "final_forgetting",
             "forgetting_tau", "add_threshold", "init_projections", "max_projections", "max_receptive_fields",
             "bound", "replace_at_bound"});
        LwprConfig c;
        c.n_inputs = n_inputs;
        c.n_outputs = n_outputs;
        c.init_d = r.real("init_d", c.init_d);
        c.learning_rate = r.real("learning_rate", c.learning_rate);
        c.penalty = r.real("penalty", c.penalty);
        c.w_gen = r.real("w_gen", c.w_gen);
        c.w_prune = r.real("w_prune", c.w_prune);
        c.w_cutoff = r.real("w_cutoff", c.w_cutoff);
        c.forgetting = r.real("forgetting", c.forgetting);
        c.final_forgetting = r.real("final_forgetting", c.final_forgetting);
        c.forgetting_tau = r.real("forgetting_tau", c.forgetting_tau);
        c.add_threshold = r.real("add_threshold", c.add_threshold);
        c.init_projections = r.integer("init_projections", c.init_projections, 1);
        c.max_projections = r.integer("max_projections", c.max_projections, 0);
        c.max_receptive_fields = r.integer("max_receptive_fields", c.max_receptive_fields, 1);
        c.bound = r.real("bound", c.bound);
        c.replace_at_bound = r.flag("replace_at_bound", c.replace_at_bound);
        return std::make_unique<LWPR>(c);
      },
      [](const std::string& path) -> std::unique_ptr<OnlineRegressor> { return LWPR::load(path); });
  return true;
}();

void check_open_unit(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0 && v < 1.0)) throw_argument_error(name, "must be in (0, 1), got " + std::to_string(v));
}

void check_half_open_unit(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0 && v <= 1.0)) throw_argument_error(name, "must be in (0, 1], got " + std::to_string(v));
}

}  // namespace

void validate(const LwprConfig& c) {
  check_at_least("n_inputs", c.n_inputs, 1);
  check_at_least("n_outputs", c.n_outputs, 1);
  check_positive("init_d", c.init_d);
  check_non_negative("learning_rate", c.learning_rate);
  check_non_negative("penalty", c.penalty);
  check_open_unit("w_gen", c.w_gen);
  check_half_open_unit("w_prune", c.w_prune);
  if (!(c.w_prune > c.w_gen)) throw_argument_error("w_prune", "must be above w_gen");
  check_open_unit("w_cutoff", c.w_cutoff);
  if (!(c.w_cutoff < c.w_gen)) throw_argument_error("w_cutoff", "must be below w_gen");
  check_half_open_unit("forgetting", c.forgetting);
  if (!(std::isfinite(c.final_forgetting) && c.final_forgetting >= c.forgetting && c.final_forgetting <= 1.0)) {
    throw_argument_error("final_forgetting", "must be in [forgetting, 1], got " + std::to_string(c.final_forgetting));
  }
  check_in_range("forgetting_tau", c.forgetting_tau, 0.0, 1.0);
  check_half_open_unit("add_threshold", c.add_threshold);
  check_at_least("max_projections", c.max_projections, 0);
  if (c.max_projections > c.n_inputs) {
    throw_argument_error("max_projections", "must be at most n_inputs (" + std::to_string(c.n_inputs) + "), got " +
                                                std::to_string(c.max_projections));
  }
  check_at_least("init_projections", c.init_projections, 1);
  check_at_least("max_receptive_fields", c.max_receptive_fields, 1);
  check_non_negative("bound", c.bound);
  // Every field's storage is allocated at construction: refuse a size no machine here holds (1 GiB), before
  // allocating, with the numbers (an archive's settings are checked by this too).
  const double n = static_cast<double>(c.n_inputs);
  const double r = static_cast<double>(c.max_projections == 0 ? c.n_inputs : c.max_projections);
  const double doubles = static_cast<double>(c.n_outputs) * static_cast<double>(c.max_receptive_fields) *
                         (n * n + 3.0 * n * r + 4.0 * r + 2.0 * n);
  if (doubles > kMaxStorageDoubles) {
    throw_argument_error("max_receptive_fields",
                         std::to_string(c.n_outputs) + " outputs x " + std::to_string(c.max_receptive_fields) +
                             " fields of " + std::to_string(c.n_inputs) + " inputs need " +
                             std::to_string(doubles * 8.0 / (1 << 30)) + " GiB, more than the 1 GiB allowed");
  }
}

LWPR::LWPR(const LwprConfig& config) : config_(config) {
  validate(config_);
  (void)registered;
  const Index n = config_.n_inputs, R = max_r();
  outputs_.resize(static_cast<std::size_t>(config_.n_outputs));
  for (Output& out : outputs_) {
    out.fields.resize(static_cast<std::size_t>(config_.max_receptive_fields));
    for (Field& f : out.fields) {
      f.c = Vector::Zero(n);
      f.x0 = Vector::Zero(n);
      f.M = Matrix::Zero(n, n);
      f.U = Matrix::Zero(n, R);
      f.P = Matrix::Zero(n, R);
      f.SZ = Matrix::Zero(n, R);
      f.beta = Vector::Zero(R);
      f.SS = Vector::Zero(R);
      f.SR = Vector::Zero(R);
      f.SSE = Vector::Zero(R);
    }
  }
  w_ = Vector::Zero(config_.max_receptive_fields);
  z_ = Vector::Zero(n);
  zr_ = Vector::Zero(n);
  tmp_ = Vector::Zero(n);
  G_ = Matrix::Zero(n, n);
  D_ = Matrix::Zero(n, n);
  metric_ = Matrix::Zero(n, n);
}

Index LWPR::max_r() const { return config_.max_projections == 0 ? config_.n_inputs : config_.max_projections; }

void LWPR::check_x(const VectorRef& x) const {
  check_size("x", x.size(), config_.n_inputs);
  check_finite("x", x);
  if (!std::isfinite(x.squaredNorm())) throw_argument_error("x", "too large for this model: |x|^2 overflows");
}

void LWPR::init_field(Field& f, const VectorRef& x, const Matrix* metric) const {
  f.c = x;
  f.x0 = x;
  if (metric != nullptr) {
    f.M = *metric;
  } else {
    f.M.setIdentity();
    f.M *= std::sqrt(config_.init_d);
  }
  f.U.setZero();
  f.P.setZero();
  f.SZ.setZero();
  f.beta.setZero();
  f.SS.setZero();
  f.SR.setZero();
  f.SSE.setZero();
  f.beta0 = 0.0;
  f.W = 0.0;
  f.lambda = config_.forgetting;
  f.sum_e_cv2 = 0.0;
  f.n_data = 0;
  f.n_reg = std::min(config_.init_projections, max_r());
  f.last_won = n_updates_;
}

void LWPR::weigh(const Output& out, const VectorRef& x) {
  for (Index k = 0; k < out.n_fields; ++k) {
    const Field& f = out.fields[static_cast<std::size_t>(k)];
    z_ = x - f.c;
    tmp_.noalias() = f.M.triangularView<Eigen::Upper>() * z_;
    w_[k] = std::exp(-0.5 * tmp_.squaredNorm());
  }
}

double LWPR::field_predict(const Field& f, const VectorRef& x) {
  zr_ = x - f.x0;
  double y = f.beta0;
  for (Index r = 0; r < f.n_reg; ++r) {
    const double nu = f.U.col(r).norm();
    const double s = nu > 0.0 ? zr_.dot(f.U.col(r)) / nu : 0.0;
    y += f.beta[r] * s;
    zr_ -= s * f.P.col(r);
  }
  const double range = f.y_max - f.y_min;
  return std::clamp(y, f.y_min - config_.bound * range, f.y_max + config_.bound * range);
}

void LWPR::field_update(Field& f, const VectorRef& x, double y, double w, double e_cv) {
  const double lambda = f.lambda;
  const double W_new = lambda * f.W + w;
  f.x0 = (lambda * f.W * f.x0 + w * x) / W_new;
  f.beta0 = (lambda * f.W * f.beta0 + w * y) / W_new;
  f.W = W_new;
  f.sum_e_cv2 = lambda * f.sum_e_cv2 + w * e_cv * e_cv;
  zr_ = x - f.x0;
  double res = y - f.beta0;
  for (Index r = 0; r < f.n_reg; ++r) {
    f.U.col(r) = lambda * f.U.col(r) + (w * res) * zr_;
    const double nu = f.U.col(r).norm();
    const double s = nu > 0.0 ? zr_.dot(f.U.col(r)) / nu : 0.0;
    f.SS[r] = lambda * f.SS[r] + w * s * s;
    f.SR[r] = lambda * f.SR[r] + w * s * res;
    f.SZ.col(r) = lambda * f.SZ.col(r) + (w * s) * zr_;
    if (f.SS[r] > kTinyStat) {
      f.beta[r] = f.SR[r] / f.SS[r];
      f.P.col(r) = f.SZ.col(r) / f.SS[r];
    }
    zr_ -= s * f.P.col(r);
    res -= s * f.beta[r];
    f.SSE[r] = lambda * f.SSE[r] + w * res * res;
  }
  if (f.n_data == 0) {
    f.y_min = f.y_max = y;
  } else {
    f.y_min = std::min(f.y_min, y);
    f.y_max = std::max(f.y_max, y);
  }
  ++f.n_data;
  // Another projection while the last one still halves (add_threshold) the residual of the one before,
  // once the field has 10 samples per projection.
  if (f.n_reg >= 2 && f.n_reg < max_r() && f.n_data >= 10 * f.n_reg &&
      f.SSE[f.n_reg - 1] < config_.add_threshold * f.SSE[f.n_reg - 2]) {
    ++f.n_reg;  // its statistics are zero since init_field
  }
  f.lambda = config_.forgetting_tau * lambda + (1.0 - config_.forgetting_tau) * config_.final_forgetting;
}

void LWPR::metric_step(Field& f, const VectorRef& x, double w, double e_cv2) {
  const Index n = config_.n_inputs;
  const double mse = field_mse(f);
  const double dJ_dw = (e_cv2 - mse) / (f.W * (mse + kRelativeEps));
  z_ = x - f.c;
  tmp_.noalias() = f.M.triangularView<Eigen::Upper>() * z_;
  // dJ/dM = dJ/dw * dw/dM, dw/dM = -w (M z) z^T.
  G_.noalias() = (-w * dJ_dw) * tmp_ * z_.transpose();
  if (config_.penalty > 0.0) {
    // d(gamma / n sum D_ij^2)/dM = 4 gamma / n M D, D = M^T M (M's lower triangle is zero).
    D_.noalias() = f.M.transpose() * f.M;
    G_.noalias() += (4.0 * config_.penalty / static_cast<double>(n)) * f.M * D_;
  }
  G_.triangularView<Eigen::StrictlyLower>().setZero();
  const double step = config_.learning_rate * G_.norm();
  const double limit = kMaxMetricStep * f.M.norm();
  const double scale = step > limit ? limit / step : 1.0;
  f.M.noalias() -= (config_.learning_rate * scale) * G_;
  const double floor = 1e-3 * std::sqrt(config_.init_d);
  for (Index i = 0; i < n; ++i) f.M(i, i) = std::max(f.M(i, i), floor);
}

void LWPR::remove_field(Output& out, Index k) {
  const Index last = out.n_fields - 1;
  if (k != last) std::swap(out.fields[static_cast<std::size_t>(k)], out.fields[static_cast<std::size_t>(last)]);
  --out.n_fields;
}

Index LWPR::slot_for_new_field(const Output& out, Index best) const {
  if (out.n_fields < config_.max_receptive_fields) return out.n_fields;
  if (!config_.replace_at_bound) return -1;
  Index oldest = -1;
  for (Index k = 0; k < out.n_fields; ++k) {
    if (k == best) continue;
    if (oldest < 0 || out.fields[static_cast<std::size_t>(k)].last_won <
                          out.fields[static_cast<std::size_t>(oldest)].last_won) {
      oldest = k;
    }
  }
  return oldest;
}

void LWPR::update(const VectorRef& x, const VectorRef& y) {
  check_x(x);
  check_size("y", y.size(), config_.n_outputs);
  check_finite("y", y);
  if (!std::isfinite(y.squaredNorm())) throw_argument_error("y", "too large for this model: |y|^2 overflows");
  ++n_updates_;
  for (Index o = 0; o < config_.n_outputs; ++o) {
    Output& out = outputs_[static_cast<std::size_t>(o)];
    const double yo = y[o];
    const double delta = yo - out.mean;
    out.mean += delta / static_cast<double>(n_updates_);
    out.m2 += delta * (yo - out.mean);

    weigh(out, x);
    Index best = -1, second = -1;
    for (Index k = 0; k < out.n_fields; ++k) {
      if (best < 0 || w_[k] > w_[best]) {
        second = best;
        best = k;
      } else if (second < 0 || w_[k] > w_[second]) {
        second = k;
      }
    }
    for (Index k = 0; k < out.n_fields; ++k) {
      const double w = w_[k];
      if (w <= config_.w_cutoff) continue;
      Field& f = out.fields[static_cast<std::size_t>(k)];
      const double e_cv = yo - field_predict(f, x);
      field_update(f, x, yo, w, e_cv);
      if (config_.learning_rate > 0.0 && f.n_data >= 2 * config_.n_inputs + 10) metric_step(f, x, w, e_cv * e_cv);
    }
    if (best >= 0 && w_[best] > config_.w_cutoff) out.fields[static_cast<std::size_t>(best)].last_won = n_updates_;
    const bool covered = best >= 0 && w_[best] >= config_.w_gen;
    const Index slot = covered ? -1 : slot_for_new_field(out, best);
    if (slot >= 0) {
      // Copied first: at the bound the slot is a live RF's.
      if (best >= 0) metric_ = out.fields[static_cast<std::size_t>(best)].M;
      Field& f = out.fields[static_cast<std::size_t>(slot)];
      init_field(f, x, best >= 0 ? &metric_ : nullptr);
      field_update(f, x, yo, 1.0, 0.0);
      if (slot == out.n_fields) ++out.n_fields;
    }
    // Uncovered, w_[second] < w_gen < w_prune: a replaced slot is never looked at here.
    if (second >= 0 && w_[second] > config_.w_prune) {
      const Field& a = out.fields[static_cast<std::size_t>(best)];
      const Field& b = out.fields[static_cast<std::size_t>(second)];
      remove_field(out, field_mse(a) >= field_mse(b) ? best : second);
    }
  }
}

double LWPR::blend(Index o, const VectorRef& x, double* variance) {
  Output& out = outputs_[static_cast<std::size_t>(o)];
  weigh(out, x);
  double sw = 0.0, sy = 0.0, sq = 0.0;
  for (Index k = 0; k < out.n_fields; ++k) {
    const double w = w_[k];
    if (w <= config_.w_cutoff) continue;
    const Field& f = out.fields[static_cast<std::size_t>(k)];
    const double yk = field_predict(f, x);
    sw += w;
    sy += w * yk;
    sq += w * (field_mse(f) + yk * yk);
  }
  if (sw <= 0.0) {
    if (variance != nullptr) *variance = n_updates_ > 1 ? out.m2 / static_cast<double>(n_updates_ - 1) : 1.0;
    return out.mean;
  }
  const double y = sy / sw;
  if (variance != nullptr) *variance = std::max(sq / sw - y * y, 0.0);
  return y;
}

double LWPR::predict_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
  check_x(x);
  check_size("mean", mean.size(), config_.n_outputs);
  double total = 0.0;
  for (Index o = 0; o < config_.n_outputs; ++o) {
    double v = 0.0;
    mean[o] = blend(o, x, &v);
    total += v;
  }
  return total / static_cast<double>(config_.n_outputs);
}

void LWPR::predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean) {
  check_x(x);
  check_size("mean", mean.size(), config_.n_outputs);
  for (Index o = 0; o < config_.n_outputs; ++o) mean[o] = blend(o, x, nullptr);
}

Index LWPR::n_receptive_fields(Index output) const {
  check_in_range("output", static_cast<double>(output), 0.0, static_cast<double>(config_.n_outputs - 1));
  return outputs_[static_cast<std::size_t>(output)].n_fields;
}

const LWPR::Field& LWPR::field(Index output, Index k) const {
  const Index n = n_receptive_fields(output);
  if (k < 0 || k >= n) {
    throw_argument_error("k", "must be in [0, " + std::to_string(n) + "), got " + std::to_string(k));
  }
  return outputs_[static_cast<std::size_t>(output)].fields[static_cast<std::size_t>(k)];
}

Vector LWPR::center(Index output, Index k) const { return field(output, k).c; }

Matrix LWPR::distance_metric(Index output, Index k) const {
  const Matrix& M = field(output, k).M;
  return M.transpose() * M;
}

Index LWPR::n_projections(Index output, Index k) const { return field(output, k).n_reg; }

double LWPR::weight_sum(Index output, Index k) const { return field(output, k).W; }

namespace {

std::string field_key(Index o, Index k, const char* name) {
  return "o" + std::to_string(o) + ".rf" + std::to_string(k) + "." + name;
}

}  // namespace

void LWPR::save(const std::string& path) const {
  ArchiveWriter w(kArchiveType, kArchiveVersion);
  const LwprConfig& c = config_;
  w.put("n_inputs", static_cast<std::int64_t>(c.n_inputs));
  w.put("n_outputs", static_cast<std::int64_t>(c.n_outputs));
  w.put("init_d", c.init_d);
  w.put("learning_rate", c.learning_rate);
  w.put("penalty", c.penalty);
  w.put("w_gen", c.w_gen);
  w.put("w_prune", c.w_prune);
  w.put("w_cutoff", c.w_cutoff);
  w.put("forgetting", c.forgetting);
  w.put("final_forgetting", c.final_forgetting);
  w.put("forgetting_tau", c.forgetting_tau);
  w.put("add_threshold", c.add_threshold);
  w.put("init_projections", static_cast<std::int64_t>(c.init_projections));
  w.put("max_projections", static_cast<std::int64_t>(c.max_projections));
  w.put("max_receptive_fields", static_cast<std::int64_t>(c.max_receptive_fields));
  w.put("bound", c.bound);
  w.put("replace_at_bound", static_cast<std::int64_t>(c.replace_at_bound ? 1 : 0));
  w.put("n_updates", n_updates_);
  for (Index o = 0; o < c.n_outputs; ++o) {
    const Output& out = outputs_[static_cast<std::size_t>(o)];
    const std::string p = "o" + std::to_string(o) + ".";
    w.put(p + "n_fields", static_cast<std::int64_t>(out.n_fields));
    w.put(p + "mean", out.mean);
    w.put(p + "m2", out.m2);
    for (Index k = 0; k < out.n_fields; ++k) {
      const Field& f = out.fields[static_cast<std::size_t>(k)];
      w.put(field_key(o, k, "c"), f.c);
      w.put(field_key(o, k, "x0"), f.x0);
      w.put(field_key(o, k, "M"), f.M);
      w.put(field_key(o, k, "U"), f.U);
      w.put(field_key(o, k, "P"), f.P);
      w.put(field_key(o, k, "SZ"), f.SZ);
      w.put(field_key(o, k, "beta"), f.beta);
      w.put(field_key(o, k, "SS"), f.SS);
      w.put(field_key(o, k, "SR"), f.SR);
      w.put(field_key(o, k, "SSE"), f.SSE);
      w.put(field_key(o, k, "beta0"), f.beta0);
      w.put(field_key(o, k, "W"), f.W);
      w.put(field_key(o, k, "lambda"), f.lambda);
      w.put(field_key(o, k, "sum_e_cv2"), f.sum_e_cv2);
      w.put(field_key(o, k, "y_min"), f.y_min);
      w.put(field_key(o, k, "y_max"), f.y_max);
      w.put(field_key(o, k, "n_data"), f.n_data);
      w.put(field_key(o, k, "n_reg"), static_cast<std::int64_t>(f.n_reg));
      w.put(field_key(o, k, "last_won"), f.last_won);
    }
  }
  w.save(path);
}

std::unique_ptr<LWPR> LWPR::load(const std::string& path) {
  const ArchiveReader r(path, kArchiveType, kArchiveVersion);
  constexpr std::int64_t kMaxDim = 1 << 16;
  LwprConfig c;
  c.n_inputs = r.get_int("n_inputs", 1, kMaxDim);
  c.n_outputs = r.get_int("n_outputs", 1, kMaxDim);
  c.init_d = r.get_double("init_d", kMinPositive, kMaxFinite);
  c.learning_rate = r.get_double("learning_rate", 0.0, kMaxFinite);
  c.penalty = r.get_double("penalty", 0.0, kMaxFinite);
  c.w_gen = r.get_double("w_gen", 0.0, 1.0);
  c.w_prune = r.get_double("w_prune", 0.0, 1.0);
  c.w_cutoff = r.get_double("w_cutoff", 0.0, 1.0);
  c.forgetting = r.get_double("forgetting", 0.0, 1.0);
  c.final_forgetting = r.get_double("final_forgetting", 0.0, 1.0);
  c.forgetting_tau = r.get_double("forgetting_tau", 0.0, 1.0);
  c.add_threshold = r.get_double("add_threshold", 0.0, 1.0);
  c.init_projections = r.get_int("init_projections", 1, kMaxDim);
  c.max_projections = r.get_int("max_projections", 0, c.n_inputs);
  c.max_receptive_fields = r.get_int("max_receptive_fields", 1, kMaxDim);
  c.bound = r.get_double("bound", 0.0, kMaxFinite);
  c.replace_at_bound = r.get_int("replace_at_bound", 0, 1) == 1;
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw FormatError(path + ": the archived settings are invalid: " + e.what());
  }
  auto m = std::make_unique<LWPR>(c);
  const Index n = c.n_inputs, R = m->max_r();
  m->n_updates_ = r.get_int("n_updates", 0, std::numeric_limits<std::int64_t>::max());
  for (Index o = 0; o < c.n_outputs; ++o) {
    Output& out = m->outputs_[static_cast<std::size_t>(o)];
    const std::string p = "o" + std::to_string(o) + ".";
    out.n_fields = r.get_int(p + "n_fields", 0, c.max_receptive_fields);
    out.mean = r.get_double(p + "mean", -kMaxFinite, kMaxFinite);
    out.m2 = r.get_double(p + "m2", 0.0, kMaxFinite);
    for (Index k = 0; k < out.n_fields; ++k) {
      Field& f = out.fields[static_cast<std::size_t>(k)];
      f.c = r.get_vector(field_key(o, k, "c"), n);
      f.x0 = r.get_vector(field_key(o, k, "x0"), n);
      f.M = r.get_matrix(field_key(o, k, "M"), n, n);
      if (f.M.triangularView<Eigen::StrictlyLower>().toDenseMatrix().cwiseAbs().maxCoeff() != 0.0 ||
          f.M.diagonal().minCoeff() <= 0.0) {
        throw FormatError(path + ": entry '" + field_key(o, k, "M") +
                          "': must be upper triangular with a positive diagonal");
      }
      f.U = r.get_matrix(field_key(o, k, "U"), n, R);
      f.P = r.get_matrix(field_key(o, k, "P"), n, R);
      f.SZ = r.get_matrix(field_key(o, k, "SZ"), n, R);
      f.beta = r.get_vector(field_key(o, k, "beta"), R);
      f.SS = r.get_vector(field_key(o, k, "SS"), R);
      f.SR = r.get_vector(field_key(o, k, "SR"), R);
      f.SSE = r.get_vector(field_key(o, k, "SSE"), R);
      if (f.SS.minCoeff() < 0.0 || f.SSE.minCoeff() < 0.0) {
        throw FormatError(path + ": entry '" + field_key(o, k, "SS") + "' or 'SSE': sums of squares must be >= 0");
      }
      f.beta0 = r.get_double(field_key(o, k, "beta0"), -kMaxFinite, kMaxFinite);
      f.W = r.get_double(field_key(o, k, "W"), 0.0, kMaxFinite);
      f.lambda = r.get_double(field_key(o, k, "lambda"), kMinPositive, 1.0);
      f.sum_e_cv2 = r.get_double(field_key(o, k, "sum_e_cv2"), 0.0, kMaxFinite);
      f.y_min = r.get_double(field_key(o, k, "y_min"), -kMaxFinite, kMaxFinite);
      f.y_max = r.get_double(field_key(o, k, "y_max"), f.y_min, kMaxFinite);
      f.n_data = r.get_int(field_key(o, k, "n_data"), 1, std::numeric_limits<std::int64_t>::max());
      f.n_reg = r.get_int(field_key(o, k, "n_reg"), 1, R);
      f.last_won = r.get_int(field_key(o, k, "last_won"), 0, m->n_updates_);
    }
  }
  return m;
}

}  // namespace myoctl::gp
