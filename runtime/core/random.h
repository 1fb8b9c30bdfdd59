// Seeded random streams and the distributions srl draws from.
// Our own distributions: std::normal_distribution differs between standard libraries.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string_view>

#include "lang/hash.h"

namespace srl::runtime {

/// The engine's output sequence is fixed by the C++ standard.
using Rng = std::mt19937_64;

/// The hashes of lang/hash.h, the same functions the language keys runs and seeds with.
using lang::Fnv1a64;
using lang::SplitMix64;

/// Seed of the child stream `name` of a stream seeded with `parent`.
uint64_t DeriveSeed(uint64_t parent, std::string_view name);
/// Seed of the child stream number `index` (e.g. one per roll-out).
uint64_t DeriveSeed(uint64_t parent, uint64_t index);
/// Engine seeded from (parent, name): adding a stream never perturbs the others.
Rng MakeStream(uint64_t parent, std::string_view name);

/// Uniform on [0, 1) with 53 random bits.
double Uniform01(Rng& rng);
double UniformReal(Rng& rng, double lo, double hi);
/// Uniform integer in [lo, hi], unbiased.
int64_t UniformInt(Rng& rng, int64_t lo, int64_t hi);
/// true with probability p.
bool Bernoulli(Rng& rng, double p);
/// Gaussian by Box-Muller; draws exactly two uniforms per call (no cached second value).
double Normal(Rng& rng, double mean, double stddev);
/// n independent standard normals, drawn in index order.
Eigen::VectorXd StandardNormalVector(Rng& rng, Eigen::Index n);

}  // namespace srl::runtime
