// Exploration noise for goal babbling (the tracking paper, Algorithm 1).
//
// Gaussian noise on a random subset of the commands, held constant for
// several control steps, then redrawn: a held perturbation moves a slow
// muscle arm far enough to be seen in the next observations, where
// independent per-step noise would be filtered away by the muscles'
// activation dynamics.
#pragma once

#include <cstdint>
#include <vector>

#include "myoctl/core/rng.h"
#include "myoctl/core/types.h"

namespace myoctl::control {

struct ExplorationNoiseConfig {
  double stddev = 0.1;      // standard deviation, in command units, >= 0
  int hold_steps = 5;       // control steps each draw is held, >= 1
  double fraction = 0.5;    // fraction of the commands perturbed per draw, in (0, 1]
};

class ExplorationNoise {
 public:
  ExplorationNoise(Index n_commands, const ExplorationNoiseConfig& config, std::uint64_t seed);

  // The noise for this control step (dim n_commands); redraws every
  // hold_steps calls. At least one command is perturbed per draw. Never
  // allocates.
  const Vector& next();

  // Forget the held draw: the next call to next() draws anew.
  void reset() { age_ = config_.hold_steps; }

  const ExplorationNoiseConfig& config() const { return config_; }

 private:
  ExplorationNoiseConfig config_;
  Rng rng_;
  Vector noise_;
  std::vector<Index> order_;  // the permutation of each draw (dim n_commands)
  int age_;
};

}  // namespace myoctl::control
