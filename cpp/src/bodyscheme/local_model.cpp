#include "myoctl/bodyscheme/local_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "myoctl/core/errors.h"
#include "myoctl/gp/se_kernel.h"

namespace myoctl::bodyscheme {

void LocalModelConfig::validate() const {
  check_positive("sigma_translation", sigma_translation);
  check_positive("sigma_rotation", sigma_rotation);
  check_positive("lengthscale", lengthscale);
  check_at_least("train_window", train_window, 1);
  check_at_least("test_window", test_window, 1);
  check_in_range("min_test", min_test, 1, test_window);
  if (!(outlier_factor >= 1.0) || !std::isfinite(outlier_factor)) {
    throw_argument_error("outlier_factor", "must be finite and >= 1, got " + std::to_string(outlier_factor));
  }
  check_at_least("change_samples", change_samples, 1);
  if (!(min_inlier_fraction > 0.0 && min_inlier_fraction <= 1.0)) {
    throw_argument_error("min_inlier_fraction", "must be in (0, 1], got " + std::to_string(min_inlier_fraction));
  }
}

namespace {

constexpr const char* kArchiveType = "LocalModel";
// 2: LocalModelConfig::learn_beyond_thresholds (version 1 archives load with it
// true, the behaviour they were written with). 3: drop_contradicted (older
// archives load with it false).
constexpr std::uint32_t kArchiveVersion = 3;
constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();
// A rotational error is an angle in [0, π] (rounding allowed for).
constexpr double kMaxAngle = 3.14159265358979323846 + 1e-9;

}  // namespace

void LocalModelConfig::save_to(ArchiveWriter& w, const std::string& prefix) const {
  w.put(prefix + "sigma_translation", sigma_translation);
  w.put(prefix + "sigma_rotation", sigma_rotation);
  w.put(prefix + "lengthscale", lengthscale);
  w.put(prefix + "train_window", static_cast<std::int64_t>(train_window));
  w.put(prefix + "test_window", static_cast<std::int64_t>(test_window));
  w.put(prefix + "min_test", static_cast<std::int64_t>(min_test));
  w.put(prefix + "outlier_factor", outlier_factor);
  w.put(prefix + "min_inlier_fraction", min_inlier_fraction);
  w.put(prefix + "change_samples", static_cast<std::int64_t>(change_samples));
  w.put(prefix + "learn_beyond_thresholds", static_cast<std::int64_t>(learn_beyond_thresholds ? 1 : 0));
  w.put(prefix + "drop_contradicted", static_cast<std::int64_t>(drop_contradicted ? 1 : 0));
}

LocalModelConfig LocalModelConfig::load_from(const ArchiveReader& r, const std::string& prefix) {
  LocalModelConfig c;
  c.sigma_translation = r.get_double(prefix + "sigma_translation", kMinPositive, kMaxFinite);
  c.sigma_rotation = r.get_double(prefix + "sigma_rotation", kMinPositive, kMaxFinite);
  c.lengthscale = r.get_double(prefix + "lengthscale", kMinPositive, kMaxFinite);
  c.train_window = static_cast<int>(r.get_int(prefix + "train_window", 1, kMaxInt));
  c.test_window = static_cast<int>(r.get_int(prefix + "test_window", 1, kMaxInt));
  c.min_test = static_cast<int>(r.get_int(prefix + "min_test", 1, c.test_window));
  c.outlier_factor = r.get_double(prefix + "outlier_factor", 1.0, kMaxFinite);
  c.min_inlier_fraction = r.get_double(prefix + "min_inlier_fraction", kMinPositive, 1.0);
  c.change_samples = static_cast<int>(r.get_int(prefix + "change_samples", 1, kMaxInt));
  // Archives of type version 1 (both LocalModel's and BodyScheme's) predate
  // the setting and learnt every sample.
  c.learn_beyond_thresholds = r.type_version() >= 2 ? r.get_bool(prefix + "learn_beyond_thresholds") : true;
  // Version 3 (LocalModel's and BodyScheme's) added it; older models kept every sample.
  c.drop_contradicted = r.type_version() >= 3 ? r.get_bool(prefix + "drop_contradicted") : false;
  r.construct("LocalModelConfig '" + prefix + "'", [&] {
    c.validate();
    return 0;
  });
  return c;
}

LocalModel::LocalModel(int from, int to, std::vector<int> actions, int n_actions, const LocalModelConfig& config)
    : from_(from), to_(to), actions_(std::move(actions)), n_actions_(n_actions), config_(config) {
  config_.validate();
  if (from < 0) throw_argument_error("from", "must be >= 0, got " + std::to_string(from));
  if (to < 0) throw_argument_error("to", "must be >= 0, got " + std::to_string(to));
  if (from == to) throw_argument_error("to", "equals from (" + std::to_string(from) + ")");
  check_in_range("n_actions", n_actions, 0, kMaxActions);
  std::sort(actions_.begin(), actions_.end());
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (actions_[i] < 0 || actions_[i] >= n_actions) {
      throw_argument_error("actions", "index " + std::to_string(actions_[i]) + " out of range [0, " +
                                          std::to_string(n_actions) + ")");
    }
    if (i > 0 && actions_[i] == actions_[i - 1]) {
      throw_argument_error("actions", "index " + std::to_string(actions_[i]) + " repeated");
    }
  }
}

