#include "runtime/run/run_key.h"

#include "srl/build_info.h"

namespace srl::runtime {

uint64_t RunConfigHash(const lang::RunSpec& run) {
  return lang::Fnv1a64(run.canonical_config + "\nseed = " + std::to_string(run.seed));
}

std::string RunKey(const std::string& config_hash_hex, uint64_t seed,
                   const std::string& algorithm_version, const std::string& srl_version) {
  const std::string text = "config=" + config_hash_hex + "\nseed=" + std::to_string(seed) +
                           "\nalgorithm=" + algorithm_version + "\nsrl=" + srl_version + "\n";
  return lang::HashHex(lang::Fnv1a64(text));
}

std::string RunKey(const lang::RunSpec& run) {
  return RunKey(lang::HashHex(RunConfigHash(run)), run.seed, kAlgorithmVersion,
                build_info::kVersion);
}

std::string RunKey(const Manifest& manifest) {
  return RunKey(manifest.config_hash, manifest.seed, manifest.algorithm_version,
                manifest.srl_version);
}

}  // namespace srl::runtime
