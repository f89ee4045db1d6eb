// Seeded random number generation.
//
// Every random choice in myoctl takes a seed; the same seed gives the same
// sequence on every platform (std::mt19937_64 is fully specified, and the
// distributions below are implemented here rather than taken from <random>,
// whose distributions differ between standard libraries).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "myoctl/core/types.h"

namespace myoctl {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}

  // Uniform in [0, 1).
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Standard normal (Box–Muller, both values used).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  // Uniform integer in [0, n); n >= 1.
  std::uint64_t integer(std::uint64_t n);
  // Vector of independent standard normals.
  Vector normal_vector(Index n);
  // Vector of independent uniforms in [lo, hi).
  Vector uniform_vector(Index n, double lo, double hi);
  // A uniformly random permutation of 0..n-1 (Fisher–Yates).
  std::vector<Index> permutation(Index n);
  // The same permutation of 0..out.size()-1, written into `out` (any
  // previous content is overwritten): the same draws in the same order as
  // permutation(out.size()), and no allocation.
  void permutation_into(std::vector<Index>& out);

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace myoctl
