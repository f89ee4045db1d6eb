// LocalModel: learns a revolute link from noisy samples to within the noise,
// tells the right action dependency from a wrong one, leaves a flipped tag
// out as an outlier, freezes when the body changes and is valid again when
// it changes back, and checks its arguments.
#include <gtest/gtest.h>

#include <algorithm>

#include "myoctl/bodyscheme/local_model.h"
#include "myoctl/core/errors.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/se_kernel.h"
#include "planar_chain.h"

namespace myoctl::bodyscheme {
namespace {

LocalModelConfig noisy_config() {
  LocalModelConfig c;
  c.sigma_translation = 0.005;  // m: the chain's 2 mm per axis per marker, for a relative transform
  c.sigma_rotation = 0.03;      // rad
  return c;
}

testing::PlanarChain noisy_chain() {
  testing::PlanarChain chain;
  chain.position_noise = 0.002;
  chain.rotation_noise = 0.01;
  return chain;
}

// Feeds n babbling samples of link (from, to) of `chain` to `m`; returns the
// number the model flagged as outliers.
int feed(LocalModel& m, const testing::PlanarChain& chain, Rng& rng, int n) {
  int outliers = 0;
  for (int t = 0; t < n; ++t) {
    const Vector q = rng.uniform_vector(chain.n_joints(), -1.2, 1.2);
    const auto obs = chain.observe(q, rng);
    const auto s = m.add(q, relative_transform(*obs[m.from()], *obs[m.to()]));
    outliers += s && s->outlier;
  }
  return outliers;
}

// n babbling samples (actions, Z_12) of link (1, 2) of `chain`, for seed().
std::vector<std::pair<Vector, Pose>> babble_samples(const testing::PlanarChain& chain, Rng& rng, int n) {
  std::vector<std::pair<Vector, Pose>> samples;
  for (int t = 0; t < n; ++t) {
    const Vector q = rng.uniform_vector(chain.n_joints(), -1.2, 1.2);
    const auto obs = chain.observe(q, rng);
    samples.emplace_back(q, relative_transform(*obs[1], *obs[2]));
  }
  return samples;
}

TEST(LocalModel, LearnsARevoluteLinkToWithinTheNoise) {
  const auto chain = noisy_chain();
  Rng rng(1);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  EXPECT_FALSE(m.trained());
  EXPECT_THROW(m.predict(Vector::Zero(2)), std::logic_error);
  feed(m, chain, rng, 60);
  EXPECT_TRUE(m.valid());
  EXPECT_TRUE(m.established());
  EXPECT_EQ(m.n_train(), 30);
  const TestError t = m.test_error();
  EXPECT_EQ(t.n, 15);
  EXPECT_LT(t.translation, m.config().threshold_translation());
  // Against the exact transform the model is better than one observation.
  double model_error = 0, observation_error = 0;
  for (int k = 0; k < 200; ++k) {
    const Vector q = rng.uniform_vector(2, -1.0, 1.0);
    const auto exact = chain.poses(q);
    const auto seen = chain.observe(q, rng);
    const Pose truth = relative_transform(exact[1], exact[2]);
    model_error += transform_error(m.predict(q), truth).translation;
    observation_error += transform_error(relative_transform(*seen[1], *seen[2]), truth).translation;
  }
  EXPECT_LT(model_error, 0.6 * observation_error);
}

TEST(LocalModel, TheWrongActionOrNoActionIsNotValid) {
  const auto chain = noisy_chain();
  Rng rng(2);
  LocalModel wrong(1, 2, {0}, 2, noisy_config()), rigid(1, 2, {}, 2, noisy_config());
  LocalModel right(0, 2, {0, 1}, 2, noisy_config());
  for (int t = 0; t < 60; ++t) {
    const Vector q = rng.uniform_vector(2, -1.2, 1.2);
    const auto obs = chain.observe(q, rng);
    wrong.add(q, relative_transform(*obs[1], *obs[2]));
    rigid.add(q, relative_transform(*obs[1], *obs[2]));
    right.add(q, relative_transform(*obs[0], *obs[2]));
  }
  EXPECT_FALSE(wrong.valid());
  EXPECT_FALSE(rigid.valid());
  EXPECT_FALSE(wrong.established());
  EXPECT_TRUE(right.valid()) << right.test_error().translation;
  EXPECT_EQ(right.complexity(), 2);
}

TEST(LocalModel, AFlippedTagIsAnOutlierAndChangesNothing) {
  auto chain = noisy_chain();
  Rng rng(3);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  feed(m, chain, rng, 60);
  ASSERT_TRUE(m.valid());
  const Vector probe = Vector::Constant(2, 0.3);
  const Pose before = m.predict(probe);
  chain.flipped = 1.0;
  EXPECT_EQ(feed(m, chain, rng, 1), 1);
  EXPECT_TRUE(m.valid());
  const Pose after = m.predict(probe);
  EXPECT_EQ(before.position, after.position);  // the outlier was not learnt
  EXPECT_EQ(before.rotation, after.rotation);
  // Flips in 10 % of the samples leave it valid.
  chain.flipped = 0.1;
  const int outliers = feed(m, chain, rng, 100);
  EXPECT_GT(outliers, 3);
  EXPECT_TRUE(m.valid());
}

TEST(LocalModel, AnEstablishedModelDoesNotLearnASampleBeyondItsThresholds) {
  const auto chain = noisy_chain();
  Rng rng(5);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  feed(m, chain, rng, 60);
  ASSERT_TRUE(m.established());
  ASSERT_TRUE(m.valid());
  const Vector probe = Vector::Constant(2, 0.3);
  const Pose before = m.predict(probe);
  // Twice the translational threshold off: beyond it, but inside the
  // outlier gate (3 x the threshold), as the first samples of a small body
  // change are.
  const Vector q = Vector::Constant(2, 0.2);
  const auto obs = chain.observe(q, rng);
  Pose shifted = relative_transform(*obs[1], *obs[2]);
  shifted.position.x() += 2.0 * m.config().threshold_translation();
  const auto s = m.add(q, shifted);
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(s->outlier);
  EXPECT_GT(s->error.translation, m.config().threshold_translation());
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(m.predict(probe).position, before.position);  // not learnt
  EXPECT_EQ(m.predict(probe).rotation, before.rotation);
  // A sample within the thresholds is learnt.
  feed(m, chain, rng, 1);
  EXPECT_NE(m.predict(probe).position, before.position);
  // With learn_beyond_thresholds the shifted sample is learnt as well.
  LocalModelConfig c = noisy_config();
  c.learn_beyond_thresholds = true;
  Rng rng2(5);
  LocalModel learner(1, 2, {1}, 2, c);
  feed(learner, chain, rng2, 60);
  ASSERT_TRUE(learner.valid());
  const Pose learner_before = learner.predict(probe);
  learner.add(q, shifted);
  EXPECT_NE(learner.predict(probe).position, learner_before.position);
}

TEST(LocalModel, FreezesWhenTheJointBlocksAndIsValidAgainWhenReleased) {
  auto chain = noisy_chain();
  Rng rng(4);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  feed(m, chain, rng, 60);
  ASSERT_TRUE(m.valid());
  chain.block(1, 0.5);
  int detected = 0;
  for (; detected < 15 && m.valid(); ++detected) feed(m, chain, rng, 1);
  ASSERT_FALSE(m.valid());
  // change_samples in a row beyond the thresholds (a sample near the stuck
  // angle can still be predicted well, so allow a few more).
  EXPECT_GE(detected, m.config().change_samples);
  EXPECT_LE(detected, m.config().change_samples + 3);
  const Pose frozen = m.predict(Vector::Constant(2, -0.4));
  feed(m, chain, rng, 15);
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m.predict(Vector::Constant(2, -0.4)).position, frozen.position);  // not retrained
  // Released: recalled as soon as its last change_samples predictions are
  // within the thresholds (as many as noticed the block), not after its
  // whole test window has flushed.
  chain.release(1);
  int recalled = -1;
  for (int t = 0; t < 15 && recalled < 0; ++t) {
    feed(m, chain, rng, 1);
    if (m.valid()) recalled = t + 1;
  }
  // (change_samples in a row within the thresholds; noise can cost one more)
  ASSERT_LT(m.config().change_samples + 1, m.config().min_test);  // so the test tells the two apart
  EXPECT_GE(recalled, m.config().change_samples);
  EXPECT_LE(recalled, m.config().change_samples + 1);
  EXPECT_LT(m.test_error().n, 15);  // the failure-era errors were dropped
}

TEST(LocalModel, ASupersededModelIsFrozenUntilRecalledAndARecalledOneIsValidOnOneSample) {
  auto chain = noisy_chain();
  Rng rng(4);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  feed(m, chain, rng, 10);
  ASSERT_FALSE(m.established());
  EXPECT_THROW(m.supersede(), StateError);  // only an established model is frozen
  feed(m, chain, rng, 50);
  ASSERT_TRUE(m.established());
  ASSERT_TRUE(m.valid());
  EXPECT_THROW(m.recall(), StateError);  // valid: nothing to recall

  // One sample at q, far from where the blocked joint is stuck.
  const auto add_at = [&](const Vector& q) {
    const auto obs = chain.observe(q, rng);
    return *m.add(q, relative_transform(*obs[1], *obs[2]));
  };
  const Vector far = Vector::Constant(2, -1.0);
  const Vector probe = Vector::Constant(2, -0.4);

  // Superseded (as by a rival that predicted the body's new state): invalid
  // at once, and frozen: the changed body's sample is not learnt.
  m.supersede();
  EXPECT_TRUE(m.superseded());
  EXPECT_FALSE(m.valid());
  const Pose before = m.predict(probe);
  chain.block(1, 0.5);
  const long long scored = m.n_scored();
  EXPECT_FALSE(m.within_thresholds(add_at(far)));
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m.n_scored(), scored + 1);
  EXPECT_EQ(m.predict(probe).position, before.position);
  EXPECT_THROW(m.recall(), StateError);  // its last sample is beyond the thresholds
  // Back: one sample within is not enough by the usual rule (change_samples
  // in a row)...
  chain.release(1);
  ASSERT_TRUE(m.within_thresholds(add_at(far)));
  ASSERT_GT(m.config().change_samples, 1);
  EXPECT_FALSE(m.valid());
  // ...but recall() makes it valid on that one sample, the older test errors
  // dropped, and it learns again.
  m.recall();
  EXPECT_FALSE(m.superseded());
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(m.test_error().n, 1);
  feed(m, chain, rng, 1);
  EXPECT_TRUE(m.valid());
  EXPECT_NE(m.predict(probe).position, before.position);

