// Executing a batch plan like a build tool: stale runs as separate worker processes (at most
// N at a time), then the stale tables, figures and the index in-process.
#pragma once

#include <chrono>
#include <csignal>
#include <map>
#include <string>
#include <vector>

#include "runtime/batch/aggregate.h"
#include "runtime/batch/freshness.h"
#include "runtime/batch/plan.h"

namespace srl::runtime::batch {

struct BatchOptions {
  /// The executable started for each run as `WORKER run FILE --run NAME --out <out>/runs
  /// --quiet` (normally the srl binary itself, /proc/self/exe).
  std::string worker;
  int parallel = 1;  // worker processes at a time (-j)
  /// Run jobs that may execute (plan indices): all of them, a shard's, or --only's.
  std::vector<int> selected_runs;
  bool retry_failed = false;  // rerun runs whose manifest records a failure
  bool aggregate = true;      // false for shards: runs only, never tables or figures
  /// `KEY=VALUE` overrides the plan was loaded with, passed to every worker as --set.
  std::vector<std::string> overrides;
  /// Folders includes may read besides the experiment root, passed to every worker as
  /// --include-dir so that it loads the experiment as the plan did.
  std::vector<std::string> include_dirs;
};

/// A worker in flight, for progress displays.
struct RunningRun {
  int job = -1;
  std::chrono::steady_clock::time_point started;
};

/// Told what the batch does; all calls come from the thread that runs the batch.
class BatchObserver {
 public:
  virtual ~BatchObserver() = default;
  /// Before anything starts: the jobs that will execute (plan indices, in order), and
  /// those of them that are runs copied from an identical run rather than computed
  /// (copy -> source).
  virtual void OnPlan(const std::vector<int>& to_execute, const std::map<int, int>& copies) {}
  virtual void OnJobStart(int job) {}
  /// `ok` false when the job failed; `message` says why.
  virtual void OnJobEnd(int job, bool ok, const std::string& message) {}
  /// Something a person should know that is no failure: a damaged run folder or checkpoint
  /// that is not trusted and made again.
  virtual void OnWarning(int job, const std::string& message) {}
  /// A few times a second while workers run.
  virtual void OnTick(const std::vector<RunningRun>& running) {}
};

struct BatchSummary {
  int executed = 0;  // jobs executed by this batch
  int skipped = 0;   // jobs found done (fresh, or failed and not retried)
  /// Every failure in the plan's selection, in plan order: "NAME: reason". Includes runs
  /// that had failed before and were not retried.
  std::vector<std::string> failures;
  /// What the system stopped, in plan order, runs first: "NAME: not done: REASON" for a run
  /// whose worker could not write a file, was killed by a signal or could not start, "NAME:
  /// not written: REASON" for a table, figure or index it could not write. REASON names the
  /// file and the system's reason. Nothing of these is recorded as failed: the next batch
  /// executes them again.
  std::vector<std::string> faults;
  /// "NAME: MESSAGE" for every BatchObserver::OnWarning.
  std::vector<std::string> warnings;
  int stop_signal = 0;  // the signal that stopped the batch, 0 when it ran to the end
};

/// Executes the stale jobs of `plan`. Worker output goes to `<run folder>/log.txt`
/// (appended, after a header line naming the command). A failed run or aggregate is
/// recorded and the batch goes on; so is a fault of the system (BatchSummary::faults). When
/// RequestStop has been called: launches nothing more, forwards the signal to the workers,
/// waits for them and returns.
BatchSummary ExecuteBatch(const BatchPlan& plan, const BatchOptions& options, Renderer& renderer,
                          BatchObserver& observer);

/// Asks a running ExecuteBatch to stop (async-signal-safe: call it from a signal handler).
void RequestStop(int signal);
/// The signal passed to RequestStop, 0 if none; ResetStop clears it.
int StopSignal();
void ResetStop();

/// What a batch would do to each job given the files now on disk: the state of each run,
/// and for tables, figures and the index the state they will have once the selected runs
/// ran (assuming they complete). Indexed like plan.jobs.
std::vector<JobState> PredictStates(const BatchPlan& plan, const BatchOptions& options);

/// True when plan.jobs[job] executes (is computed, copied or drawn) in a batch with these
/// states (indexed like plan.jobs, as PredictStates gives them) and these options.
bool WillExecute(const BatchPlan& plan, int job, const std::vector<JobState>& states,
                 const BatchOptions& options);

/// The run job that run job `job` is copied from in such a batch, or -1 when it is not
/// copied. Runs with the same key (Job::same_as) are twins. A run that is not done yet is
/// copied from a twin that is done (fresh, or failed and not retried; the first in plan
/// order) when the run is selected or the batch aggregates; otherwise from the first twin
/// when the run is selected and this batch computes the first. A selected run with neither
/// is computed itself (the results are the same either way).
int CopySource(const BatchPlan& plan, int job, const std::vector<JobState>& states,
               const BatchOptions& options);

/// Copies the results of run job `source` into the folder of run job `copy`, whose
/// configuration and seed are the same: every file but log.txt, the manifest rewritten to
/// name `copy` (and record `copied_from`). The old manifest is removed first and the new one
/// written last, so a copy cut short is missing, never fresh.
/// @throws std::runtime_error when a file cannot be read or written, or another batch holds
///         the folder's lock.
void CopyRun(const BatchPlan& plan, int source, int copy);

}  // namespace srl::runtime::batch
