#include "myoctl/control/tracking_learner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "myoctl/core/errors.h"
#include "myoctl/gp/ridge_kernel.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::control {

gp::LocalGPSetConfig tracking_gp_defaults() {
  gp::LocalGPSetConfig g;
  g.max_models = 50;
  g.model.max_points = 300;
  g.min_closeness = 0.4;
  g.n_pred = 3;
  // Rebuilds in the background: a local model's O(N³) rebuild never runs
  // inside a control step (incremental_gp.h, "Bounded rebuild").
  g.model.refactor_lag = 16;
  return g;
}

void validate(const TrackingLearnerConfig& c) {
  try {
    reservoir::validate(c.esn);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("esn.") + e.what());
  }
  check_at_least("esn_substeps", c.esn_substeps, 1);
  check_at_least("gps.max_models", c.gps.max_models, 1);
  check_at_least("gps.model.max_points", c.gps.model.max_points, 1);
  check_in_range("gps.min_closeness", c.gps.min_closeness, 0.0, 1.0);
  check_at_least("gps.n_pred", c.gps.n_pred, 1);
  if (c.gps.n_pred > c.gps.max_models) {
    throw_argument_error("gps.n_pred", "must be <= gps.max_models (" + std::to_string(c.gps.max_models) + "), got " +
                                           std::to_string(c.gps.n_pred));
  }
  check_at_least("delay", c.delay, 1);
  check_non_negative("max_displacement", c.max_displacement);
}

TrackingLearner::TrackingLearner(Index n_sensors, Index n_task, const VectorRef& command_min,
                                 const VectorRef& command_max, const TrackingLearnerConfig& config)
    : config_(config), n_sensors_(n_sensors), n_task_(n_task), n_state_(0),
      cmd_min_(command_min), cmd_max_(command_max) {
  validate(config_);
  check_at_least("n_sensors", n_sensors, 1);
  check_at_least("n_task", n_task, 1);
  check_at_least("command_min size", command_min.size(), 1);
  check_size("command_max", command_max.size(), command_min.size());
  check_finite("command_min", command_min);
  check_finite("command_max", command_max);
  for (Index i = 0; i < command_min.size(); ++i) {
    if (!(command_min[i] < command_max[i])) {
      throw_argument_error("command_max", "entry " + std::to_string(i) + " must exceed command_min");
    }
  }
  const Index n_in = n_sensors + (config_.feed_command ? command_min.size() : 0);
  n_state_ = n_in;  // no reservoir: its input is the state
  if (config_.use_esn) {
    reservoir::EsnConfig e = config_.esn;
    e.n_inputs = n_in;
    esn_ = std::make_unique<reservoir::EchoStateNetwork>(e);
    n_state_ = e.n_units;
  }
  sensor_mean_ = Vector::Zero(n_sensors);
  sensor_scale_ = Vector::Ones(n_sensors);
  ring_ = config_.delay + 1;
  history_.resize(static_cast<std::size_t>(ring_));
  for (auto& s : history_) {
    s.state = Vector::Zero(n_state_);
    s.position = Vector::Zero(n_task_);
    s.command = Vector::Zero(n_commands());
  }
  u_in_ = Vector::Zero(n_in);
  x_buf_ = Vector::Zero(n_gp_inputs());
  u_buf_ = Vector::Zero(n_commands());
  mean_buf_ = Vector::Zero(n_commands());
  last_command_ = cmd_min_;
  offset_ = Vector::Zero(n_commands());
}

void TrackingLearner::set_max_displacement(double value) {
  check_positive("max_displacement", value);
  config_.max_displacement = value;
}

void TrackingLearner::set_sensor_normalisation(const VectorRef& mean, const VectorRef& scale) {
  check_size("mean", mean.size(), n_sensors_);
  check_size("scale", scale.size(), n_sensors_);
  check_finite("mean", mean);
  for (Index i = 0; i < n_sensors_; ++i) check_positive("scale", scale[i]);
  sensor_mean_ = mean;
  sensor_scale_ = scale;
}

void TrackingLearner::observe(const MatrixRef& sensors, const VectorRef& position) {
  check_shape("sensors", sensors, config_.esn_substeps, n_sensors_);
  check_finite("sensors", sensors);
  check_size("position", position.size(), n_task_);
  for (Index i = 0; i < n_task_; ++i) {
    if (std::isinf(position[i])) throw_argument_error("position", "must be finite or NaN (missing), got inf");
  }
  head_ = (head_ + 1) % ring_;
  filled_ = std::min(filled_ + 1, ring_);
  Step& now = at(0);
  if (config_.feed_command) {  // the command executed during these readings, in [-1, 1]
    u_in_.tail(n_commands()) =
        (2.0 * (last_command_ - cmd_min_)).cwiseQuotient(cmd_max_ - cmd_min_) - Vector::Ones(n_commands());
  }
  for (Index k = 0; k < sensors.rows(); ++k) {
    u_in_.head(n_sensors_) = (sensors.row(k).transpose() - sensor_mean_).cwiseQuotient(sensor_scale_);
    if (esn_) esn_->step(u_in_);
  }
  now.state = esn_ ? esn_->state() : u_in_;
  now.valid = position.allFinite();
  if (now.valid) now.position = position;
  now.has_command = false;
}