  // Superseded again, then recalled by the usual rule: change_samples within in a row.
  m.supersede();
  feed(m, chain, rng, m.config().change_samples);
  EXPECT_FALSE(m.superseded());
  EXPECT_TRUE(m.valid());
}

TEST(LocalModel, SeedTrainsWithoutScoring) {
  const auto chain = noisy_chain();
  Rng rng(6);
  const auto samples = babble_samples(chain, rng, 40);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  m.seed(samples);
  EXPECT_EQ(m.n_train(), 30);
  EXPECT_EQ(m.test_error().n, 0);
  EXPECT_FALSE(m.valid());
  feed(m, chain, rng, m.config().min_test);
  EXPECT_TRUE(m.valid());  // tested on the samples after the seed only
  auto bad = samples;
  bad[3].first(0) = std::nan("");
  LocalModel fresh(1, 2, {1}, 2, noisy_config());
  EXPECT_THROW(fresh.seed(bad), std::invalid_argument);
  EXPECT_FALSE(fresh.trained());
}

TEST(LocalModel, SeedScoresEachSampleLeaveOneOutSoARightModelIsValidAtOnce) {
  const auto chain = noisy_chain();
  Rng rng(7);
  const auto samples = babble_samples(chain, rng, 15);
  LocalModel m(1, 2, {1}, 2, noisy_config());
  m.seed(samples, true);
  EXPECT_EQ(m.n_train(), 15);
  ASSERT_EQ(m.test_error().n, 15);
  EXPECT_TRUE(m.valid());
  // Each score is the error of a model fitted to the other 14: the plain
  // reference refits two GPs per sample, on the others' residuals from the
  // others' mean, with the kernel of the whole window (its signal variances:
  // the components' mean variance, as LocalModel's refit sets them).
  const LocalModelConfig c = noisy_config();
  Matrix Z(15, 12), A(15, 1);
  for (Index i = 0; i < 15; ++i) {
    Z.row(i) = to_components(samples[static_cast<std::size_t>(i)].second).transpose();
    A(i, 0) = samples[static_cast<std::size_t>(i)].first(1);
  }
  const Matrix centred = Z.rowwise() - Z.colwise().mean();
  const double rot_noise = c.sigma_rotation * c.sigma_rotation / 3.0;
  const double trans_noise = c.sigma_translation * c.sigma_translation / 3.0;
  const double rot_signal = std::max(centred.leftCols(9).squaredNorm() / (9.0 * 15), rot_noise);
  const double trans_signal = std::max(centred.rightCols(3).squaredNorm() / (3.0 * 15), trans_noise);
  double translation = 0.0, rotation = 0.0, refit_translation = 0.0, refit_rotation = 0.0;
  for (Index k = 0; k < 15; ++k) {
    Matrix A_others(14, 1), Z_others(14, 12);
    for (Index i = 0, r = 0; i < 15; ++i) {
      if (i == k) continue;
      A_others.row(r) = A.row(i);
      Z_others.row(r++) = Z.row(i);
    }
    const Eigen::Matrix<double, 1, 12> others_mean = Z_others.colwise().mean();
    const Matrix residual = Z_others.rowwise() - others_mean;
    gp::GaussianProcess rot(gp::SEKernel(Vector::Constant(1, c.lengthscale), rot_signal, rot_noise));
    gp::GaussianProcess trans(gp::SEKernel(Vector::Constant(1, c.lengthscale), trans_signal, trans_noise));
    rot.fit(A_others, residual.leftCols(9));
    trans.fit(A_others, residual.rightCols(3));
    Eigen::Matrix<double, 12, 1> predicted = others_mean.transpose();
    predicted.head<9>() += rot.predict(A.row(k).transpose()).mean;
    predicted.tail<3>() += trans.predict(A.row(k).transpose()).mean;
    const auto e = transform_error(from_components(predicted), samples[static_cast<std::size_t>(k)].second);
    translation += e.translation;
    rotation += e.rotation;
    // A model seeded on the others (its kernel from the 14): close to it.
    auto others = samples;
    others.erase(others.begin() + k);
    LocalModel refit(1, 2, {1}, 2, c);
    refit.seed(others);
    const auto f = refit.error(samples[static_cast<std::size_t>(k)].first, samples[static_cast<std::size_t>(k)].second);
    refit_translation += f.translation;
    refit_rotation += f.rotation;
  }
  EXPECT_EQ(m.test_error().inliers, 15);
  EXPECT_NEAR(m.test_error().translation, translation / 15, 1e-12);
  EXPECT_NEAR(m.test_error().rotation, rotation / 15, 1e-12);
  EXPECT_NEAR(m.test_error().translation, refit_translation / 15, 0.02 * refit_translation / 15);
  EXPECT_NEAR(m.test_error().rotation, refit_rotation / 15, 0.02 * refit_rotation / 15);
  // The final fit is the one seed() makes without scoring.
  LocalModel plain(1, 2, {1}, 2, noisy_config());
  plain.seed(samples);
  const Vector probe = Vector::Constant(2, 0.3);
  EXPECT_EQ(m.predict(probe).position, plain.predict(probe).position);
  EXPECT_EQ(m.predict(probe).rotation, plain.predict(probe).rotation);
  // A model on the wrong action is not valid: out of sample, the moving link
  // is not explained.
  LocalModel wrong(1, 2, {0}, 2, noisy_config());
  wrong.seed(samples, true);
  EXPECT_EQ(wrong.test_error().n, 15);
  EXPECT_FALSE(wrong.valid());
}

