// One local model of a body scheme (Sturm et al., §IV-B): the relative
// transform Z_ij between body parts i and j as a function of a subset A_ij of
// the action signals (the requested joint angles), M(Z_ij | A_ij).
//
// Regression. Two exact GPs (gp::GaussianProcess) with a squared-exponential
// kernel on the |A_ij| actions, one for the 9 rotation components and one
// for the 3 translation components; every component is an independent GP
// output (the paper's 12 independent components), on residuals from the
// training window's mean, and the predicted rotation is re-normalised
// (rigid_transform.h). Each GP's signal variance is the mean variance of its
// components over the training window (at least its noise variance), so no
// output scale has to be configured; the noise variances come from the
// observation noise, σ²/3 per component. A model with no actions (|A_ij| = 0,
// a rigid link) predicts the re-normalised window mean.
//
// Online protocol, one sample (a, Z) at a time through add():
//   1. once trained, the model predicts Z from a before seeing it and
//      records the errors (Eqs. 5–7) in its test window (the last
//      test_window samples): every test error is out of sample;
//   2. a sample whose error exceeds outlier_factor × the validity threshold
//      is an outlier for this model (a flipped square-tag pose, a wrong
//      detection): it is left out of the test error's mean and, when the
//      model is established or its test window holds at least min_test
//      samples, min_inlier_fraction of them inliers, out of its training
//      window (one flipped pose in a rigid link's window of 30 would shift
//      its mean by about 0.02 rad for 30 samples);
//   3. the sample joins the training window (the last train_window samples)
//      and the GPs are refitted, unless the model is established and invalid:
//      an established model that stops predicting its data (a blocked joint,
//      a bent link) is frozen as it was, kept for when the body returns to
//      the state it describes, not retrained on the changed body. An
//      established valid model does not learn a sample it mispredicts
//      beyond a threshold either (unless learn_beyond_thresholds): learning
//      the first samples of a change would absorb it (a blocked roll joint
//      at the paper's noise moved the end link's rotation by less than the
//      outlier gate, and the model followed it) before change_samples of
//      them in a row notice it;
//   4. with drop_contradicted, a model that learnt in step 3 while neither
//      established nor mostly inliers then drops from its training window
//      the sample the others contradict most, if that sample's leave-one-out
//      error is beyond the outlier gate plus 3 of the leave-one-out
//      prediction's RMS errors (the allowance keeps a sample the others
//      are far from), once the window holds test_window samples (fewer are
//      extrapolation everywhere): a young model that mispredicts most
//      samples learns them all, flipped poses too, and one flip kept in the
//      window spoils every prediction (the mean and the GPs' residuals).
// Validity (the paper's test, θ = 3σ): at least min_test samples in the test
// window (an established model: min(min_test, change_samples)), the mean
// translational error of its inliers < 3 σ_trans, the mean rotational
// error < 3 σ_rot, at least min_inlier_fraction of them inliers (so a
// body change whose errors are all outliers is invalid too), and not the
// last change_samples samples all beyond a threshold: a body
// change is noticed within change_samples samples, not after the window's
// mean has caught up with it.
// A model is established once it has been valid on a full test window
// (test_window samples, or all of a scored seed window: valid on fewer, it
// may not have seen most of its actions' range, and it keeps learning). A
// frozen model is recalled
// (valid again at once) when each of its last change_samples samples is
// predicted within the thresholds (the same evidence, mirrored, that noticed
// the change; min_test applies to a model never yet valid): its older test
// errors, from the other body state, are then dropped from the window.
// Between two models of the same parts one sample can decide (BodyScheme's
// rival recall): supersede() marks a model that mispredicted a sample its
// rival predicted as no longer describing the body (invalid, so frozen,
// until recalled), recall() makes the frozen rival valid again on that one
// sample.
//
// Cost: add() refits two GPs of at most train_window points, O(W³) and
// allocating (with drop_contradicted, a young model that mispredicts: plus
// its window's leave-one-out predictions from that fit and at most one more
// refit); seed() with leave-one-out scoring fits once per pass (at most
// 3 passes; with drop_contradicted, once per dropped sample, at most W / 3)
// and takes every sample's leave-one-out prediction from that one
// factorisation, O(W³) per pass;
// predict() is O(W |A|) and allocates its result.
//
// Archive (save/load, core/archive.h): the settings, the training and test
// windows, the counters and the recall flags; the GPs are refitted from the training window on
// load (the fit is a function of the window, so the loaded model predicts
// and learns bit for bit as the saved one). Load checks every entry (window
// sizes, sorted distinct actions, proper rotations, errors >= 0) and raises
// FormatError naming the file and the entry.
//
// Threading: the const methods may run concurrently; add() needs exclusive
// access.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "myoctl/bodyscheme/rigid_transform.h"
#include "myoctl/core/archive.h"
#include "myoctl/gp/gaussian_process.h"

