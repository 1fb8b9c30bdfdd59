#include "runtime/core/random.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace srl::runtime {

uint64_t DeriveSeed(uint64_t parent, std::string_view name) {
  return SplitMix64(SplitMix64(parent) ^ Fnv1a64(name));
}

uint64_t DeriveSeed(uint64_t parent, uint64_t index) {
  // Mix twice so that (parent, index) and (parent + 1, index - 1) stay unrelated.
  return SplitMix64(SplitMix64(parent) + SplitMix64(index ^ 0x5851f42d4c957f2dULL));
}

Rng MakeStream(uint64_t parent, std::string_view name) { return Rng(DeriveSeed(parent, name)); }

double Uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double UniformReal(Rng& rng, double lo, double hi) { return lo + (hi - lo) * Uniform01(rng); }

int64_t UniformInt(Rng& rng, int64_t lo, int64_t hi) {
  if (hi < lo) throw std::invalid_argument("UniformInt: empty range");
  const uint64_t span = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);
  if (span == UINT64_MAX) return static_cast<int64_t>(rng());
  const uint64_t range = span + 1;
  // Rejection keeps every value equally likely.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t draw;
  do {
    draw = rng();
  } while (draw >= limit);
  return lo + static_cast<int64_t>(draw % range);
}

bool Bernoulli(Rng& rng, double p) { return Uniform01(rng) < p; }

double Normal(Rng& rng, double mean, double stddev) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]: log is finite
  const double u2 = Uniform01(rng);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  return mean + stddev * radius * std::cos(2.0 * std::numbers::pi * u2);
}

Eigen::VectorXd StandardNormalVector(Rng& rng, Eigen::Index n) {
  Eigen::VectorXd out(n);
  for (Eigen::Index i = 0; i < n; ++i) out[i] = Normal(rng, 0.0, 1.0);
  return out;
}

}  // namespace srl::runtime