// 15 samples of a rigid link (joint 1 blocked at 0.4, the model without
// actions), the one at index 5 a flipped tag.
std::vector<std::pair<Vector, Pose>> rigid_samples_with_a_flip(Rng& rng) {
  auto chain = noisy_chain();
  chain.block(1, 0.4);
  auto samples = babble_samples(chain, rng, 15);
  chain.flipped = 1.0;
  const Vector q = rng.uniform_vector(2, -1.2, 1.2);
  const auto obs = chain.observe(q, rng);
  samples[5] = {q, relative_transform(*obs[1], *obs[2])};
  return samples;
}

TEST(LocalModel, SeedLeavesAFlippedTagOutOfItsScoresAndItsFit) {
  Rng rng(8);
  const auto samples = rigid_samples_with_a_flip(rng);
  LocalModel m(1, 2, {}, 2, noisy_config());
  m.seed(samples, true);
  // The flip biased every leave-one-out fit it was in by ~0.87/14 rad; scored
  // again without it, the others are inliers and the model is valid.
  EXPECT_EQ(m.test_error().n, 15);
  EXPECT_EQ(m.test_error().inliers, 14);
  EXPECT_TRUE(m.valid());
  // The final fit is the plain fit without the flip, and n_train says so.
  auto clean = samples;
  clean.erase(clean.begin() + 5);
  LocalModel plain(1, 2, {}, 2, noisy_config());
  plain.seed(clean);
  EXPECT_EQ(m.n_train(), 14);
  const Vector probe = Vector::Constant(2, 0.3);
  EXPECT_EQ(m.predict(probe).rotation, plain.predict(probe).rotation);
  EXPECT_EQ(m.predict(probe).position, plain.predict(probe).position);
  // Valid on its scored seed window (10 samples seen of the 15, say), its
  // full window: established at the next sample, with 11 test samples.
  LocalModel ten(1, 2, {}, 2, noisy_config());
  ten.seed(std::vector<std::pair<Vector, Pose>>(clean.begin(), clean.begin() + 10), true);
  ASSERT_TRUE(ten.valid());
  EXPECT_FALSE(ten.established());
  ten.add(clean[10].first, clean[10].second);
  ASSERT_LT(ten.test_error().n, ten.config().test_window);
  EXPECT_TRUE(ten.established());
  // Trained on the flip as well (no scoring), the rigid link's mean is
  // rotated toward the flip (about 0.02 rad once re-normalised): against the
  // exact transform its error is that bias, the clean fit's only the noise.
  LocalModel biased(1, 2, {}, 2, noisy_config());
  biased.seed(samples);
  auto exact = noisy_chain();
  exact.block(1, 0.4);
  const auto truth = exact.poses(probe);
  const Pose z = relative_transform(truth[1], truth[2]);
  const double bias = biased.error(probe, z).rotation;
  EXPECT_GT(bias, 0.015);
  EXPECT_LT(m.error(probe, z).rotation, bias / 3);
}

