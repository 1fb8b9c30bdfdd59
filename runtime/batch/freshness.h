// Whether a job's outputs stand for the current plan, judged from the files' contents only
// (never from times): a run folder through its manifest and curve, a table or figure through
// the key of its inputs stored beside it.
#pragma once

#include <string>
#include <vector>

#include "lang/graph_spec.h"
#include "runtime/batch/plan.h"

namespace srl::runtime::batch {

enum class Freshness {
  kFresh,    // done: completed, same key, complete and readable
  kFailed,   // done and failed: same key, the manifest records the failure
  kStale,    // there is something, but it does not stand for the current plan (see reason)
  kMissing,  // nothing there
};
/// "fresh", "failed", "stale", "missing".
const char* FreshnessName(Freshness freshness);

struct JobState {
  Freshness freshness = Freshness::kMissing;
  /// Why a job is stale or failed, e.g. "config changed", "incomplete (1 of 2 iterations)",
  /// "corrupt curve.csv: ...", "failed in learn.dual at iteration 2: ...".
  std::string reason;
  int iterations_done = 0;  // runs: iterations completed according to curve.csv
  /// Runs: the folder holds an interrupted run of the same key with iterations left (by its
  /// manifest and its curve), which its checkpoint continues; any other stale or failed run
  /// starts afresh.
  bool resumable = false;
  /// Runs: stale because a file of the folder is damaged (a manifest or curve that does not
  /// parse, a record whose checksum differs from the manifest's), not because it is old.
  bool damaged = false;
};

/// The state of `run`'s folder: FRESH iff manifest.json parses, its status is completed, its
/// RunKey equals the run's, iterations_completed equals the planned count, curve.csv
/// parses with planned + 1 rows and every record the manifest has a checksum of
/// (runtime/run/run_outputs.h) has that checksum; FAILED when the key matches and the status
/// is failed.
JobState RunJobState(const lang::RunSpec& run, const std::string& folder);

/// The input status of a run as an aggregate sees it: "completed", "failed" or "unavailable".
std::string RunResultStatus(const JobState& state);

/// Bumped when tables, figures or the index are drawn differently for the same inputs.
inline constexpr const char* kRendererVersion = "4";

/// The key of a table, figure, claims or index job: a hash of its block (every field; for an
/// experiment's claims job every field of its claims), the key and status of each input run
/// (`run_states` indexed like plan.jobs), and kRendererVersion. The keys of the claims of
/// all and of the index cover the keys of their inputs.
std::string AggregateKey(const BatchPlan& plan, const Job& job,
                         const std::vector<JobState>& run_states);

/// `<out>/findings.md`: what a person concluded from the results, quoted by README.md.
std::string FindingsFile(const BatchPlan& plan);

/// The state of a table, figure, claims or index job: FRESH iff its key file holds `key` on
/// its first line, every output exists and every output whose checksum the key file records
/// (KeyFileText) still has it; MISSING when nothing was written; STALE otherwise, e.g.
/// "claims.md changed since it was written" for an output edited by hand.
JobState AggregateJobState(const BatchPlan& plan, const Job& job, const std::string& key);

/// A key file that also records the checksum (FNV-1a 64) of the outputs with these contents
/// (in the order of job.outputs), so that AggregateJobState finds them edited.
std::string KeyFileText(const Job& job, const std::string& key,
                        const std::vector<std::string>& contents);

}  // namespace srl::runtime::batch
