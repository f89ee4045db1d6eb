#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../support/count_allocations.h"
#include "myoctl/control/exploration_noise.h"
#include "myoctl/core/rng.h"

namespace myoctl::control {
namespace {

ExplorationNoiseConfig noise_config(double stddev, int hold_steps, double fraction) {
  ExplorationNoiseConfig c;
  c.stddev = stddev;
  c.hold_steps = hold_steps;
  c.fraction = fraction;
  return c;
}

TEST(ExplorationNoise, HeldForHoldStepsOnASubsetThenRedrawn) {
  const ExplorationNoiseConfig c = noise_config(0.2, 4, 0.5);
  ExplorationNoise noise(6, c, 3);
  Vector first = noise.next();
  EXPECT_EQ((first.array() != 0.0).count(), 3);
  for (int k = 1; k < 4; ++k) EXPECT_EQ(noise.next(), first) << "changed before hold_steps at " << k;
  EXPECT_NE(noise.next(), first);
}

TEST(ExplorationNoise, SameSeedSameNoiseAndStatisticsMatchStddev) {
  const ExplorationNoiseConfig c = noise_config(0.3, 1, 1.0);
  ExplorationNoise a(2, c, 11), b(2, c, 11);
  double sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Vector x = a.next();
    ASSERT_EQ(x, b.next());
    sum2 += x.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum2 / (2 * n)), 0.3, 0.01);
}

// The noise of myoctl 0.1, which drew a fresh Rng::permutation per draw: the
// first k entries of the permutation get a normal each, in that order.
std::vector<Vector> release01_noise(Index n, const ExplorationNoiseConfig& c, std::uint64_t seed, int steps) {
  Rng rng(seed);
  const Index k = std::max<Index>(1, static_cast<Index>(std::lround(c.fraction * static_cast<double>(n))));
  std::vector<Vector> out;
  Vector held = Vector::Zero(n);
  for (int t = 0; t < steps; ++t) {
    if (t % c.hold_steps == 0) {
      held.setZero();
      const std::vector<Index> order = rng.permutation(n);
      for (Index i = 0; i < k; ++i) held[order[static_cast<std::size_t>(i)]] = rng.normal(0.0, c.stddev);
    }
    out.push_back(held);
  }
  return out;
}

TEST(ExplorationNoise, DrawsAreBitIdenticalToFreshPermutationsPerDraw) {
  for (std::uint64_t seed : {0ULL, 3ULL, 42ULL, 0x9e3779b97f4a7c15ULL}) {
    for (Index n : {1, 4, 7, 12}) {
      for (double fraction : {0.3, 0.5, 1.0}) {
        const ExplorationNoiseConfig c = noise_config(0.2, 3, fraction);
        ExplorationNoise noise(n, c, seed);
        const std::vector<Vector> expected = release01_noise(n, c, seed, 30);
        for (int t = 0; t < 30; ++t) {
          ASSERT_EQ(noise.next(), expected[static_cast<std::size_t>(t)])
              << "seed " << seed << " n " << n << " fraction " << fraction << " step " << t;
        }
      }
    }
  }
}

TEST(ExplorationNoise, MatchesTheValuesMyoctl01Drew) {
  // Printed with %.17g by myoctl 0.1 (7 commands, seed 42, hold 2, fraction 0.5).
  const ExplorationNoiseConfig c = noise_config(0.2, 2, 0.5);
  ExplorationNoise noise(7, c, 42);
  const double golden[3][7] = {
      {0, -0.14689120700838385, 0, -0.24836189648780041, 0.15084295967629391, 0.20475182354488367, 0},
      {0, 0, 0, 0.047503568787878432, 0.19539811096903692, 0.45471330142859645, -0.14288248138945969},
      {0, 0.099884657588179743, 0, -0.21256059669620281, 0.10304952920101135, 0.074725578050209143, 0}};
  for (int draw = 0; draw < 3; ++draw) {
    for (int hold = 0; hold < 2; ++hold) {
      const Vector& v = noise.next();
      for (Index i = 0; i < 7; ++i) ASSERT_EQ(v[i], golden[draw][i]) << "draw " << draw << " entry " << i;
    }
  }
}

TEST(ExplorationNoise, RedrawNeverAllocates) {
  ExplorationNoiseConfig c;
  c.hold_steps = 1;  // a redraw on every call
  ExplorationNoise noise(12, c, 5);
  noise.next();
  double sink = 0.0;
  EXPECT_EQ(test::count_allocations([&] {
              for (int t = 0; t < 200; ++t) {
                sink += noise.next()[0];
                if (t % 7 == 0) noise.reset();
              }
            }),
            0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(ExplorationNoise, BadSettingsAreRejected) {
  ExplorationNoiseConfig c;
  c.fraction = 0.0;
  EXPECT_THROW(ExplorationNoise(3, c, 0), std::invalid_argument);
  c.fraction = 0.5;
  c.hold_steps = 0;
  EXPECT_THROW(ExplorationNoise(3, c, 0), std::invalid_argument);
  c.hold_steps = 1;
  c.stddev = -1;
  EXPECT_THROW(ExplorationNoise(3, c, 0), std::invalid_argument);
  c.stddev = 0.1;
  EXPECT_THROW(ExplorationNoise(0, c, 0), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::control
