#include "runtime/batch/freshness.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "runtime/core/atomic_file.h"
#include "runtime/report/iteration_record.h"
#include "runtime/report/manifest.h"
#include "runtime/run/run_key.h"
#include "runtime/run/run_outputs.h"
#include "srl/build_info.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;

std::string Incomplete(int done, int planned) {
  return "incomplete (" + std::to_string(done) + " of " + std::to_string(planned) + " iterations)";
}

// Why a manifest's key differs from the run's: the first of configuration, seed, algorithm
// version, srl version that differs.
std::string KeyMismatch(const Manifest& manifest, const lang::RunSpec& run) {
  if (manifest.config_hash != lang::HashHex(RunConfigHash(run)) || manifest.seed != run.seed) {
    return "config changed";
  }
  if (manifest.algorithm_version != kAlgorithmVersion) {
    const std::string before =
        manifest.algorithm_version.empty() ? "none" : manifest.algorithm_version;
    return "algorithm version changed (" + before + " -> " + kAlgorithmVersion + ")";
  }
  return "srl version changed (" + manifest.srl_version + " -> " + build_info::kVersion + ")";
}

std::string FailureText(const Manifest& manifest) {
  if (!manifest.failure) return "failed";
  std::string text = "failed in " + manifest.failure->stage;
  if (manifest.failure->iteration >= 0)
    text += " at iteration " + std::to_string(manifest.failure->iteration);
  return text + ": " + manifest.failure->message;
}

// Reads a file that may be missing or vanish meanwhile; false when it cannot be read.
bool TryRead(const fs::path& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *text = buffer.str();
  return !in.bad();
}

// A folder whose files are damaged: stale, started afresh, and said so.
JobState Damaged(std::string reason, int iterations_done = 0) {
  JobState state{Freshness::kStale, std::move(reason), iterations_done};
  state.damaged = true;
  return state;
}

// Checks curve.csv and the recorded checksums of a run whose manifest says complete; sets
// the state's reason if not.
void CheckRecords(const fs::path& folder, const Manifest& manifest, JobState& state) {
  const int planned = manifest.iterations_planned;
  std::string text, error;
  if (!TryRead(folder / "curve.csv", &text)) {
    state = Damaged("missing curve.csv");
    return;
  }
  const auto records = ParseCurveCsv(text, &error);
  if (!records) {
    state = Damaged("corrupt curve.csv: " + error);
    return;
  }
  state.iterations_done = static_cast<int>(records->size()) - 1;
  if (static_cast<int>(records->size()) != planned + 1) {
    state = Damaged("corrupt curve.csv: " + std::to_string(records->size()) + " rows, expected " +
                        std::to_string(planned + 1),
                    state.iterations_done);
    return;
  }
  // A record that parses may still be cut short or altered: the manifest of a run that
  // completed knows its bytes (older manifests record none, and their files are taken as
  // they parse).
  const std::string mismatch = VerifyRunFiles(folder.string(), manifest.checksums);
  if (!mismatch.empty()) state = Damaged(mismatch, state.iterations_done);
}

// Rows of a readable curve.csv, else a count that rules out resuming. An iteration writes
// curve.csv before its checkpoint, so a curve short of the last iteration means the
// checkpoint is too: resuming then continues with iterations left to run.
int CurveRows(const std::string& folder) {
  std::string text, error;
  if (!TryRead(fs::path(folder) / "curve.csv", &text)) return 0;
  const auto records = ParseCurveCsv(text, &error);
  return records ? static_cast<int>(records->size()) : std::numeric_limits<int>::max();
}

// The first output whose checksum differs from the one its key file records after the key
// (lines `<file name> <checksum>`), or "".
std::string ChangedOutput(const Job& job, const std::string& checksums) {
  std::istringstream lines(checksums);
  std::string name, checksum;
  while (lines >> name >> checksum) {
    std::string text;
    for (const std::string& output : job.outputs) {
      if (fs::path(output).filename() != name) continue;
      if (!TryRead(output, &text) || lang::HashHex(lang::Fnv1a64(text)) != checksum) return name;
    }
  }
  return "";
}

}  // namespace

const char* FreshnessName(Freshness freshness) {
  switch (freshness) {
    case Freshness::kFresh:
      return "fresh";
    case Freshness::kFailed:
      return "failed";
    case Freshness::kStale:
      return "stale";
    case Freshness::kMissing:
      return "missing";
  }
  return "?";
}

