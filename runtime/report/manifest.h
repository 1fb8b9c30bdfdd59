// A run's manifest.json: what ran (resolved configuration and its hash, seed), with what
// (srl version, git revision, compiler, libraries, host), how long, and how it ended.
#pragma once

#include <map>
#include <optional>
#include <string>

namespace srl::runtime {

enum class RunStatus { kRunning, kCompleted, kFailed };
std::string ToString(RunStatus status);

struct RunFailure {
  std::string stage;    // e.g. "learn.dual", "world.pendulum"
  std::string message;
  int iteration = -1;   // -1 when not inside an iteration
};

struct Manifest {
  std::string run_name;        // stable name, e.g. "fig4/vae5/seed-2"
  std::string experiment;
  std::string experiment_file;
  std::string variant;
  int seed_index = 0;
  uint64_t seed = 0;
  std::string config_hash;     // hex of the canonical configuration's hash
  std::string canonical_config;
  int iterations_planned = 0;
  int iterations_completed = 0;
  RunStatus status = RunStatus::kRunning;
  std::optional<RunFailure> failure;
  std::string algorithm_version;  // runtime/run/run_key.h; empty in older manifests
  std::string srl_version, git_revision, compiler, cxx_flags, build_type;
  std::map<std::string, std::string> libraries;  // name -> version
  std::string host;
  std::string started_at;  // ISO 8601, UTC
  std::string finished_at;
  double wall_seconds = 0.0;
  std::optional<double> final_reward;
  /// Set when `srl batch` copied this run from an identical one (same configuration and
  /// seed) of another experiment or variant instead of computing it again: that run's name.
  std::string copied_from;
  /// Completed runs: file name -> FNV-1a 64 (16 hex digits) of the bytes the run wrote, for
  /// the files that tables and figures read (runtime/run/run_outputs.h), so that a damaged
  /// one is detected. Empty in older manifests.
  std::map<std::string, std::string> checksums;
};

/// Pretty-printed JSON, keys in a fixed order; the last key, "manifest_checksum", is the
/// checksum of the text before it was added (the same JSON without that key).
std::string ManifestJson(const Manifest& manifest);
/// Reads ManifestJson output; nullopt with *error set when malformed or when its contents do
/// not match its manifest_checksum (a manifest without one, as written before it existed, is
/// taken as it parses).
std::optional<Manifest> ParseManifestJson(const std::string& text, std::string* error);

/// Build facts of this binary (version, revision, compiler, flags) filled into `manifest`.
void FillBuildInfo(Manifest& manifest);
/// Current UTC time as ISO 8601 ("2026-12-14T18:02:03Z") and the host name.
std::string UtcNowIso8601();
std::string HostName();

}  // namespace srl::runtime
