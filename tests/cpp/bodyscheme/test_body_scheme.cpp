// BodyScheme on synthetic chains: the learned structure is the true
// kinematic chain (also with missing and flipped markers), prediction
// through it, reaching a target, determinism, detecting a blocked joint and
// recovering from it, returning at once to the remembered structure after
// the repair, and argument checks.
#include <gtest/gtest.h>

#include <algorithm>

#include "myoctl/bodyscheme/body_scheme.h"
#include "planar_chain.h"

namespace myoctl::bodyscheme {
namespace {

testing::PlanarChain noisy_chain(int links) {
  testing::PlanarChain chain;
  chain.lengths = std::vector<double>(links, 0.2);
  chain.position_noise = 0.002;
  chain.rotation_noise = 0.01;
  return chain;
}

void babble(BodyScheme& scheme, const testing::PlanarChain& chain, Rng& rng, int n) {
  for (int t = 0; t < n; ++t) {
    const Vector q = rng.uniform_vector(chain.n_joints(), -1.2, 1.2);
    scheme.observe(q, chain.observe(q, rng));
  }
}

// `scheme` learns the chain from 60 samples; then its end joint is blocked at 0.4 rad.
void learn_then_block_the_end_joint(BodyScheme& scheme, testing::PlanarChain& chain, Rng& rng) {
  babble(scheme, chain, rng, 60);
  chain.block(1, 0.4);
}

// The structure as (from, to, actions) triples, sorted.
std::vector<std::tuple<int, int, std::vector<int>>> links(const BodyScheme& scheme) {
  std::vector<std::tuple<int, int, std::vector<int>>> out;
  for (const auto& e : scheme.structure()) out.emplace_back(e.from, e.to, e.actions);
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<std::tuple<int, int, std::vector<int>>> kChain3{{0, 1, {0}}, {1, 2, {1}}, {2, 3, {2}}};
const std::vector<std::tuple<int, int, std::vector<int>>> kChain2{{0, 1, {0}}, {1, 2, {1}}};
// The two-link chain with its end joint blocked: the last link rigid (no action).
const std::vector<std::tuple<int, int, std::vector<int>>> kChain2RigidEnd{{0, 1, {0}}, {1, 2, {}}};

TEST(BodyScheme, LearnsTheKinematicChainFromScratch) {
  const auto chain = noisy_chain(3);
  BodyScheme scheme(testing::scheme_config(chain));
  EXPECT_EQ(scheme.n_models(), 6 * 4);  // 6 pairs × (no action + 3 single actions)
  Rng rng(7);
  babble(scheme, chain, rng, 60);
  ASSERT_TRUE(scheme.structure_valid());
  EXPECT_EQ(links(scheme), kChain3);
}

TEST(BodyScheme, LearnsTheChainWithMissingAndFlippedMarkers) {
  auto chain = noisy_chain(3);
  chain.missing = 0.15;
  chain.flipped = 0.05;
  BodyScheme scheme(testing::scheme_config(chain));
  Rng rng(8);
  babble(scheme, chain, rng, 120);
  ASSERT_TRUE(scheme.has_structure());
  EXPECT_EQ(links(scheme), kChain3);
}

TEST(BodyScheme, PredictsThroughTheTreeAndReachesATarget) {
  const auto chain = noisy_chain(2);
  BodyScheme scheme(testing::scheme_config(chain));
  Rng rng(9);
  babble(scheme, chain, rng, 80);
  ASSERT_TRUE(scheme.structure_valid());
  // Prediction of the end marker relative to the base, against the truth.
  double worst = 0;
  for (int k = 0; k < 30; ++k) {
    const Vector q = rng.uniform_vector(2, -1.0, 1.0);
    const auto exact = chain.poses(q);
    const auto predicted = scheme.predict(q);
    EXPECT_EQ(predicted[0].position, Eigen::Vector3d::Zero());
    worst = std::max(worst, (predicted[2].position - relative_transform(exact[0], exact[2]).position).norm());
  }
  EXPECT_LT(worst, 0.01);
  // Reach a point the arm attains at q* (in the base marker's frame).
  const Vector q_star = (Vector(2) << 0.6, -0.5).finished();
  const auto exact = chain.poses(q_star);
  const Eigen::Vector3d target = relative_transform(exact[0], exact[2]).position;
  const Vector lo = Vector::Constant(2, -1.2), hi = Vector::Constant(2, 1.2);
  const auto r = scheme.reach(2, target, Vector::Zero(2), lo, hi);
  // The learned surface passes within its model error of the target, so
  // the residual is not zero: the descent stops at the closest point, which
  // is q* to within the model error.
  EXPECT_LT(r.predicted_error, 0.01);
  EXPECT_LT((r.actions - q_star).norm(), 0.03) << r.actions.transpose();
  EXPECT_LT(r.iterations, 50);
  // Several starts: the best of them, never worse than the first alone.
  Matrix starts(3, 2);
  starts << 0, 0, 1.0, -1.0, -1.0, 1.0;
  const auto best = scheme.reach_from(2, target, starts, lo, hi);
  EXPECT_LE(best.predicted_error, r.predicted_error + 1e-12);
  EXPECT_THROW(scheme.reach_from(2, target, Matrix(0, 2), lo, hi), std::invalid_argument);
  EXPECT_THROW(scheme.reach_from(2, target, Matrix::Zero(1, 3), lo, hi), std::invalid_argument);
  const auto reached = chain.poses(r.actions);
  EXPECT_LT((relative_transform(reached[0], reached[2]).position - target).norm(), 0.01);
}

TEST(BodyScheme, IsDeterministic) {
  auto chain = noisy_chain(2);
  chain.missing = 0.1;
  BodyScheme a(testing::scheme_config(chain)), b(testing::scheme_config(chain));
  Rng ra(11), rb(11);
  babble(a, chain, ra, 50);
  babble(b, chain, rb, 50);
  const Vector q = Vector::Constant(2, 0.2);
  EXPECT_EQ(a.predict(q)[2].position, b.predict(q)[2].position);
  EXPECT_EQ(links(a), links(b));
}

TEST(BodyScheme, DetectsABlockedJointRecoversAndReturnsAfterTheRepair) {
  auto chain = noisy_chain(2);
  const BodySchemeConfig c = testing::scheme_config(chain);
  BodyScheme scheme(c);
  Rng rng(12);
  babble(scheme, chain, rng, 60);
  ASSERT_EQ(links(scheme), kChain2);

  // Block the end-effector joint: the structure turns invalid within a few
  // samples, and after `patience` samples a rigid model of the last link
  // (no action) is sampled and found.
  chain.block(1, 0.4);
  int detected = -1, recovered = -1;
  for (int t = 0; t < 40 && recovered < 0; ++t) {
    const Vector q = rng.uniform_vector(2, -1.2, 1.2);
    const ObserveReport r = scheme.observe(q, chain.observe(q, rng));
    if (detected < 0 && !r.tree_found) detected = t;
    if (detected >= 0 && r.tree_found) recovered = t;
  }
  EXPECT_GE(detected, 0);
  EXPECT_LE(detected, 5);
  ASSERT_GE(recovered, c.patience - 1);
  EXPECT_LE(recovered, c.patience + 10);
  EXPECT_EQ(links(scheme), kChain2RigidEnd);

  // Repair: the remembered model of the moving joint explains the body again
  // as soon as its test window has flushed, without sampling.
  chain.release(1);
  int back = -1, sampled = 0;
  for (int t = 0; t < 30 && back < 0; ++t) {
    const Vector q = rng.uniform_vector(2, -1.2, 1.2);
    const ObserveReport r = scheme.observe(q, chain.observe(q, rng));
    sampled += r.models_sampled;
    if (r.tree_found && links(scheme)[1] == std::make_tuple(1, 2, std::vector<int>{1})) back = t;
  }
  EXPECT_GE(back, 0);
  EXPECT_EQ(sampled, 0);
}

// Block, recover, repair and block again at the same angle: the samples from
// the repair until the moving joint's model is back in the structure, and
// from the second block until the rigid one is (-1: not within 30), with
// the models sampled meanwhile and the remembered models recalled.
struct Returns {
  int after_repair = -1, after_block_again = -1, sampled = 0, recalled = 0;
};
Returns returns_to_remembered_states(bool rival_recall) {
  auto chain = noisy_chain(2);
  BodySchemeConfig c = testing::scheme_config(chain);
  c.rival_recall = rival_recall;
  BodyScheme scheme(c);
  Rng rng(12);
  learn_then_block_the_end_joint(scheme, chain, rng);
  babble(scheme, chain, rng, 60);
  const auto rigid = std::make_tuple(1, 2, std::vector<int>{});
  const auto moving = std::make_tuple(1, 2, std::vector<int>{1});
  EXPECT_EQ(links(scheme)[1], rigid);
  Returns out;
  const auto until = [&](const std::tuple<int, int, std::vector<int>>& link) {
    for (int t = 0; t < 30; ++t) {
      const Vector q = rng.uniform_vector(2, -1.2, 1.2);
      const ObserveReport r = scheme.observe(q, chain.observe(q, rng));
      out.sampled += r.models_sampled;
      out.recalled += r.models_recalled;
      if (r.tree_found && links(scheme)[1] == link) return t;
    }
    return -1;
  };
  chain.release(1);
  out.after_repair = until(moving);
  babble(scheme, chain, rng, 30);
  chain.block(1, 0.4);
  out.after_block_again = until(rigid);
  return out;
}

TEST(BodyScheme, RivalRecallReturnsToARememberedStateOnTheFirstSampleThatTellsThemApart) {
  const int k = BodySchemeConfig().local.change_samples;
  const Returns rival = returns_to_remembered_states(true);
  const Returns usual = returns_to_remembered_states(false);
  // Without: change_samples in a row beyond for the one model, within for the
  // other (a sample near the stuck angle tells nothing: a few more).
  EXPECT_GE(usual.after_repair, k - 1);
  EXPECT_GE(usual.after_block_again, k - 1);
  EXPECT_EQ(usual.recalled, 0);
  // With: at the first sample that tells the two apart, whichever state.
  EXPECT_GE(rival.after_repair, 0);
  EXPECT_LT(rival.after_repair, k - 1);
  EXPECT_GE(rival.after_block_again, 0);
  EXPECT_LT(rival.after_block_again, k - 1);
  EXPECT_GE(rival.recalled, 2);
  // Neither sampled a new model: the remembered ones explained the body.
  EXPECT_EQ(rival.sampled, 0);
  EXPECT_EQ(usual.sampled, 0);
}

TEST(BodyScheme, FlippedAndMissingTagsSwitchToNoRival) {
  auto chain = noisy_chain(2);
  BodyScheme scheme(testing::scheme_config(chain));
  Rng rng(12);
  learn_then_block_the_end_joint(scheme, chain, rng);
  babble(scheme, chain, rng, 60);
  chain.release(1);
  babble(scheme, chain, rng, 30);
  ASSERT_EQ(links(scheme), kChain2);
  // A remembered rigid model of link (1, 2) is there; a flipped tag is beyond
  // the thresholds of both, so the structure stays.
  chain.flipped = 0.1;
  chain.missing = 0.1;
  int recalled = 0, outliers = 0;
  for (int t = 0; t < 300; ++t) {
    const Vector q = rng.uniform_vector(2, -1.2, 1.2);
    const ObserveReport r = scheme.observe(q, chain.observe(q, rng));
    recalled += r.models_recalled;
    outliers += r.outliers;
  }
  EXPECT_GT(outliers, 20);
  EXPECT_EQ(recalled, 0);
  EXPECT_EQ(links(scheme), kChain2);
}

// After a block that the structure takes `delay` samples to notice (the
// end effector's marker unseen meanwhile): the samples from the block to
// the first sampling of new models.
int samples_to_sampling(bool from_first_failure, int delay, int* detected) {
  auto chain = noisy_chain(2);
  BodySchemeConfig c = testing::scheme_config(chain);
  c.patience_from_first_failure = from_first_failure;
  BodyScheme scheme(c);
  Rng rng(12);
  learn_then_block_the_end_joint(scheme, chain, rng);
  *detected = -1;
  for (int t = 0; t < 60; ++t) {
    // Seen for the first change_samples samples, then unseen for `delay`:
    // the failing run starts at the block, the structure turns invalid at its
    // change_samples-th scored sample.
    const Vector q = rng.uniform_vector(2, -1.2, 1.2);
    auto obs = chain.observe(q, rng);
    const int k = c.local.change_samples;
    if (t >= k - 1 && t < k - 1 + delay) obs[2].reset();
    const ObserveReport r = scheme.observe(q, obs);
    if (*detected < 0 && !scheme.structure_valid()) *detected = t;
    if (r.models_sampled > 0) return t;
  }
  return -1;
}

TEST(BodyScheme, PatienceCountsFromTheFirstSampleOfTheFailingRun) {
  const BodySchemeConfig c;
  int detected_first = -1, detected_late = -1;
  const int first = samples_to_sampling(true, 6, &detected_first);
  const int late = samples_to_sampling(false, 6, &detected_late);
  // Noticed late either way (the marker unseen), at the same sample.
  ASSERT_EQ(detected_first, detected_late);
  ASSERT_GE(detected_first, c.local.change_samples - 1 + 6);
  // Counted from the block: patience samples after it, not after the notice.
  EXPECT_EQ(first, c.patience - 1);
  EXPECT_EQ(late, detected_late + c.patience - 1);
}

TEST(BodyScheme, AnIsolatedOutlierBeforeAChangeDoesNotStartItsFailingRun) {
  // A flipped end tag, then a sample the end link's model predicts within
  // its thresholds (still valid: the flip did not change the body), then the
  // block: the failing run starts at the block, so the new models are
  // sampled patience samples after it, seeded from the blocked body only.
  // Counted from the flip instead, they were sampled two samples earlier and
  // seeded from two samples of the moving joint as well.
  auto chain = noisy_chain(2);
  const BodySchemeConfig c = testing::scheme_config(chain);
  BodyScheme scheme(c);
  Rng rng(12);
  babble(scheme, chain, rng, 60);
  ASSERT_EQ(links(scheme), kChain2);
  Vector q = rng.uniform_vector(2, -1.2, 1.2);
  auto flipped = chain.observe(q, rng);
  flipped[2]->rotation = Eigen::AngleAxisd(2.6, Eigen::Vector3d::UnitX()).toRotationMatrix() * flipped[2]->rotation;
  ObserveReport r = scheme.observe(q, flipped);
  ASSERT_GE(r.outliers, 1);
  ASSERT_TRUE(r.tree_found);
  q = rng.uniform_vector(2, -1.2, 1.2);
  r = scheme.observe(q, chain.observe(q, rng));
  ASSERT_TRUE(r.tree_found);
  chain.block(1, 0.4);
  int sampled_at = -1, recovered = -1;
  for (int t = 0; t < 40 && recovered < 0; ++t) {
    q = rng.uniform_vector(2, -1.2, 1.2);
    r = scheme.observe(q, chain.observe(q, rng));
    if (sampled_at < 0 && r.models_sampled > 0) sampled_at = t;
    if (sampled_at >= 0 && r.tree_found) recovered = t;
  }
  EXPECT_EQ(sampled_at, c.patience - 1);
  EXPECT_LE(recovered, c.patience + 10);
  EXPECT_EQ(links(scheme), kChain2RigidEnd);
}

TEST(BodyScheme, AnEngineeredStructurePredictsBeforeItIsValid) {
  const auto chain = noisy_chain(2);
  BodySchemeConfig c = testing::scheme_config(chain);
  c.start_empty = true;
  BodyScheme scheme(c);
  EXPECT_EQ(scheme.n_models(), 0);
  const int a = scheme.add_model(0, 1, {0}), b = scheme.add_model(2, 1, {1});  // stored from part 1 to 2 either way
  EXPECT_THROW(scheme.set_structure({a}), std::invalid_argument);       // does not span
  EXPECT_THROW(scheme.set_structure({a, a}), std::invalid_argument);    // not a tree
  EXPECT_THROW(scheme.set_structure({a, 99}), std::invalid_argument);   // no such model
  scheme.set_structure({a, b});
  EXPECT_FALSE(scheme.structure_valid());
  Rng rng(13);
  babble(scheme, chain, rng, 3);  // three samples: no model is valid yet (min_test 5)
  EXPECT_FALSE(scheme.model(a).valid());
  const Vector q = Vector::Constant(2, 0.1);
  const auto exact = chain.poses(q);
  const double error = (scheme.predict(q)[2].position - relative_transform(exact[0], exact[2]).position).norm();
  EXPECT_LT(error, 0.2);  // a rough prediction from 3 samples, through the given tree
  EXPECT_EQ(scheme.n_remembered(), 1);
}

TEST(BodyScheme, ChecksItsArguments) {
  BodySchemeConfig c;
  c.n_parts = 3;
  c.n_actions = 2;
  c.root = 3;
  EXPECT_THROW(BodyScheme{c}, std::invalid_argument);
  c.root = 0;
  c.max_complexity = 3;
  EXPECT_THROW(BodyScheme{c}, std::invalid_argument);
  c.max_complexity = 1;
  BodyScheme scheme(c);
  EXPECT_THROW(scheme.predict(Vector::Zero(2)), std::logic_error);
  std::vector<std::optional<Pose>> obs(3, Pose{});
  EXPECT_THROW(scheme.observe(Vector::Zero(3), obs), std::invalid_argument);
  obs.pop_back();
  EXPECT_THROW(scheme.observe(Vector::Zero(2), obs), std::invalid_argument);
  obs.push_back(Pose{});
  obs[1]->position(0) = std::nan("");
  try {
    scheme.observe(Vector::Zero(2), obs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observed[1]"), std::string::npos);
  }
  EXPECT_THROW(scheme.add_model(0, 3, {}), std::invalid_argument);
  EXPECT_THROW(scheme.model(12345), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::bodyscheme
