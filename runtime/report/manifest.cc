#include "runtime/report/manifest.h"

#include <unistd.h>

#include <ctime>
#include <nlohmann/json.hpp>

#include "lang/graph_spec.h"
#include "lang/hash.h"
#include "srl/build_info.h"

namespace srl::runtime {

using Json = nlohmann::ordered_json;

namespace {

// The checksum that guards a manifest's own bytes: of its JSON without "manifest_checksum".
// Checksums of the other files cover them, this one covers the record that holds those.
std::string ContentChecksum(const Json& manifest) {
  Json content = manifest;
  content.erase("manifest_checksum");
  return lang::HashHex(lang::Fnv1a64(content.dump(2)));
}

}  // namespace

std::string ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string ManifestJson(const Manifest& m) {
  Json j;
  j["run"] = m.run_name;
  j["experiment"] = m.experiment;
  j["experiment_file"] = m.experiment_file;
  j["variant"] = m.variant;
  j["seed_index"] = m.seed_index;
  j["seed"] = m.seed;
  j["config_hash"] = m.config_hash;
  j["status"] = ToString(m.status);
  j["iterations_planned"] = m.iterations_planned;
  j["iterations_completed"] = m.iterations_completed;
  if (m.final_reward) j["final_reward"] = *m.final_reward;
  if (m.failure) {
    j["failure"] = {{"stage", m.failure->stage},
                    {"message", m.failure->message},
                    {"iteration", m.failure->iteration}};
  }
  j["algorithm_version"] = m.algorithm_version;
  j["srl_version"] = m.srl_version;
  j["git_revision"] = m.git_revision;
  j["compiler"] = m.compiler;
  j["cxx_flags"] = m.cxx_flags;
  j["build_type"] = m.build_type;
  j["libraries"] = m.libraries;
  j["host"] = m.host;
  j["started_at"] = m.started_at;
  j["finished_at"] = m.finished_at;
  j["wall_seconds"] = m.wall_seconds;
  if (!m.copied_from.empty()) j["copied_from"] = m.copied_from;
  if (!m.checksums.empty()) j["checksums"] = m.checksums;
  j["config"] = m.canonical_config;
  j["manifest_checksum"] = ContentChecksum(j);
  return j.dump(2) + "\n";
}

std::optional<Manifest> ParseManifestJson(const std::string& text, std::string* error) {
  try {
    const Json j = Json::parse(text);
    if (j.contains("manifest_checksum")) {
      const std::string recorded = j.at("manifest_checksum").get<std::string>();
      const std::string found = ContentChecksum(j);
      if (recorded != found) {
        throw std::runtime_error("checksum mismatch (manifest_checksum records " + recorded +
                                 ", its contents give " + found + ")");
      }
    }
    Manifest m;
    m.run_name = j.at("run").get<std::string>();
    m.experiment = j.at("experiment").get<std::string>();
    m.experiment_file = j.at("experiment_file").get<std::string>();
    m.variant = j.at("variant").get<std::string>();
    m.seed_index = j.at("seed_index").get<int>();
    m.seed = j.at("seed").get<uint64_t>();
    m.config_hash = j.at("config_hash").get<std::string>();
    const std::string status = j.at("status").get<std::string>();
    if (status == "running") m.status = RunStatus::kRunning;
    else if (status == "completed") m.status = RunStatus::kCompleted;
    else if (status == "failed") m.status = RunStatus::kFailed;
    else throw std::runtime_error("unknown status '" + status + "'");
    m.iterations_planned = j.at("iterations_planned").get<int>();
    m.iterations_completed = j.at("iterations_completed").get<int>();
    if (j.contains("final_reward")) m.final_reward = j.at("final_reward").get<double>();
    if (j.contains("failure")) {
      const Json& f = j.at("failure");
      m.failure = RunFailure{f.at("stage").get<std::string>(), f.at("message").get<std::string>(),
                             f.at("iteration").get<int>()};
    }
    m.algorithm_version = j.value("algorithm_version", std::string());
    m.srl_version = j.at("srl_version").get<std::string>();
    m.git_revision = j.at("git_revision").get<std::string>();
    m.compiler = j.at("compiler").get<std::string>();
    m.cxx_flags = j.at("cxx_flags").get<std::string>();
    m.build_type = j.at("build_type").get<std::string>();
    m.libraries = j.at("libraries").get<std::map<std::string, std::string>>();
    m.host = j.at("host").get<std::string>();
    m.started_at = j.at("started_at").get<std::string>();
    m.finished_at = j.at("finished_at").get<std::string>();
    m.wall_seconds = j.at("wall_seconds").get<double>();
    m.copied_from = j.value("copied_from", std::string());
    if (j.contains("checksums"))
      m.checksums = j.at("checksums").get<std::map<std::string, std::string>>();
    m.canonical_config = j.at("config").get<std::string>();
    return m;
  } catch (const std::exception& e) {
    *error = e.what();
    return std::nullopt;
  }
}

void FillBuildInfo(Manifest& m) {
  m.srl_version = build_info::kVersion;
  m.git_revision = build_info::kGitRevision;
  m.compiler = build_info::kCompiler;
  m.cxx_flags = build_info::kCxxFlags;
  m.build_type = build_info::kBuildType;
}

std::string UtcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

std::string HostName() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

}  // namespace srl::runtime