JobState RunJobState(const lang::RunSpec& run, const std::string& folder) {
  std::string text, error;
  if (!TryRead(fs::path(folder) / "manifest.json", &text)) return {Freshness::kMissing, "", 0};
  const std::optional<Manifest> manifest = ParseManifestJson(text, &error);
  if (!manifest) return Damaged("corrupt manifest.json: " + error);
  if (RunKey(*manifest) != RunKey(run)) return {Freshness::kStale, KeyMismatch(*manifest, run), 0};
  const int planned = manifest->iterations_planned;
  JobState state{Freshness::kFresh, "", manifest->iterations_completed};
  switch (manifest->status) {
    case RunStatus::kFailed:
      return {Freshness::kFailed, FailureText(*manifest), manifest->iterations_completed};
    case RunStatus::kRunning:
      return {Freshness::kStale, Incomplete(manifest->iterations_completed, planned),
              manifest->iterations_completed,
              manifest->iterations_completed < planned && CurveRows(folder) < planned + 1};
    case RunStatus::kCompleted:
      break;
  }
  if (manifest->iterations_completed != planned || planned != run.iterations) {
    return {Freshness::kStale, Incomplete(manifest->iterations_completed, run.iterations),
            manifest->iterations_completed};
  }
  CheckRecords(folder, *manifest, state);
  return state;
}

std::string RunResultStatus(const JobState& state) {
  switch (state.freshness) {
    case Freshness::kFresh:
      return "completed";
    case Freshness::kFailed:
      return "failed";
    default:
      return "unavailable";
  }
}

std::string AggregateKey(const BatchPlan& plan, const Job& job,
                         const std::vector<JobState>& run_states) {
  std::ostringstream text;
  text << "renderer=" << kRendererVersion << "\njob=" << JobKindName(job.kind) << " " << job.name
       << "\n";
  for (const auto& [key, value] : job.block.fields)
    text << key << "=" << value.CanonicalText() << "\n";
  if (job.kind == JobKind::kClaims && job.experiment >= 0) {
    for (const lang::ComponentSpec& claim : plan.experiments[job.experiment]->claims) {
      for (const auto& [key, value] : claim.fields)
        text << "claim " << claim.name << "." << key << "=" << value.CanonicalText() << "\n";
    }
  }
  for (int input : job.inputs) {
    const Job& in = plan.jobs[input];
    if (in.kind == JobKind::kRun) {
      text << "run " << in.name << " " << RunKey(*in.run) << " "
           << RunResultStatus(run_states[input]) << "\n";
      if (job.kind == JobKind::kTable && IsGoalTable(job.block)) {
        // The record is optional (older runs lack it): its appearance or change redraws.
        std::string record;
        text << "final_policy "
             << (TryRead(FinalPolicyFile(in), &record) ? lang::HashHex(lang::Fnv1a64(record))
                                                       : std::string("none"))
             << "\n";
      }
    } else {
      text << "input " << in.name << " " << AggregateKey(plan, in, run_states) << "\n";
    }
  }
  if (job.kind == JobKind::kIndex) {
    // The index links the hand-written findings when there are some.
    if (fs::exists(FindingsFile(plan))) text << "findings=linked";
  }
  return lang::HashHex(lang::Fnv1a64(text.str()));
}

std::string FindingsFile(const BatchPlan& plan) {
  return (fs::path(plan.out) / "findings.md").string();
}

JobState AggregateJobState(const BatchPlan& plan, const Job& job, const std::string& key) {
  std::string stored;
  const bool has_key = TryRead(KeyFile(plan, job), &stored);
  bool all_outputs = true, any_output = false;
  for (const std::string& output : job.outputs) {
    const bool exists = fs::exists(output);
    all_outputs = all_outputs && exists;
    any_output = any_output || exists;
  }
  if (!has_key && !any_output) return {Freshness::kMissing, "", 0};
  if (!has_key) return {Freshness::kStale, "no key file", 0};
  const size_t line_end = stored.find('\n');
  if (line_end == std::string::npos || stored.substr(0, line_end) != key)
    return {Freshness::kStale, "inputs changed", 0};
  if (!all_outputs) return {Freshness::kStale, "output missing", 0};
  const std::string changed = ChangedOutput(job, stored.substr(line_end + 1));
  if (!changed.empty()) return {Freshness::kStale, changed + " changed since it was written", 0};
  return {Freshness::kFresh, "", 0};
}

std::string KeyFileText(const Job& job, const std::string& key,
                        const std::vector<std::string>& contents) {
  std::string text = key + "\n";
  for (size_t i = 0; i < contents.size() && i < job.outputs.size(); ++i) {
    text += fs::path(job.outputs[i]).filename().string() + " " +
            lang::HashHex(lang::Fnv1a64(contents[i])) + "\n";
  }
  return text;
}

}  // namespace srl::runtime::batch