namespace myoctl::bodyscheme {

struct LocalModelConfig {
  double sigma_translation = 0.01;   // m, RMS translational noise of an observed Z (> 0)
  double sigma_rotation = 0.02;      // rad, RMS rotational noise of an observed Z (> 0)
  double lengthscale = 1.0;          // rad, SE lengthscale on every action signal (> 0)
  int train_window = 30;             // samples (the paper's 30), >= 1
  int test_window = 15;              // samples (the paper's |D_test| = 15), >= 1
  int min_test = 5;                  // test samples before a model can be valid, 1..test_window
  double outlier_factor = 3.0;       // outlier gate in units of the threshold 3σ (>= 1)
  double min_inlier_fraction = 0.8;  // of the test window, in (0, 1]
  int change_samples = 3;            // this many samples in a row beyond the thresholds: invalid at once, >= 1
  // Whether an established valid model learns a sample it mispredicts
  // beyond a threshold (the protocol's step 3 below; false: it does not).
  bool learn_beyond_thresholds = false;
  // Whether a young model that mispredicts most of its test window drops
  // from its training window the sample the others contradict most (the
  // protocol's step 4 below; false: it keeps every sample it learnt, the
  // behaviour before it was added). True: a flipped tag pose learnt by a
  // young model otherwise spoils its fit for good.
  bool drop_contradicted = true;

  double threshold_translation() const { return 3.0 * sigma_translation; }
  double threshold_rotation() const { return 3.0 * sigma_rotation; }
  // An error's translational plus rotational part, each relative to its
  // threshold (a prediction within both thresholds scores below 2).
  double relative_error(const TransformError& e) const {
    return e.translation / threshold_translation() + e.rotation / threshold_rotation();
  }
  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
  // Under key prefix `prefix` of an open archive; load_from checks each
  // field's range (FormatError) and validate().
  void save_to(ArchiveWriter& w, const std::string& prefix) const;
  static LocalModelConfig load_from(const ArchiveReader& r, const std::string& prefix);
};

// The model's record of one sample it predicted before training on it.
struct SampleError {
  TransformError error;
  bool outlier = false;
};

// Over the test window: means of the inliers' errors (0 if none).
struct TestError {
  double translation = 0.0;  // m
  double rotation = 0.0;     // rad
  int n = 0;                 // samples in the window
  int inliers = 0;
  double inlier_fraction() const { return n > 0 ? static_cast<double>(inliers) / n : 0.0; }
};

class LocalModel {
 public:
  // The most action signals a model takes (a loaded archive is bounded by
  // it before its action vector is sized).
  static constexpr int kMaxActions = 1024;
  // Parts `from` != `to` (>= 0), `actions`: distinct indices into an action
  // vector of n_actions signals (0..kMaxActions; each in [0, n_actions),
  // sorted on return).
  LocalModel(int from, int to, std::vector<int> actions, int n_actions, const LocalModelConfig& config);

  int from() const { return from_; }
  int to() const { return to_; }
  const std::vector<int>& actions() const { return actions_; }
  int complexity() const { return static_cast<int>(actions_.size()); }
  int n_actions() const { return n_actions_; }
  const LocalModelConfig& config() const { return config_; }

  // The sample (a: dim n_actions, finite; z: a proper rigid transform) is
  // scored, then learnt as described above. Returns its error if the model
  // could predict it (it had trained before), else nullopt.
  std::optional<SampleError> add(const VectorRef& a, const Pose& z);
  // Trains on samples (a newly sampled model's start from the recent
  // samples): the training window takes the last train_window of them, one
  // refit. With score_leave_one_out (and at least 2 of them), each of those
  // is first scored as add() scores a sample, predicted by the model fitted
  // to the others (leave-one-out: every test error out of sample; the
  // window mean is the others', the kernel's signal variances the whole
  // window's, as in a GP's leave-one-out with fixed hyperparameters), so the
  // model can be valid at once; the scoring is repeated without the
  // outliers it finds (at most 3 passes, until they stay the same), and
  // the final fit leaves them out; with drop_contradicted, the samples the
  // others contradict most leave the fit one at a time instead (at most a
  // third of them), and the kept ones are scored leave-one-out, the others
  // by the final fit. Without, its test window fills from later samples. Same checks as add(); nothing changes if one fails.
  void seed(const std::vector<std::pair<Vector, Pose>>& samples, bool score_leave_one_out = false);