bool TrackingLearner::learning_pair(Eigen::Ref<Vector> x, Eigen::Ref<Vector> u) const {
  if (filled_ < ring_) return false;
  const Step& now = at(0);
  const Step& then = at(config_.delay);
  if (!now.valid || !then.valid || !then.has_command) return false;
  x.head(n_state_) = then.state;
  x.tail(n_task_) = now.position - then.position;
  u = then.command;
  return true;
}

bool TrackingLearner::learn() {
  if (!gps_) return false;
  if (!learning_pair(x_buf_, u_buf_)) return false;
  u_buf_ -= offset_;
  gps_->update(x_buf_, u_buf_);
  return true;
}

void TrackingLearner::learn_pair(const VectorRef& x, const VectorRef& u) {
  if (!gps_) throw StateError("TrackingLearner::learn_pair: configure_gp() has not been called");
  check_size("u", u.size(), n_commands());
  u_buf_ = u - offset_;
  gps_->update(x, u_buf_);
}

const Vector& TrackingLearner::command(const VectorRef& goal, const VectorRef& noise) {
  check_size("goal", goal.size(), n_task_);
  check_finite("goal", goal);
  check_size("noise", noise.size(), n_commands());
  check_finite("noise", noise);
  const Step& now = at(0);
  if (gps_ && now.valid) {
    x_buf_.head(n_state_) = now.state;
    auto wanted = x_buf_.tail(n_task_);
    wanted = goal - now.position;
    const double norm = wanted.norm();
    if (config_.max_displacement > 0.0 && norm > config_.max_displacement) wanted *= config_.max_displacement / norm;
    gps_->predict_into(x_buf_, mean_buf_);
    u_buf_ = mean_buf_ + offset_ + noise;
  } else {
    u_buf_ = last_command_ + noise;
  }
  return record_command(u_buf_);
}

const Vector& TrackingLearner::record_command(const VectorRef& u) {
  check_size("u", u.size(), n_commands());
  check_finite("u", u);
  Step& now = at(0);
  now.command = u.cwiseMax(cmd_min_).cwiseMin(cmd_max_);
  now.has_command = true;
  last_command_ = now.command;
  return now.command;
}

std::unique_ptr<gp::Kernel> TrackingLearner::initial_kernel(double displacement_scale) const {
  check_positive("displacement_scale", displacement_scale);
  // Reservoir states live in [-1, 1]^n: two configurations differ in every
  // unit, so the start lengthscale grows with sqrt(n_units).
  Vector ls = Vector::Constant(n_gp_inputs(), 0.5 * std::sqrt(static_cast<double>(std::max<Index>(n_state_, 1))));
  ls.tail(n_task_).setConstant(displacement_scale);
  const double range = command_range();
  return std::make_unique<gp::SEKernel>(ls, 0.25 * range * range, 0.01 * range * range);
}

std::unique_ptr<gp::Kernel> TrackingLearner::ridge_kernel(const gp::Kernel& locality, double command_range) {
  const auto* se = dynamic_cast<const gp::SEKernel*>(&locality);
  if (se == nullptr) throw_argument_error("locality", "must be an SEKernel, got a " + locality.type());
  check_positive("command_range", command_range);
  const double var = 0.25 * command_range * command_range;
  return std::make_unique<gp::RidgeKernel>(var / static_cast<double>(se->n_inputs()), var, se->lengthscales(),
                                           std::max(se->noise_var(), 1e-6 * var));
}

std::unique_ptr<gp::LocalGPSet> TrackingLearner::make_gp_set(const TrackingLearnerConfig& config, Index n_inputs,
                                                             Index n_outputs, const gp::Kernel& kernel) {
  gp::LocalGPSetConfig s = config.gps;
  s.model.n_outputs = n_outputs;
  s.model.n_inputs = n_inputs;
  return std::make_unique<gp::LocalGPSet>(kernel, s);
}

void TrackingLearner::install_gp_set(std::unique_ptr<gp::LocalGPSet> gps, const VectorRef& command_offset) {
  if (!gps) throw_argument_error("gps", "must not be null");
  if (gps->n_inputs() != n_gp_inputs() || gps->n_outputs() != n_commands()) {
    throw_argument_error("gps", "wrong dimensions: expected " + std::to_string(n_gp_inputs()) + " inputs and " +
                                    std::to_string(n_commands()) + " outputs, got " +
                                    std::to_string(gps->n_inputs()) + " and " + std::to_string(gps->n_outputs()));
  }
  check_size("command_offset", command_offset.size(), n_commands());
  check_finite("command_offset", command_offset);
  offset_ = command_offset;
  gps_ = std::move(gps);
}

void TrackingLearner::configure_gp(const gp::Kernel& kernel, const VectorRef& command_offset) {
  install_gp_set(make_gp_set(config_, n_gp_inputs(), n_commands(), kernel), command_offset);
}

const gp::LocalGPSet& TrackingLearner::gps() const {
  if (!gps_) throw StateError("TrackingLearner::gps: configure_gp() has not been called");
  return *gps_;
}

void TrackingLearner::reset_state() {
  if (esn_) esn_->reset();
  filled_ = 0;
  for (auto& s : history_) s.valid = s.has_command = false;
}

}  // namespace myoctl::control