void LocalModel::check_actions(const VectorRef& a) const {
  check_size("a", a.size(), n_actions_);
  check_finite("a", a);
}

Vector LocalModel::select(const VectorRef& a) const {
  Vector out(actions_.size());
  for (std::size_t i = 0; i < actions_.size(); ++i) out(i) = a(actions_[i]);
  return out;
}

std::optional<SampleError> LocalModel::add(const VectorRef& a, const Pose& z) {
  check_actions(a);
  check_pose("z", z);
  std::optional<SampleError> scored;
  if (trained()) {
    scored = score(a, z);
    record(*scored);
  }
  if (established_ && !valid() && last_samples_all(config_.change_samples, true)) {
    // Recall: the body is back in the state this frozen model describes,
    // shown by as many samples in a row as noticed the change. The older
    // test errors belong to the other state; keep the recent ones.
    superseded_ = false;
    rival_recalled_ = false;
    while (static_cast<int>(test_.size()) > config_.change_samples) test_.pop_front();
  }
  const bool now_valid = valid();
  // Established (frozen, not retrained, when it fails) only once valid on a
  // full test window: a model valid on its first min_test samples may not
  // have seen most of its actions' range yet, and its errors there are
  // extrapolation, not a changed body. A model seeded with scores was
  // tested on its whole seed window (the |D_test| samples it was sampled
  // from, fewer where markers were unseen): that window is its full one.
  const int full_window = seed_scores_ > 0 ? std::min(config_.test_window, seed_scores_) : config_.test_window;
  if (now_valid && test_error().n >= full_window) established_ = true;
  if (established_ && !now_valid) return scored;
  // An outlier (a flipped tag pose) is not learnt by a model that predicts
  // its data: an established one, or a young one whose test window is
  // mostly inliers. A young model that mispredicts most samples is still
  // learning the region, and learns them all.
  if (scored && scored->outlier && (established_ || mostly_inliers())) return scored;
  // Nor does an established model learn a sample it mispredicts beyond the
  // thresholds (unless learn_beyond_thresholds): it may be the start of a
  // body change, and learning it would absorb the change before
  // change_samples of them in a row can notice it (a blocked roll joint
  // moves the end link's rotation by less than the outlier gate).
  if (!config_.learn_beyond_thresholds && scored && established_ && !within_thresholds(*scored)) return scored;
  push_training(a, z);
  refit();
  // A young model that mispredicts learns what it mispredicts, flipped tag
  // poses among it; kept in its window, a flip spoils every later
  // prediction (a bent link's new model at the vision core's noise, with
  // 3 flips among 29 samples, mispredicted its own training samples by
  // 15-19 mm, beyond the gate, and never became valid). With
  // drop_contradicted, the sample its window's others contradict most
  // leaves the window, once the window holds test_window samples: with
  // fewer, every prediction is extrapolation from a few noisy samples, and
  // the GPs' leave-one-out variances (their signal variance estimated from
  // that window) understate it (the first link of a quick Fig. 7 run at
  // 7 mm noise dropped 2 of its first 8 samples, its prediction error
  // rising from 44 to 210 mm).
  if (config_.drop_contradicted && !established_ && !mostly_inliers() &&
      static_cast<int>(train_.size()) >= config_.test_window) {
    drop_most_contradicted_sample();
  }
  return scored;
}

