#include "myoctl/control/exploration_noise.h"

#include <cmath>

#include "myoctl/core/errors.h"

namespace myoctl::control {

ExplorationNoise::ExplorationNoise(Index n_commands, const ExplorationNoiseConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed), age_(config.hold_steps) {
  check_at_least("n_commands", n_commands, 1);
  noise_ = Vector::Zero(n_commands);
  order_.resize(static_cast<std::size_t>(n_commands));
  check_non_negative("stddev", config.stddev);
  check_at_least("hold_steps", config.hold_steps, 1);
  if (!(config.fraction > 0.0 && config.fraction <= 1.0)) {
    throw_argument_error("fraction", "must be in (0, 1], got " + std::to_string(config.fraction));
  }
}

const Vector& ExplorationNoise::next() {
  if (age_ >= config_.hold_steps) {
    age_ = 0;
    const Index n = noise_.size();
    const Index k = std::max<Index>(1, static_cast<Index>(std::lround(config_.fraction * static_cast<double>(n))));
    noise_.setZero();
    // The first k entries of a random permutation are perturbed.
    rng_.permutation_into(order_);
    for (Index i = 0; i < k; ++i) noise_[order_[static_cast<std::size_t>(i)]] = rng_.normal(0.0, config_.stddev);
  }
  ++age_;
  return noise_;
}

}  // namespace myoctl::control
