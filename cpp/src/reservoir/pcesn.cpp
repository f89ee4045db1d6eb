#include "myoctl/reservoir/pcesn.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "myoctl/core/archive.h"
#include "myoctl/core/batch_update.h"
#include "myoctl/core/errors.h"

namespace myoctl::reservoir {
namespace {

constexpr std::uint64_t kPcaSeedSalt = 0x5851f42d4c957f2dULL;

// The reservoir's config with its derived fields (pcesn.h) filled in.
EsnConfig esn_config(const PcesnConfig& c) {
  EsnConfig e = c.esn;
  e.n_inputs = c.n_components > 0 ? c.n_components : c.n_inputs;
  e.n_feedback = c.esn.feedback_scale > 0.0 ? c.n_outputs : 0;
  return e;
}

std::optional<HebbianPCA> make_pca(const PcesnConfig& c) {
  if (c.n_components == 0) return std::nullopt;
  HebbianPcaConfig p;
  p.n_inputs = c.n_inputs;
  p.n_components = c.n_components;
  p.learning_rate = c.pca_learning_rate;
  p.decay = c.pca_decay;
  p.activation = c.pca_activation;
  p.seed = c.esn.seed ^ kPcaSeedSalt;
  return HebbianPCA(p);
}

std::unique_ptr<BayesianLinearRegression> make_readout(const PcesnConfig& c) {
  BlrConfig b;
  b.n_features = c.esn.n_units + (c.n_components > 0 ? c.n_components : c.n_inputs) + 1;
  b.n_outputs = c.n_outputs;
  b.prior_var = c.prior_var;
  b.noise_var = c.noise_var;
  b.forgetting = c.forgetting;
  return std::make_unique<BayesianLinearRegression>(b);
}

// The registry options of a PC-ESN ("pcesn") or, without the PCA layer's
// options, of an online ESN ("esn").
PcesnConfig config_from_options(const char* model, Index n_inputs, Index n_outputs, const RegressorOptions& o,
                                bool with_pca) {
  std::vector<std::string> known{"n_units", "spectral_radius", "input_scale", "sparsity", "leak_rate", "activation",
                                 "feedback_scale", "bias_scale", "prior_var", "noise_var", "forgetting", "seed"};
  if (with_pca) known.insert(known.end(), {"n_components", "pca_learning_rate", "pca_decay", "pca_activation"});
  const RegressorOptionReader r(model, o, known);
  const auto activation = [](const std::string& where, const std::string& name) {
    return parse_activation(name, where);
  };
  PcesnConfig c;
  c.n_inputs = n_inputs;
  c.n_outputs = n_outputs;
  c.esn.n_units = r.integer("n_units", c.esn.n_units, 1);
  c.esn.spectral_radius = r.real("spectral_radius", c.esn.spectral_radius);
  c.esn.input_scale = r.real("input_scale", c.esn.input_scale);
  c.esn.sparsity = r.real("sparsity", c.esn.sparsity);
  c.esn.leak_rate = r.real("leak_rate", c.esn.leak_rate);
  c.esn.activation = r.choice("activation", activation, c.esn.activation);
  c.esn.feedback_scale = r.real("feedback_scale", c.esn.feedback_scale);
  c.esn.bias_scale = r.real("bias_scale", c.esn.bias_scale);
  c.prior_var = r.real("prior_var", c.prior_var);
  c.noise_var = r.real("noise_var", c.noise_var);
  c.forgetting = r.real("forgetting", c.forgetting);
  c.esn.seed = r.seed("seed", c.esn.seed);
  if (with_pca) {
    c.n_components = r.integer("n_components", c.n_components, 0);
    c.pca_activation = r.choice("pca_activation", activation, c.pca_activation);
    c.pca_learning_rate = r.real("pca_learning_rate", c.pca_learning_rate);
    c.pca_decay = r.real("pca_decay", c.pca_decay);
  }
  return c;
}

// Registry entries: make_regressor("pcesn" or "esn", n_inputs, n_outputs,
// options); load_regressor() of either archive type.
const bool registered = [] {
  register_regressor(
      PCESN::kRegistryName, PCESN::kArchiveType,
      [](Index n_inputs, Index n_outputs, const RegressorOptions& o) -> std::unique_ptr<OnlineRegressor> {
        return std::make_unique<PCESN>(config_from_options(PCESN::kRegistryName, n_inputs, n_outputs, o, true));
      },
      [](const std::string& path) -> std::unique_ptr<OnlineRegressor> { return PCESN::load(path); });
  register_regressor(
      PCESN::kEsnRegistryName, PCESN::kEsnArchiveType,
      [](Index n_inputs, Index n_outputs, const RegressorOptions& o) -> std::unique_ptr<OnlineRegressor> {
        return PCESN::online_esn(config_from_options(PCESN::kEsnRegistryName, n_inputs, n_outputs, o, false));
      },
      [](const std::string& path) -> std::unique_ptr<OnlineRegressor> { return PCESN::load(path); });
  return true;
}();

}  // namespace

void validate(const PcesnConfig& c) {
  check_at_least("n_inputs", c.n_inputs, 1);
  check_at_least("n_outputs", c.n_outputs, 1);
  check_at_least("n_components", c.n_components, 0);
  if (c.n_components > c.n_inputs) {
    throw_argument_error("n_components", "must be <= n_inputs (" + std::to_string(c.n_inputs) + "), got " +
                                             std::to_string(c.n_components));
  }
  if (c.pca_activation != Activation::kLinear && c.pca_activation != Activation::kTanh &&
      c.pca_activation != Activation::kFermi) {
    throw_argument_error("pca_activation", "unknown activation");
  }
  check_positive("pca_learning_rate", c.pca_learning_rate);
  check_non_negative("pca_decay", c.pca_decay);
  validate(esn_config(c));  // n_units, spectral_radius, ..., named as here
  BlrConfig b;
  b.prior_var = c.prior_var;
  b.noise_var = c.noise_var;
  b.forgetting = c.forgetting;
  validate(b);
}

PCESN::Parts PCESN::make_parts(const PcesnConfig& given) {
  validate(given);
  PcesnConfig config = given;
  config.esn = esn_config(given);
  EchoStateNetwork esn(config.esn);
  std::optional<HebbianPCA> pca = make_pca(config);
  std::unique_ptr<BayesianLinearRegression> blr = make_readout(config);
  return Parts{config, std::move(esn), std::move(pca), std::move(blr), Vector::Zero(config.n_outputs)};
}

PCESN::PCESN(const PcesnConfig& config) : PCESN(make_parts(config)) { (void)registered; }

std::unique_ptr<PCESN> PCESN::online_esn(const PcesnConfig& config) {
  if (config.n_components != 0) {
    throw_argument_error("n_components", "must be 0 for an online ESN (it has no PCA layer), got " +
                                             std::to_string(config.n_components));
  }
  auto model = std::make_unique<PCESN>(config);
  model->online_esn_ = true;
  return model;
}

PCESN::PCESN(Parts parts)
    : config_(parts.config), esn_(std::move(parts.esn)), pca_(std::move(parts.pca)), blr_(std::move(parts.blr)) {
  g_ = Vector::Zero(esn_.n_inputs());
  c_ = Vector::Zero(blr_->n_features());
  c_[c_.size() - 1] = 1.0;
  last_output_ = std::move(parts.last_output);
  mean_ = Vector::Zero(config_.n_outputs);
  pending_u_ = Vector::Zero(config_.n_inputs);
  u_buf_ = Vector::Zero(config_.n_inputs);
  y_buf_ = Vector::Zero(config_.n_outputs);
}

void PCESN::check_inputs(const VectorRef& u) const {
  check_size("u", u.size(), config_.n_inputs);
  check_finite("u", u);
}

void PCESN::prepare(const double* u) {
  if (pca_) {
    // The outputs come from the layer as it was before this sample, so the
    // prediction of update() is exactly the one predict() would have made.
    pca_->transform_unchecked(u, g_);
  } else {
    g_ = Eigen::Map<const Vector>(u, config_.n_inputs);
  }
  // Eq. 5 as a candidate: the state changes only in commit.
  esn_.prepare_step(g_.data(), esn_.n_feedback() > 0 ? last_output_.data() : nullptr);
  const Index N = esn_.n_units();
  c_.head(N) = esn_.prepared_state();
  c_.segment(N, g_.size()) = g_;
  // c_[F - 1] stays 1 (bias feature).
}

double PCESN::update(const VectorRef& u, const VectorRef& y, Eigen::Ref<Vector> prior_mean) {
  check_inputs(u);
  check_size("y", y.size(), config_.n_outputs);
  check_size("prior_mean", prior_mean.size(), config_.n_outputs);
  check_finite("y", y);
  // A predict() on this very u has taken this sample's step already: c_ and
  // g_ still hold its features and the PCA layer has not changed since.
  const bool completes = pending_ && u == pending_u_;
  // Every part checks its candidate before any part changes, so a rejected
  // update (a finite u or y too large for the model) leaves all as it was.
  if (!completes) prepare(u.data());
  blr_->prepare_update(c_, y, "u");  // c = [x; g; 1] is too large only through u
  if (pca_) {
    pca_->prepare_update(u.data());
    pca_->commit_update();  // Eq. 4; the only commit that can throw: it undoes itself first
  }
  if (!completes) esn_.commit_step();
  pending_ = false;
  const double variance = blr_->commit_update();  // Eqs. 9-10
  prior_mean = blr_->prior_mean();
  last_output_ = y;  // teacher forcing
  return variance;
}

void PCESN::update(const VectorRef& u, const VectorRef& y) { update(u, y, mean_); }

double PCESN::predict(const VectorRef& u, Eigen::Ref<Vector> mean, bool with_variance) {
  check_inputs(u);
  check_size("mean", mean.size(), config_.n_outputs);
  prepare(u.data());
  double variance = std::numeric_limits<double>::quiet_NaN();
  if (with_variance) {
    variance = blr_->predict_unchecked(c_, mean);
  } else {
    blr_->predict_mean_unchecked(c_, mean);
  }
  if (!mean.allFinite() || (with_variance && !std::isfinite(variance))) {
    throw_argument_error("u", "too large for this model: the prediction overflows");
  }
  esn_.commit_step();
  last_output_ = mean;
  pending_u_ = u;
  pending_ = true;
  return variance;
}

Matrix PCESN::update_sequence(const MatrixRef& U, const MatrixRef& Y, Vector* variances) {
  check_shape("U", U, -1, config_.n_inputs);
  check_shape("Y", Y, U.rows(), config_.n_outputs);
  check_finite("U", U);
  check_finite("Y", Y);
  Matrix means(U.rows(), config_.n_outputs);
  if (variances != nullptr) variances->resize(U.rows());
  // One copy of the learned and the stream state, for the rollback.
  const EchoStateNetwork esn = esn_;
  const std::optional<HebbianPCA> pca = pca_;
  const BayesianLinearRegression blr = *blr_;
  const Vector last_output = last_output_;
  const Vector pending_u = pending_u_;
  const bool pending = pending_;
  learn_rows_all_or_nothing(
      U.rows(),
      [&](Index t) {
        u_buf_ = U.row(t).transpose();
        y_buf_ = Y.row(t).transpose();
        const double v = update(u_buf_, y_buf_, mean_);
        means.row(t) = mean_.transpose();
        if (variances != nullptr) (*variances)[t] = v;
      },
      [&] {
        esn_ = esn;
        pca_ = pca;
        *blr_ = blr;
        last_output_ = last_output;
        pending_u_ = pending_u;
        pending_ = pending;
        return true;
      });
  return means;
}

Matrix PCESN::predict_sequence(const MatrixRef& U, Vector* variances) {
  check_shape("U", U, -1, config_.n_inputs);
  check_finite("U", U);
  Matrix means(U.rows(), config_.n_outputs);
  if (variances != nullptr) variances->resize(U.rows());
  for (Index t = 0; t < U.rows(); ++t) {
    u_buf_ = U.row(t).transpose();
    const double v = predict(u_buf_, mean_, variances != nullptr);
    means.row(t) = mean_.transpose();
    if (variances != nullptr) (*variances)[t] = v;
  }
  return means;
}

void PCESN::reset_state() {
  esn_.reset();
  last_output_.setZero();
  pending_ = false;
}

void PCESN::save(const std::string& path) const {
  ArchiveWriter w(online_esn_ ? kEsnArchiveType : kArchiveType, kArchiveVersion);
  const PcesnConfig& c = config_;
  w.put("n_inputs", static_cast<std::int64_t>(c.n_inputs));
  w.put("n_outputs", static_cast<std::int64_t>(c.n_outputs));
  w.put("n_components", static_cast<std::int64_t>(c.n_components));
  w.put("pca_learning_rate", c.pca_learning_rate);
  w.put("pca_decay", c.pca_decay);
  w.put("pca_activation", activation_name(c.pca_activation));
  w.put("last_output", last_output_);
  esn_.write_entries(w, "esn.");
  if (pca_) pca_->write_entries(w, "pca.");
  blr_->write_entries(w, "blr.");
  w.save(path);
}

std::unique_ptr<PCESN> PCESN::load(const std::string& path) {
  // Either archive type; an online ESN's must have no PCA layer.
  const bool online_esn = archive_type(path) == kEsnArchiveType;
  ArchiveReader r(path, online_esn ? kEsnArchiveType : kArchiveType, kArchiveVersion);
  EchoStateNetwork esn = EchoStateNetwork::read_entries(r, "esn.", path);
  std::unique_ptr<BayesianLinearRegression> blr = BayesianLinearRegression::read_entries(r, "blr.", path);
  PcesnConfig c;
  c.n_inputs = r.get_int("n_inputs", 1, kMaxArchivedCount);
  c.n_outputs = r.get_int("n_outputs", 1, kMaxArchivedCount);
  c.n_components = r.get_int("n_components", 0, c.n_inputs);
  c.pca_learning_rate = r.get_double("pca_learning_rate", kMinPositive, kMaxFinite);
  c.pca_decay = r.get_double("pca_decay", 0.0, kMaxFinite);
  c.pca_activation = r.get_parsed("pca_activation", [](const std::string& v) { return parse_activation(v); });
  const EsnConfig& e = esn.config();
  c.esn = e;
  c.prior_var = blr->config().prior_var;
  c.noise_var = blr->config().noise_var;
  c.forgetting = blr->config().forgetting;
  r.construct("PCESN", [&] { validate(c); });
  std::optional<HebbianPCA> pca;
  if (c.n_components > 0) {
    pca = HebbianPCA::read_entries(r, "pca.", path);
    if (pca->n_inputs() != c.n_inputs || pca->n_components() != c.n_components) {
      r.fail("corrupt PCESN (PCA layer of the wrong size)");
    }
  }
  // The parts' sizes (each bounded by its entries) bound every size of the
  // whole before it is assembled.
  const Index layer = c.n_components > 0 ? c.n_components : c.n_inputs;
  if (e.n_inputs != layer || e.n_feedback != (e.feedback_scale > 0.0 ? c.n_outputs : 0) ||
      blr->n_features() != e.n_units + layer + 1 || blr->n_outputs() != c.n_outputs) {
    r.fail("corrupt PCESN (parts of inconsistent sizes)");
  }
  if (online_esn && c.n_components != 0) r.fail("corrupt OnlineESN (it has a PCA layer)");
  Vector last_output = r.get_vector("last_output", c.n_outputs);
  std::unique_ptr<PCESN> model(
      new PCESN(Parts{c, std::move(esn), std::move(pca), std::move(blr), std::move(last_output)}));
  model->online_esn_ = online_esn;
  return model;
}

}  // namespace myoctl::reservoir