SampleError LocalModel::score(const VectorRef& a, const Pose& z) const {
  check_pose("z", z);
  return score_prediction(predict(a), z);
}

void LocalModel::supersede() {
  if (!established_) throw StateError("LocalModel::supersede: the model is not established (only an established model is frozen)");
  superseded_ = true;
  rival_recalled_ = false;
}

void LocalModel::recall() {
  if (!established_ || valid()) throw StateError("LocalModel::recall: the model is not frozen (established and invalid)");
  if (test_.empty() || !within_thresholds(test_.back())) {
    throw StateError("LocalModel::recall: its last scored sample is not within the thresholds");
  }
  while (test_.size() > 1) test_.pop_front();
  superseded_ = false;
  rival_recalled_ = true;
}

SampleError LocalModel::score_prediction(const Pose& predicted, const Pose& z) const {
  SampleError s;
  s.error = transform_error(predicted, z);
  const double gate = config_.outlier_factor;
  s.outlier = s.error.translation > gate * config_.threshold_translation() ||
              s.error.rotation > gate * config_.threshold_rotation();
  return s;
}

void LocalModel::record(const SampleError& s) {
  test_.push_back(s);
  ++n_scored_;
  if (static_cast<int>(test_.size()) > config_.test_window) test_.pop_front();
}

void LocalModel::seed(const std::vector<std::pair<Vector, Pose>>& samples, bool score_leave_one_out) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    check_actions(samples[i].first);
    check_pose(("samples[" + std::to_string(i) + "]").c_str(), samples[i].second);
  }
  if (samples.empty()) return;
  const std::size_t first = samples.size() > static_cast<std::size_t>(config_.train_window)
                                ? samples.size() - static_cast<std::size_t>(config_.train_window)
                                : 0;
  const std::size_t n = samples.size() - first;
  const auto sample = [&](std::size_t k) -> const std::pair<Vector, Pose>& { return samples[first + k]; };
  // Trains on the samples k with keep(k).
  const auto fit_on = [&](auto&& keep) {
    train_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if (keep(k)) push_training(sample(k).first, sample(k).second);
    }
    refit();
  };
  std::vector<char> keep(n, 1);  // the samples the fits learn from
  if (score_leave_one_out && n >= 2 && config_.drop_contradicted) {
    // The sample the others contradict most leaves the fit, one at a time
    // (a flip biases every fit it is in, so "keep the inliers of the fit to
    // all" can keep almost nothing: a bent link's new model kept 1 of its 7
    // seed samples and took 30 more samples to become valid); at most a
    // third of the window, beyond which it is not the model of these parts.
    // Then each sample is scored: the kept ones leave-one-out, the dropped
    // ones by the fit to the kept ones.
    fit_on([](std::size_t) { return true; });
    std::vector<std::size_t> kept(n);
    for (std::size_t k = 0; k < n; ++k) kept[k] = k;
    for (std::size_t dropped = 0; 3 * (dropped + 1) <= n; ++dropped) {
      const int worst = most_contradicted_sample();
      if (worst < 0) break;
      keep[kept[static_cast<std::size_t>(worst)]] = 0;
      kept.erase(kept.begin() + worst);
      fit_on([&](std::size_t k) { return keep[k] != 0; });
    }
    std::vector<SampleError> scores(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (!keep[k]) scores[k] = score(sample(k).first, sample(k).second);
    }
    score_kept_leave_one_out(keep, samples, first, scores);
    for (const SampleError& s : scores) record(s);
    seed_scores_ = static_cast<int>(n);
    return;  // fitted to the kept samples already
  } else if (score_leave_one_out && n >= 2) {
    // Each sample predicted by the model fitted to the others: an
    // out-of-sample test error for every sample of the window at once. An
    // outlier among the others (a flipped tag pose) would bias every fit it
    // is in, so the scoring is repeated without the outliers it found until
    // they stay the same (a few passes; kMaxPasses bounds the cost).
    constexpr int kMaxPasses = 3;
    std::vector<SampleError> scores(n);
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      const auto kept = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
      // The fit to the kept samples predicts each left-out one (for it, the
      // others kept are exactly the kept samples).
      fit_on([&](std::size_t k) { return keep[k] != 0; });
      for (std::size_t k = 0; k < n; ++k) {
        if (!keep[k]) scores[k] = score(sample(k).first, sample(k).second);
      }
      if (kept >= 2) {
        score_kept_leave_one_out(keep, samples, first, scores);
      } else {
        // One kept sample: every other sample an outlier, it is scored
        // against them all.
        const std::size_t only = static_cast<std::size_t>(std::find(keep.begin(), keep.end(), 1) - keep.begin());
        fit_on([&](std::size_t k) { return k != only; });
        scores[only] = score(sample(only).first, sample(only).second);
      }
      std::vector<char> inliers(n);
      for (std::size_t k = 0; k < n; ++k) inliers[k] = !scores[k].outlier;
      const bool settled = inliers == keep;
      if (std::count(inliers.begin(), inliers.end(), 1) > 0) keep = inliers;
      if (settled) break;
    }
    for (const SampleError& s : scores) record(s);
    seed_scores_ = static_cast<int>(n);
  }
  fit_on([&](std::size_t k) { return keep[k] != 0; });
}