  bool trained() const { return !train_.empty(); }
  bool valid() const;
  // Has been valid on a full test window (then frozen when invalid).
  bool established() const { return established_; }
  int n_train() const { return static_cast<int>(train_.size()); }
  // Samples scored since the model was made (its test window holds the last
  // test_window of them).
  long long n_scored() const { return n_scored_; }
  TestError test_error() const;
  // A scored sample that is an inlier predicted within both thresholds.
  bool within_thresholds(const SampleError& s) const;
  // The cost the structure search ranks valid models by: the inliers' mean
  // translational plus rotational error, each relative to its threshold
  // (so a valid model costs less than 2).
  double cost() const;

  // Predicted Z_ij at the actions a (dim n_actions). StateError before
  // the first sample.
  Pose predict(const VectorRef& a) const;
  // The error of the prediction at a against an observed z, without
  // learning.
  TransformError error(const VectorRef& a, const Pose& z) const;
  // The same with the outlier gate, as add() would score it (StateError
  // before the first sample).
  SampleError score(const VectorRef& a, const Pose& z) const;

  // Rival recall (see the top of this file). supersede(): an established
  // model is invalid from now on (the next add() records its sample and
  // leaves it frozen) until it is recalled, by either rule. recall(): a
  // frozen (established, invalid) model whose last scored sample is within
  // the thresholds is valid again on that sample alone; its older test
  // errors are dropped. Both throw StateError when their condition does
  // not hold.
  void supersede();
  void recall();
  bool superseded() const { return superseded_; }

  // Archive of type "LocalModel" (see the top of this file).
  void save(const std::string& path) const;
  static std::unique_ptr<LocalModel> load(const std::string& path);
  // The model's state (not its settings) under key prefix `prefix` of an
  // open archive, and back with the settings `config` (BodyScheme stores
  // its models this way, with one copy of their shared settings).
  void save_to(ArchiveWriter& w, const std::string& prefix) const;
  static std::unique_ptr<LocalModel> load_from(const ArchiveReader& r, const std::string& prefix,
                                               const LocalModelConfig& config);

 private:
  struct Sample {
    Vector a;  // the model's actions (dim |A|)
    Eigen::Matrix<double, 12, 1> z;
  };
  Vector select(const VectorRef& a) const;
  void check_actions(const VectorRef& a) const;
  void push_training(const VectorRef& a, const Pose& z);
  // The error of a prediction against z and the outlier gate.
  SampleError score_prediction(const Pose& predicted, const Pose& z) const;
  // seed(): scores[k] for each kept sample k (keep[k], at least 2 of them,
  // the model fitted to them), predicted by the fit to the other kept ones.
  void score_kept_leave_one_out(const std::vector<char>& keep, const std::vector<std::pair<Vector, Pose>>& samples,
                                std::size_t first, std::vector<SampleError>& scores) const;
  // A training sample predicted by the fit to the others, with the
  // prediction's variance per rotation and per translation component (the
  // noise's alone unless asked for: they cost a triangular inverse per GP).
  struct LeaveOneOut {
    Pose pose;
    double variance_rotation, variance_translation;
  };
  // The training window's samples, each predicted by the fit to the others
  // (the model fitted to train_, at least 2 samples).
  std::vector<LeaveOneOut> leave_one_out_predictions(bool with_variances) const;
  // drop_contradicted (add(): at least test_window samples; seed(): at
  // least max(min_test, 3), at most a third of them dropped): the sample
  // whose leave-one-out error is furthest beyond the outlier gate (plus 3
  // of the prediction's RMS errors), if any is, leaves it and the model is
  // refitted.
  void drop_most_contradicted_sample();
  // That sample's index in train_ (-1: none, or too few samples).
  int most_contradicted_sample() const;
  // Puts a score into the test window.
  void record(const SampleError& s);
  // At least min_test test samples, min_inlier_fraction of them inliers.
  bool mostly_inliers() const;
  // The last k test samples exist and are all within (or all not within) the thresholds.
  bool last_samples_all(int k, bool within) const;
  void refit();

  int from_, to_;
  std::vector<int> actions_;
  int n_actions_;
  LocalModelConfig config_;
  std::deque<Sample> train_;
  std::deque<SampleError> test_;
  bool established_ = false;
  bool superseded_ = false;      // invalid until recalled (supersede())
  bool rival_recalled_ = false;  // recalled on one sample (recall()): valid on a window of one
  int seed_scores_ = 0;  // samples scored leave-one-out by seed()
  long long n_scored_ = 0;
  Eigen::Matrix<double, 12, 1> mean_ = Eigen::Matrix<double, 12, 1>::Zero();  // window mean
  std::optional<gp::GaussianProcess> rotation_gp_, translation_gp_;           // |A| >= 1 only
};

}  // namespace myoctl::bodyscheme
