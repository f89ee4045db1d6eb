#include "myoctl/core/rng.h"

#include <cmath>
#include <utility>

#include "myoctl/core/errors.h"

namespace myoctl {

double Rng::uniform() {
  // 53 random bits -> [0, 1), identical on every platform.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = r * std::sin(angle);
  has_spare_ = true;
  return r * std::cos(angle);
}

std::uint64_t Rng::integer(std::uint64_t n) {
  if (n == 0) throw_argument_error("n", "must be >= 1, got 0");
  // Rejection sampling removes the modulo bias.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t v = engine_();
  while (v >= limit) v = engine_();
  return v % n;
}

Vector Rng::normal_vector(Index n) {
  Vector v(n);
  for (Index i = 0; i < n; ++i) v[i] = normal();
  return v;
}

Vector Rng::uniform_vector(Index n, double lo, double hi) {
  Vector v(n);
  for (Index i = 0; i < n; ++i) v[i] = uniform(lo, hi);
  return v;
}

std::vector<Index> Rng::permutation(Index n) {
  check_at_least("n", n, 0);
  std::vector<Index> p(static_cast<std::size_t>(n));
  permutation_into(p);
  return p;
}

void Rng::permutation_into(std::vector<Index>& out) {
  const auto n = static_cast<Index>(out.size());
  for (Index i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = i;
  for (Index i = n - 1; i > 0; --i) {
    const auto j = static_cast<Index>(integer(static_cast<std::uint64_t>(i + 1)));
    std::swap(out[static_cast<std::size_t>(i)], out[static_cast<std::size_t>(j)]);
  }
}

}  // namespace myoctl