void LocalModel::score_kept_leave_one_out(const std::vector<char>& keep,
                                          const std::vector<std::pair<Vector, Pose>>& samples, std::size_t first,
                                          std::vector<SampleError>& scores) const {
  const std::vector<LeaveOneOut> predicted = leave_one_out_predictions(false);
  std::size_t i = 0;
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (!keep[k]) continue;
    scores[k] = score_prediction(predicted[i].pose, samples[first + k].second);
    ++i;
  }
}

std::vector<LocalModel::LeaveOneOut> LocalModel::leave_one_out_predictions(bool with_variances) const {
  // The model is fitted to train_. Left out of the fit, training sample i
  // would be predicted as
  //   m₋ᵢ + g_i(z − m₋ᵢ 1) = m₋ᵢ + g_i(z − m 1) + (m − m₋ᵢ) g_i(1),
  // with m the window mean, m₋ᵢ the others' mean and g_i the GP's
  // leave-one-out mean (linear in the targets; GaussianProcess::
  // leave_one_out_means): one factorisation instead of a refit per sample.
  // The kernel keeps the window's signal variances (a refit would take the
  // others'), as in the GP's standard leave-one-out (R&W §5.4.2).
  const Index n = static_cast<Index>(train_.size());
  Matrix loo(n, 12), loo_ones(n, 12);
  // Per-component predictive variances: a rigid link's prediction, the
  // others' mean, varies with the noise alone (and so they stay unless
  // with_variances).
  Vector var_r = Vector::Constant(n, config_.sigma_rotation * config_.sigma_rotation / 3.0);
  Vector var_t = Vector::Constant(n, config_.sigma_translation * config_.sigma_translation / 3.0);
  if (complexity() > 0) {
    if (with_variances) {
      var_r = rotation_gp_->leave_one_out_variances();
      var_t = translation_gp_->leave_one_out_variances();
    }
    Matrix R(n, 10), T(n, 4);
    for (Index i = 0; i < n; ++i) {
      const auto residual = (train_[static_cast<std::size_t>(i)].z - mean_).eval();
      R.row(i) << residual.head<9>().transpose(), 1.0;
      T.row(i) << residual.tail<3>().transpose(), 1.0;
    }
    const Matrix r = rotation_gp_->leave_one_out_means(R), t = translation_gp_->leave_one_out_means(T);
    loo << r.leftCols(9), t.leftCols(3);
    loo_ones << r.col(9).replicate(1, 9), t.col(3).replicate(1, 3);
  } else {
    loo.setZero();
    loo_ones.setZero();
  }
  std::vector<LeaveOneOut> out;
  out.reserve(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    const auto& z = train_[static_cast<std::size_t>(i)].z;
    const Eigen::Matrix<double, 12, 1> others_mean = (static_cast<double>(n) * mean_ - z) / static_cast<double>(n - 1);
    out.push_back({from_components(others_mean + loo.row(i).transpose() +
                                   (mean_ - others_mean).cwiseProduct(loo_ones.row(i).transpose())),
                   var_r(i), var_t(i)});
  }
  return out;
}

