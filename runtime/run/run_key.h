// The identity of a run's result: what must be equal for a finished run folder to stand for
// a run of the current plan (used by `srl batch` to decide which runs are fresh).
#pragma once

#include <cstdint>
#include <string>

#include "lang/graph_spec.h"
#include "runtime/report/manifest.h"

namespace srl::runtime {

/// Bumped whenever a change to the algorithms changes the numbers a run produces for the same
/// configuration and seed (the learner, encoders, worlds, sensors or their random streams),
/// so that results computed before the change are no longer taken as current.
inline constexpr const char* kAlgorithmVersion = "5";

/// The hash of the run's canonical configuration and seed (manifest.json's config_hash; the
/// checkpoint of a run is valid only for the same hash).
uint64_t RunConfigHash(const lang::RunSpec& run);

/// 16 hex digits of the hash of (configuration hash, seed, algorithm version, srl version).
std::string RunKey(const std::string& config_hash_hex, uint64_t seed,
                   const std::string& algorithm_version, const std::string& srl_version);
/// The key the current binary gives `run`.
std::string RunKey(const lang::RunSpec& run);
/// The key recorded by a run's manifest (empty algorithm version for manifests that predate it).
std::string RunKey(const Manifest& manifest);

}  // namespace srl::runtime
