#include <gtest/gtest.h>

#include <algorithm>

#include "myoctl/core/rng.h"

namespace myoctl {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs |= (x != c.normal());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, NormalMomentsAndUniformRange) {
  Rng r(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

TEST(Rng, IntegerIsUnbiasedAndPermutationIsAPermutation) {
  Rng r(7);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 50000; ++i) counts[r.integer(5)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  auto p = r.permutation(100);
  std::sort(p.begin(), p.end());
  for (Index i = 0; i < 100; ++i) EXPECT_EQ(p[static_cast<std::size_t>(i)], i);
  EXPECT_THROW(r.integer(0), std::invalid_argument);
  EXPECT_THROW(r.permutation(-1), std::invalid_argument);
}

TEST(Rng, PermutationSequenceIsUnchangedFromRelease01) {
  // Two consecutive permutations of 13 drawn by myoctl 0.1 (before
  // permutation_into existed): the tracking experiment's published numbers
  // depend on this exact sequence.
  Rng r(7);
  EXPECT_EQ(r.permutation(13), (std::vector<Index>{3, 2, 5, 10, 1, 8, 0, 4, 7, 11, 9, 6, 12}));
  EXPECT_EQ(r.permutation(13), (std::vector<Index>{12, 9, 7, 0, 4, 2, 10, 1, 8, 5, 11, 6, 3}));
  Rng big(12345678901234567ULL);
  EXPECT_EQ(big.permutation(5), (std::vector<Index>{4, 0, 2, 3, 1}));
}

TEST(Rng, PermutationIntoDrawsWhatPermutationDrawsAndOverwritesItsBuffer) {
  for (std::uint64_t seed : {0ULL, 7ULL, 99ULL, 12345678901234567ULL}) {
    for (Index n : {0, 1, 2, 5, 13, 64}) {
      Rng a(seed), b(seed);
      std::vector<Index> buffer(static_cast<std::size_t>(n), -5);  // stale content must not matter
      for (int draw = 0; draw < 4; ++draw) {
        const std::vector<Index> expected = a.permutation(n);
        b.permutation_into(buffer);
        ASSERT_EQ(buffer, expected) << "seed " << seed << " n " << n << " draw " << draw;
      }
      EXPECT_EQ(a.uniform(), b.uniform()) << "the engines drifted apart: seed " << seed << " n " << n;
    }
  }
}

}  // namespace
}  // namespace myoctl