int LocalModel::most_contradicted_sample() const {
  if (static_cast<int>(train_.size()) < std::max(config_.min_test, 3)) return -1;
  const std::vector<LeaveOneOut> predicted = leave_one_out_predictions(true);
  // How far beyond what the others' fit allows each sample is (> 1: they
  // contradict it): the outlier gate plus 3 of the prediction's own RMS
  // errors, so a sample where the others are far (extrapolation: a region
  // the model has not seen yet) is not mistaken for a flipped pose. RMS of
  // 3 translation components of variance v: sqrt(3 v); of the rotation
  // angle from 9 matrix components of variance v: sqrt(9 v / 2), since
  // |R(θ) − I|_F ≈ √2 θ.
  const double gate_t = config_.outlier_factor * config_.threshold_translation();
  const double gate_r = config_.outlier_factor * config_.threshold_rotation();
  int worst = -1;
  double worst_ratio = 1.0;
  for (std::size_t i = 0; i < train_.size(); ++i) {
    const LeaveOneOut& p = predicted[i];
    const TransformError e = transform_error(p.pose, from_components(train_[i].z));
    const double allow_t = gate_t + 3.0 * std::sqrt(3.0 * p.variance_translation);
    const double allow_r = gate_r + 3.0 * std::sqrt(4.5 * p.variance_rotation);
    const double ratio = std::max(e.translation / allow_t, e.rotation / allow_r);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

void LocalModel::drop_most_contradicted_sample() {
  const int worst = most_contradicted_sample();
  if (worst < 0) return;
  train_.erase(train_.begin() + worst);
  refit();
}

void LocalModel::push_training(const VectorRef& a, const Pose& z) {
  train_.push_back({select(a), to_components(z)});
  if (static_cast<int>(train_.size()) > config_.train_window) train_.pop_front();
}

void LocalModel::refit() {
  const Index n = static_cast<Index>(train_.size());
  Matrix Z(n, 12);
  for (Index i = 0; i < n; ++i) Z.row(i) = train_[i].z.transpose();
  mean_ = Z.colwise().mean().transpose();
  // A rigid link is its mean (and a row of a 0-column matrix would be a
  // block at a null pointer).
  if (complexity() == 0) return;
  Matrix X(n, complexity());
  for (Index i = 0; i < n; ++i) X.row(i) = train_[i].a.transpose();
  const Matrix R = Z.leftCols(9).rowwise() - mean_.head<9>().transpose();
  const Matrix T = Z.rightCols(3).rowwise() - mean_.tail<3>().transpose();
  const double rot_noise = config_.sigma_rotation * config_.sigma_rotation / 3.0;
  const double trans_noise = config_.sigma_translation * config_.sigma_translation / 3.0;
  const Vector ls = Vector::Constant(complexity(), config_.lengthscale);
  // Signal variance: the components' mean variance in the window, at least
  // the noise (a model of an action that does not move the part fits noise).
  const double rot_signal = std::max(R.squaredNorm() / (9.0 * n), rot_noise);
  const double trans_signal = std::max(T.squaredNorm() / (3.0 * n), trans_noise);
  rotation_gp_.emplace(gp::SEKernel(ls, rot_signal, rot_noise));
  rotation_gp_->fit(X, R);
  translation_gp_.emplace(gp::SEKernel(ls, trans_signal, trans_noise));
  translation_gp_->fit(X, T);
}

Pose LocalModel::predict(const VectorRef& a) const {
  check_actions(a);
  if (!trained()) throw StateError("LocalModel::predict: the model has no sample yet");
  Eigen::Matrix<double, 12, 1> c = mean_;
  if (complexity() > 0) {
    const Vector x = select(a);
    c.head<9>() += rotation_gp_->predict_mean(x);
    c.tail<3>() += translation_gp_->predict_mean(x);
  }
  return from_components(c);
}

TransformError LocalModel::error(const VectorRef& a, const Pose& z) const {
  check_pose("z", z);
  return transform_error(predict(a), z);
}

TestError LocalModel::test_error() const {
  TestError t;
  t.n = static_cast<int>(test_.size());
  for (const SampleError& s : test_) {
    if (s.outlier) continue;
    ++t.inliers;
    t.translation += s.error.translation;
    t.rotation += s.error.rotation;
  }
  if (t.inliers > 0) {
    t.translation /= t.inliers;
    t.rotation /= t.inliers;
  }
  return t;
}

bool LocalModel::mostly_inliers() const {
  const TestError t = test_error();
  return t.n >= config_.min_test && t.inlier_fraction() >= config_.min_inlier_fraction;
}

bool LocalModel::within_thresholds(const SampleError& s) const {
  return !s.outlier && s.error.translation < config_.threshold_translation() &&
         s.error.rotation < config_.threshold_rotation();
}

bool LocalModel::last_samples_all(int k, bool within) const {
  if (static_cast<int>(test_.size()) < k) return false;
  return std::all_of(test_.end() - k, test_.end(), [&](const SampleError& s) { return within_thresholds(s) == within; });
}

bool LocalModel::valid() const {
  const TestError t = test_error();
  if (superseded_) return false;
  // An established model has been valid on min_test samples before: after a
  // recall, the change_samples that recalled it suffice; recalled by a
  // rival, the one sample that told the two apart.
  const int needed = !established_  ? config_.min_test
                     : rival_recalled_ ? 1
                                       : std::min(config_.min_test, config_.change_samples);
  return t.n >= needed && !last_samples_all(config_.change_samples, false) &&
         t.inlier_fraction() >= config_.min_inlier_fraction && t.translation < config_.threshold_translation() &&
         t.rotation < config_.threshold_rotation();
}

void LocalModel::save(const std::string& path) const {
  ArchiveWriter w(kArchiveType, kArchiveVersion);
  config_.save_to(w, "config.");
  save_to(w, "");
  w.save(path);
}

std::unique_ptr<LocalModel> LocalModel::load(const std::string& path) {
  const ArchiveReader r(path, kArchiveType, kArchiveVersion);
  return load_from(r, "", LocalModelConfig::load_from(r, "config."));
}

void LocalModel::save_to(ArchiveWriter& w, const std::string& prefix) const {
  w.put(prefix + "from", static_cast<std::int64_t>(from_));
  w.put(prefix + "to", static_cast<std::int64_t>(to_));
  w.put(prefix + "n_actions", static_cast<std::int64_t>(n_actions_));
  Vector actions(complexity());
  for (int k = 0; k < complexity(); ++k) actions(k) = actions_[static_cast<std::size_t>(k)];
  w.put(prefix + "actions", actions);
  const Index n = n_train();
  Matrix train_a(n, complexity()), train_z(n, 12);
  for (Index i = 0; i < n; ++i) {
    if (complexity() > 0) train_a.row(i) = train_[static_cast<std::size_t>(i)].a.transpose();
    train_z.row(i) = train_[static_cast<std::size_t>(i)].z.transpose();
  }
  w.put(prefix + "train_a", train_a);
  w.put(prefix + "train_z", train_z);
  const Index m = static_cast<Index>(test_.size());
  Vector translation(m), rotation(m), outlier(m);
  for (Index i = 0; i < m; ++i) {
    const SampleError& s = test_[static_cast<std::size_t>(i)];
    translation(i) = s.error.translation;
    rotation(i) = s.error.rotation;
    outlier(i) = s.outlier ? 1.0 : 0.0;
  }
  w.put(prefix + "test_translation", translation);
  w.put(prefix + "test_rotation", rotation);
  w.put(prefix + "test_outlier", outlier);
  w.put(prefix + "established", static_cast<std::int64_t>(established_ ? 1 : 0));
  w.put(prefix + "superseded", static_cast<std::int64_t>(superseded_ ? 1 : 0));
  w.put(prefix + "rival_recalled", static_cast<std::int64_t>(rival_recalled_ ? 1 : 0));
  w.put(prefix + "seed_scores", static_cast<std::int64_t>(seed_scores_));
  w.put(prefix + "n_scored", static_cast<std::int64_t>(n_scored_));
}

std::unique_ptr<LocalModel> LocalModel::load_from(const ArchiveReader& r, const std::string& prefix,
                                                  const LocalModelConfig& config) {
  const auto key = [&](const char* name) { return prefix + name; };
  const std::string what = "LocalModel '" + prefix + "'";
  const int from = static_cast<int>(r.get_int(key("from"), 0, kMaxInt));
  const int to = static_cast<int>(r.get_int(key("to"), 0, kMaxInt));
  const int n_actions = static_cast<int>(r.get_int(key("n_actions"), 0, kMaxActions));
  const Index complexity = r.get_vector(key("actions"), -1).size();
  if (complexity > n_actions) r.fail("entry '" + key("actions") + "': more actions than n_actions");
  const std::vector<std::int64_t> stored = r.get_integers(key("actions"), complexity, 0, n_actions - 1);
  std::vector<int> actions(stored.begin(), stored.end());
  if (!std::is_sorted(actions.begin(), actions.end()) ||
      std::adjacent_find(actions.begin(), actions.end()) != actions.end()) {
    r.fail("entry '" + key("actions") + "': not sorted and distinct");
  }
  const double window = static_cast<double>(config.train_window);
  r.check_allocation(what, window * (static_cast<double>(complexity) + 12.0) + 2.0 * window * window);
  auto model = r.construct(what, [&] { return std::make_unique<LocalModel>(from, to, actions, n_actions, config); });

  const Index n = r.get_matrix(key("train_z"), -1, 12).rows();
  if (n > config.train_window) r.fail("entry '" + key("train_z") + "': more rows than train_window");
  const Matrix train_a = r.get_matrix(key("train_a"), n, complexity);
  const Matrix train_z = r.get_matrix(key("train_z"), n, 12);
  for (Index i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 12, 1> z = train_z.row(i).transpose();
    try {
      check_pose("z", from_exact_components(z));
    } catch (const std::invalid_argument& e) {
      r.fail("entry '" + key("train_z") + "': row " + std::to_string(i) + " is not a pose (" + e.what() + ")");
    }
    model->train_.push_back({complexity > 0 ? Vector(train_a.row(i).transpose()) : Vector(0), z});
  }
  const Index m = r.get_vector(key("test_translation"), -1).size();
  if (m > config.test_window) r.fail("entry '" + key("test_translation") + "': more samples than test_window");
  const Vector translation = r.get_vector(key("test_translation"), m);
  const Vector rotation = r.get_vector(key("test_rotation"), m);
  const std::vector<std::int64_t> outlier = r.get_integers(key("test_outlier"), m, 0, 1);
  for (Index i = 0; i < m; ++i) {
    if (!(translation(i) >= 0.0) || !(rotation(i) >= 0.0 && rotation(i) <= kMaxAngle)) {
      r.fail("entry '" + key("test_translation") + "' / '" + key("test_rotation") + "': sample " + std::to_string(i) +
             " is not an error (translation >= 0, rotation in [0, pi])");
    }
    model->test_.push_back({{translation(i), rotation(i)}, outlier[static_cast<std::size_t>(i)] != 0});
  }
  model->established_ = r.get_bool(key("established"));
  model->superseded_ = r.get_bool(key("superseded"));
  model->rival_recalled_ = r.get_bool(key("rival_recalled"));
  if ((model->superseded_ || model->rival_recalled_) && !model->established_) {
    r.fail("entry '" + key("superseded") + "' / '" + key("rival_recalled") + "': set on a model not established");
  }
  if (model->superseded_ && model->rival_recalled_) {
    r.fail("entry '" + key("superseded") + "': set with '" + key("rival_recalled") + "'");
  }
  model->seed_scores_ = static_cast<int>(r.get_int(key("seed_scores"), 0, config.train_window));
  model->n_scored_ = r.get_int(key("n_scored"), m, kMaxArchivedCount);
  if (model->trained()) {
    // The GPs and the window mean are a function of the training window.
    try {
      model->refit();
    } catch (const std::exception& e) {
      r.fail(what + ": its training window cannot be fitted (" + e.what() + ")");
    }
  }
  return model;
}

double LocalModel::cost() const {
  const TestError t = test_error();
  return config_.relative_error({t.translation, t.rotation});
}

}  // namespace myoctl::bodyscheme