TEST(LocalModel, SeedLeavesOutAFlipOfHalfATurnAtSmallNoiseAndIsInvalidWithThree) {
  // A tag seen flipped by 2.6 rad (the deformed-limb runs' flips, where the
  // noise is small: gate 3 x 3 x 0.01 rad) in a seed window of 12: the
  // leave-one-out passes leave it out of the scores and the fit, and the
  // model is valid. Three such flips (25 %, more outliers than a valid model
  // may have) leave it invalid.
  Rng rng(8);
  auto chain = noisy_chain();
  chain.rotation_noise = 0.003;
  chain.block(1, 0.4);
  auto samples = babble_samples(chain, rng, 12);
  samples[4].second.rotation = Eigen::AngleAxisd(2.6, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                               samples[4].second.rotation;
  LocalModelConfig c = noisy_config();
  c.sigma_rotation = 0.01;
  LocalModel m(1, 2, {}, 2, c);
  m.seed(samples, true);
  EXPECT_EQ(m.test_error().n, 12);
  EXPECT_EQ(m.test_error().inliers, 11);
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(m.n_train(), 11);
  auto clean = samples;
  clean.erase(clean.begin() + 4);
  LocalModel plain(1, 2, {}, 2, c);
  plain.seed(clean);
  const Vector probe = Vector::Constant(2, 0.3);
  EXPECT_EQ(m.predict(probe).rotation, plain.predict(probe).rotation);
  auto three = samples;  // samples[4] flipped already
  three[9].second.rotation = Eigen::AngleAxisd(-2.6, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             three[9].second.rotation;
  three[2].second.rotation = Eigen::AngleAxisd(2.6, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             three[2].second.rotation;
  LocalModel three_flips(1, 2, {}, 2, c);
  three_flips.seed(three, true);
  EXPECT_FALSE(three_flips.valid());
}

TEST(LocalModel, AYoungModelThatPredictsItsDataDoesNotLearnAFlippedTag) {
  Rng rng(9);
  auto samples = rigid_samples_with_a_flip(rng);
  const auto flip = samples[5];
  samples.erase(samples.begin() + 5);
  LocalModel m(1, 2, {}, 2, noisy_config());
  m.seed(samples, true);
  ASSERT_TRUE(m.valid());
  ASSERT_FALSE(m.established());  // established in add(), once valid there
  const Vector probe = Vector::Constant(2, 0.3);
  const Pose before = m.predict(probe);
  const auto s = m.add(flip.first, flip.second);
  ASSERT_TRUE(s && s->outlier);
  EXPECT_EQ(m.predict(probe).rotation, before.rotation);  // not learnt
  EXPECT_EQ(m.n_train(), 14);
  // A model with too few test samples to judge (fewer than min_test) learns
  // every sample: what it mispredicts may be a region it has not seen yet.
  LocalModel young(1, 2, {}, 2, noisy_config());
  young.add(samples[0].first, samples[0].second);
  const auto s2 = young.add(flip.first, flip.second);
  ASSERT_TRUE(s2 && s2->outlier);
  EXPECT_EQ(young.n_train(), 2);
}

TEST(LocalModel, AYoungModelThatMispredictsDropsTheFlipsItLearntWithDropContradicted) {
  // A new model of a link at a small noise (the vision core's), learning
  // from its first sample with flipped tag poses among them: while it
  // mispredicts most of its test window it learns every sample, the flips
  // too. Kept, they spoil its fit and it stays invalid; dropped as the
  // samples their window contradicts most, it becomes valid.
  LocalModelConfig c = noisy_config();
  c.sigma_translation = 0.0015;
  c.sigma_rotation = 0.005;
  auto chain = noisy_chain();
  chain.position_noise = 0.0003;
  chain.rotation_noise = 0.001;
  const auto run = [&](bool drop, int* spoilt, int* n_train) {
    LocalModelConfig cc = c;
    cc.drop_contradicted = drop;
    LocalModel m(1, 2, {1}, 2, cc);
    Rng rng(11);
    for (int t = 0; t < 32; ++t) {
      chain.flipped = (t == 3 || t == 7 || t == 12 || t == 20) ? 1.0 : 0.0;
      feed(m, chain, rng, 1);
      // A window smaller than the test window drops nothing (its
      // predictions are extrapolation).
      if (t + 1 < cc.test_window) {
        EXPECT_EQ(m.n_train(), t + 1) << "sample " << t;
      }
    }
    chain.flipped = 0.0;
    // Flips left in the training window: its fit mispredicts the exact
    // transform beyond the threshold somewhere.
    Rng probe_rng(12);
    double worst = 0;
    for (int k = 0; k < 30; ++k) {
      const Vector q = probe_rng.uniform_vector(2, -1.0, 1.0);
      const auto exact = chain.poses(q);
      worst = std::max(worst, m.error(q, relative_transform(exact[1], exact[2])).translation);
    }
    *spoilt = worst > m.config().threshold_translation();
    *n_train = m.n_train();
    return m.valid();
  };
  int spoilt = 0, n_train = 0;
  EXPECT_FALSE(run(false, &spoilt, &n_train));  // 4 flips among its 30: inliers 0.67
  EXPECT_EQ(spoilt, 1);
  EXPECT_EQ(n_train, 30);
  EXPECT_TRUE(run(true, &spoilt, &n_train));  // valid from the 25th sample on
  EXPECT_EQ(spoilt, 0);
  EXPECT_EQ(n_train, 28);  // the 32 samples but the 4 flips
}

TEST(LocalModel, SeedWithDropContradictedLeavesOutTheFlipsOneAtATime) {
  // A revolute link's seed window of 7 at a small noise with a flip of half
  // a turn: with drop_contradicted the flip, the sample the others
  // contradict most, leaves the fit and the other 6 are kept, the final fit
  // that of the 6 clean samples.
  Rng rng(13);
  auto chain = noisy_chain();
  chain.position_noise = 0.0003;
  chain.rotation_noise = 0.001;
  auto samples = babble_samples(chain, rng, 7);
  samples[2].second.rotation = Eigen::AngleAxisd(2.6, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                               samples[2].second.rotation;
  LocalModelConfig c = noisy_config();
  c.sigma_translation = 0.0015;
  c.sigma_rotation = 0.005;
  c.drop_contradicted = true;
  LocalModel m(1, 2, {1}, 2, c);
  m.seed(samples, true);
  EXPECT_EQ(m.n_train(), 6);
  EXPECT_EQ(m.test_error().n, 7);
  auto clean = samples;
  clean.erase(clean.begin() + 2);
  LocalModel plain(1, 2, {1}, 2, c);
  plain.seed(clean);
  const Vector probe = Vector::Constant(2, 0.3);
  EXPECT_EQ(m.predict(probe).rotation, plain.predict(probe).rotation);
  EXPECT_EQ(m.predict(probe).position, plain.predict(probe).position);
  // The flip, scored against the final fit, is an outlier (so are some of
  // the kept ones: 7 samples leave-one-out at this noise are extrapolation
  // near the range's ends).
  EXPECT_GE(m.test_error().n - m.test_error().inliers, 1);
  // Without the setting the inliers of the fit to all 7 are kept; the flip
  // biases every leave-one-out fit it is in beyond the gate, none is an
  // inlier, and all 7 are kept, the flip too.
  c.drop_contradicted = false;
  LocalModel kept_inliers(1, 2, {1}, 2, c);
  kept_inliers.seed(samples, true);
  EXPECT_EQ(kept_inliers.n_train(), 7);
  EXPECT_FALSE(kept_inliers.valid());
}

TEST(LocalModel, IsEstablishedOnlyOnceValidOnAFullTestWindow) {
  // Valid on its first min_test samples, a model of a revolute link has seen
  // little of the joint's range: a sample it mispredicts there is learnt,
  // not taken for a changed body (which would freeze it half-trained).
  // Without drop_contradicted, which would then drop the samples of the
  // changed body the others contradict (its own tests above).
  auto chain = noisy_chain();
  Rng rng(5);
  LocalModelConfig young = noisy_config();
  young.drop_contradicted = false;
  LocalModel m(1, 2, {1}, 2, young);
  int t = 0;
  for (; t < 40 && !m.valid(); ++t) feed(m, chain, rng, 1);
  ASSERT_TRUE(m.valid());
  ASSERT_LT(m.test_error().n, m.config().test_window);
  EXPECT_FALSE(m.established());
  const int trained = m.n_train();
  chain.block(1, 0.5);  // beyond the thresholds for a while: it keeps learning
  feed(m, chain, rng, m.config().change_samples);
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m.n_train(), trained + m.config().change_samples);
  // Valid on a full window: established, and then frozen by a change.
  chain.release(1);
  LocalModel full(1, 2, {1}, 2, noisy_config());
  feed(full, chain, rng, 60);
  ASSERT_TRUE(full.established());
  chain.block(1, 0.5);
  feed(full, chain, rng, full.config().change_samples);
  ASSERT_FALSE(full.valid());
  const Vector probe = Vector::Constant(2, -0.4);
  const Pose frozen = full.predict(probe);
  feed(full, chain, rng, 10);
  EXPECT_EQ(full.predict(probe).position, frozen.position);
}

TEST(LocalModel, ChecksItsArguments) {
  const LocalModelConfig c = noisy_config();
  EXPECT_THROW(LocalModel(1, 1, {}, 2, c), std::invalid_argument);
  EXPECT_THROW(LocalModel(-1, 1, {}, 2, c), std::invalid_argument);
  EXPECT_THROW(LocalModel(0, 1, {2}, 2, c), std::invalid_argument);
  EXPECT_THROW(LocalModel(0, 1, {1, 1}, 2, c), std::invalid_argument);
  // A bounded action count (a fuzzed archive with 134 million sized a 1 GB action vector: a 13 s timeout).
  EXPECT_THROW(LocalModel(0, 1, {0}, LocalModel::kMaxActions + 1, c), std::invalid_argument);
  EXPECT_NO_THROW(LocalModel(0, 1, {0}, LocalModel::kMaxActions, c));
  LocalModelConfig bad = c;
  bad.min_test = 16;
  try {
    LocalModel(0, 1, {}, 2, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_test"), std::string::npos);
  }
  LocalModel m(0, 1, {1, 0}, 2, c);
  EXPECT_EQ(m.actions(), (std::vector<int>{0, 1}));
  EXPECT_THROW(m.add(Vector::Zero(3), Pose{}), std::invalid_argument);
  EXPECT_THROW(m.add(Vector::Constant(2, std::nan("")), Pose{}), std::invalid_argument);
  Pose p;
  p.rotation *= 2;
  EXPECT_THROW(m.add(Vector::Zero(2), p), std::invalid_argument);
  EXPECT_FALSE(m.trained());  // nothing was learnt from the rejected calls
}

}  // namespace
}  // namespace myoctl::bodyscheme
