// Archives of LocalModel and BodyScheme: a loaded model is the saved one —
// it saves to the same bytes, predicts the same poses and, fed the same
// samples, scores, freezes, samples new models and finds structures bit for
// bit as the original does (through a blocked joint, its detection and the
// sampling that repairs it, and from a rival recall). Corruption of either archive is covered with
// every other archived class (tests/cpp/core/test_archive_corruption.cpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/file_bytes.h"
#include "../support/scratch_path.h"
#include "myoctl/bodyscheme/body_scheme.h"
#include "myoctl/bodyscheme/local_model.h"
#include "myoctl/core/archive.h"
#include "planar_chain.h"

namespace myoctl::bodyscheme {
namespace {

struct Sample {
  Vector q;
  std::vector<std::optional<Pose>> observed;
};

std::vector<Sample> babble(const testing::PlanarChain& chain, Rng& rng, int n) {
  std::vector<Sample> out;
  for (int t = 0; t < n; ++t) {
    const Vector q = rng.uniform_vector(chain.n_joints(), -1.2, 1.2);
    out.push_back({q, chain.observe(q, rng)});
  }
  return out;
}

testing::PlanarChain noisy_chain() {
  testing::PlanarChain chain;
  chain.lengths = {0.2, 0.2};
  chain.position_noise = 0.002;
  chain.rotation_noise = 0.01;
  chain.missing = 0.1;
  chain.flipped = 0.02;
  return chain;
}

std::string saved_bytes(const BodyScheme& scheme, const std::string& name) {
  const test::ScratchFile file(name);
  scheme.save(file.path());
  return test::read_file(file.path());
}

std::string saved_bytes(const LocalModel& model, const std::string& name) {
  const test::ScratchFile file(name);
  model.save(file.path());
  return test::read_file(file.path());
}

void expect_same_reports(const ObserveReport& a, const ObserveReport& b, int t) {
  EXPECT_EQ(a.models_updated, b.models_updated) << "sample " << t;
  EXPECT_EQ(a.outliers, b.outliers) << "sample " << t;
  EXPECT_EQ(a.tree_found, b.tree_found) << "sample " << t;
  EXPECT_EQ(a.layer, b.layer) << "sample " << t;
  EXPECT_EQ(a.models_sampled, b.models_sampled) << "sample " << t;
  EXPECT_EQ(a.models_dropped, b.models_dropped) << "sample " << t;
  EXPECT_EQ(a.models_recalled, b.models_recalled) << "sample " << t;
}

TEST(BodySchemeArchive, ALoadedSchemeContinuesBitForBitThroughABlockAndItsRepair) {
  auto chain = noisy_chain();
  Rng rng(21);
  BodyScheme original(testing::scheme_config(chain));
  // Long enough for the models to be established: a young model of the
  // blocked link would drop its contradicted samples (drop_contradicted)
  // and adapt without the sampling this test is meant to cover.
  for (const Sample& s : babble(chain, rng, 120)) original.observe(s.q, s.observed);
  ASSERT_TRUE(original.structure_valid());
  // Saved in the middle of a change: the structure has turned invalid, the
  // models of the blocked link are failing and frozen, and the recent
  // samples that new models will be seeded from are half collected.
  chain.block(1, 0.4);
  for (const Sample& s : babble(chain, rng, 8)) original.observe(s.q, s.observed);
  ASSERT_FALSE(original.structure_valid());
  ASSERT_GT(original.samples_without_tree(), 0);

  const test::ScratchFile file("body_scheme.bin");
  original.save(file.path());
  const std::unique_ptr<BodyScheme> loaded = BodyScheme::load(file.path());
  EXPECT_EQ(saved_bytes(*loaded, "body_scheme_again.bin"), test::read_file(file.path()));
  EXPECT_EQ(loaded->model_ids(), original.model_ids());
  EXPECT_EQ(loaded->samples_without_tree(), original.samples_without_tree());
  EXPECT_EQ(loaded->n_remembered(), original.n_remembered());

  int sampled = 0, found_after_sampling = 0;
  const auto follow = [&](const std::vector<Sample>& samples, int offset) {
    for (std::size_t t = 0; t < samples.size(); ++t) {
      const ObserveReport a = original.observe(samples[t].q, samples[t].observed);
      const ObserveReport b = loaded->observe(samples[t].q, samples[t].observed);
      expect_same_reports(a, b, offset + static_cast<int>(t));
      sampled += a.models_sampled;
      found_after_sampling += sampled > 0 && a.tree_found;
    }
  };
  follow(babble(chain, rng, 30), 0);
  chain.release(1);
  follow(babble(chain, rng, 20), 30);
  // The run went through sampling and a found structure, so the comparison
  // covered the seeded models and the memory, not only scoring.
  EXPECT_GT(sampled, 0);
  EXPECT_GT(found_after_sampling, 0);
  EXPECT_EQ(loaded->model_ids(), original.model_ids());
  const Vector q = Vector::Constant(2, 0.3);
  const auto pa = original.predict(q), pb = loaded->predict(q);
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(pa[k].position, pb[k].position);
    EXPECT_EQ(pa[k].rotation, pb[k].rotation);
  }
  EXPECT_EQ(saved_bytes(*loaded, "b.bin"), saved_bytes(original, "a.bin"));
}

TEST(BodySchemeArchive, ALoadedSchemeContinuesBitForBitFromARivalRecall) {
  auto chain = noisy_chain();
  Rng rng(21);
  BodyScheme original(testing::scheme_config(chain));
  for (const Sample& s : babble(chain, rng, 60)) original.observe(s.q, s.observed);
  chain.block(1, 0.4);
  for (const Sample& s : babble(chain, rng, 60)) original.observe(s.q, s.observed);
  // Saved in the sample the repair is noticed in: the blocked state's model
  // superseded, the moving joint's recalled on that one sample.
  chain.release(1);
  int recalled = 0;
  for (int t = 0; t < 30 && recalled == 0; ++t) {
    const Sample s = babble(chain, rng, 1)[0];
    recalled = original.observe(s.q, s.observed).models_recalled;
  }
  ASSERT_GT(recalled, 0);
  const test::ScratchFile file("body_scheme_recall.bin");
  original.save(file.path());
  const std::unique_ptr<BodyScheme> loaded = BodyScheme::load(file.path());
  EXPECT_EQ(saved_bytes(*loaded, "body_scheme_recall_again.bin"), test::read_file(file.path()));
  EXPECT_EQ(loaded->structure_valid(), original.structure_valid());
  // On through the same failure again, recalled the same way.
  const auto follow = [&](const std::vector<Sample>& samples) {
    int recalls = 0;
    for (std::size_t t = 0; t < samples.size(); ++t) {
      const ObserveReport a = original.observe(samples[t].q, samples[t].observed);
      const ObserveReport b = loaded->observe(samples[t].q, samples[t].observed);
      expect_same_reports(a, b, static_cast<int>(t));
      EXPECT_EQ(loaded->structure_valid(), original.structure_valid()) << "sample " << t;
      recalls += a.models_recalled;
    }
    return recalls;
  };
  follow(babble(chain, rng, 10));
  chain.block(1, 0.4);
  EXPECT_GT(follow(babble(chain, rng, 20)), 0);
  EXPECT_EQ(saved_bytes(*loaded, "b.bin"), saved_bytes(original, "a.bin"));
}

TEST(BodySchemeArchive, AFreshSchemeRoundTripsWithoutSamplingItsPoolAgain) {
  BodySchemeConfig c;
  c.n_parts = 3;
  c.n_actions = 2;
  const BodyScheme original(c);
  const test::ScratchFile file("fresh.bin");
  original.save(file.path());
  const auto loaded = BodyScheme::load(file.path());
  EXPECT_EQ(loaded->model_ids(), original.model_ids());
  EXPECT_FALSE(loaded->config().start_empty);
  EXPECT_FALSE(loaded->has_structure());
  EXPECT_EQ(saved_bytes(*loaded, "fresh_again.bin"), test::read_file(file.path()));
}

TEST(LocalModelArchive, ALoadedModelPredictsAndLearnsAsTheSavedOne) {
  auto chain = noisy_chain();
  chain.missing = 0.0;
  LocalModelConfig c;
  c.sigma_translation = 0.005;
  c.sigma_rotation = 0.03;
  for (const bool frozen : {false, true}) {
    Rng rng(5);
    LocalModel original(1, 2, {1}, 2, c);
    auto samples = babble(chain, rng, 40);
    for (const Sample& s : samples) original.add(s.q, relative_transform(*s.observed[1], *s.observed[2]));
    ASSERT_TRUE(original.established());
    if (frozen) {
      auto blocked = chain;
      blocked.block(1, 0.4);
      for (const Sample& s : babble(blocked, rng, 6)) original.add(s.q, relative_transform(*s.observed[1], *s.observed[2]));
      ASSERT_FALSE(original.valid());
    }
    const test::ScratchFile file("local_model.bin");
    original.save(file.path());
    const auto loaded = LocalModel::load(file.path());
    EXPECT_EQ(saved_bytes(*loaded, "local_model_again.bin"), test::read_file(file.path()));
    EXPECT_EQ(loaded->valid(), original.valid());
    EXPECT_EQ(loaded->established(), original.established());
    EXPECT_EQ(loaded->n_scored(), original.n_scored());
    EXPECT_EQ(loaded->cost(), original.cost());
    for (const Sample& s : babble(chain, rng, 20)) {
      const Pose z = relative_transform(*s.observed[1], *s.observed[2]);
      EXPECT_EQ(loaded->predict(s.q).position, original.predict(s.q).position);
      const auto a = original.add(s.q, z), b = loaded->add(s.q, z);
      ASSERT_EQ(a.has_value(), b.has_value());
      EXPECT_EQ(a->error.translation, b->error.translation);
      EXPECT_EQ(a->outlier, b->outlier);
      EXPECT_EQ(loaded->valid(), original.valid());
    }
    EXPECT_EQ(saved_bytes(*loaded, "b.bin"), saved_bytes(original, "a.bin"));
  }
}

TEST(LocalModelArchive, LearnBeyondThresholdsRoundTripsAndAVersion1ArchiveLearntEverySample) {
  for (const bool learn : {false, true}) {
    LocalModelConfig c;
    c.learn_beyond_thresholds = learn;
    const test::ScratchFile file("learn_beyond.bin");
    LocalModel(0, 1, {0}, 1, c).save(file.path());
    EXPECT_EQ(LocalModel::load(file.path())->config().learn_beyond_thresholds, learn);
  }
  // A version 1 archive predates the setting: its models learnt every sample.
  const test::ScratchFile file("config_v1.bin");
  ArchiveWriter w("LocalModelConfigTest", 1);
  LocalModelConfig c;
  c.save_to(w, "c.");
  w.save(file.path());
  EXPECT_TRUE(LocalModelConfig::load_from(ArchiveReader(file.path(), "LocalModelConfigTest", 2), "c.")
                  .learn_beyond_thresholds);
}

TEST(LocalModelArchive, DropContradictedRoundTripsAndAVersion2ArchiveKeptEverySample) {
  for (const bool drop : {false, true}) {
    LocalModelConfig c;
    c.drop_contradicted = drop;
    const test::ScratchFile file("drop_contradicted.bin");
    LocalModel(0, 1, {0}, 1, c).save(file.path());
    EXPECT_EQ(LocalModel::load(file.path())->config().drop_contradicted, drop);
  }
  // A version 2 archive predates the setting: its models kept every sample.
  const test::ScratchFile file("config_v2.bin");
  ArchiveWriter w("LocalModelConfigTest", 2);
  LocalModelConfig c;
  c.drop_contradicted = true;
  c.save_to(w, "c.");
  w.save(file.path());
  EXPECT_FALSE(LocalModelConfig::load_from(ArchiveReader(file.path(), "LocalModelConfigTest", 3), "c.")
                   .drop_contradicted);
}

TEST(LocalModelArchive, AnUntrainedModelRoundTripsAndAnotherClassIsRejected) {
  const LocalModel original(0, 3, {}, 4, LocalModelConfig());
  const test::ScratchFile file("untrained.bin");
  original.save(file.path());
  const auto loaded = LocalModel::load(file.path());
  EXPECT_FALSE(loaded->trained());
  EXPECT_EQ(loaded->to(), 3);
  EXPECT_EQ(loaded->n_actions(), 4);
  EXPECT_THROW(BodyScheme::load(file.path()), FormatError);
  BodySchemeConfig c;
  c.start_empty = true;
  BodyScheme(c).save(file.path());
  EXPECT_THROW(LocalModel::load(file.path()), FormatError);
}

}  // namespace
}  // namespace myoctl::bodyscheme
