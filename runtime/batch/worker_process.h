// The worker process of one run: `srl run FILE --run NAME --out OUT/runs --quiet
// --status-fd N`, its output appended to the run's log.txt after a header line, the run
// folder's lock handed to it, and a pipe through which it reports what its folder cannot say
// (worker_report.h).
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>

#include "runtime/batch/plan.h"
#include "runtime/batch/runner.h"
#include "runtime/batch/worker_report.h"

namespace srl::runtime::batch {

struct WorkerProcess {
  pid_t pid = -1;
  int report_fd = -1;  // the read end of its report pipe, until CollectReport
  std::string log_path;
  std::string executable;
  long oom_kills_at_start = -1;  // OutOfMemoryKills() when it started
};

/// Takes `<folder>/batch.lock` so that two batches sharing a results folder never run one
/// run at the same time; -1 when another process holds it. The lock is released by the
/// system when its holders end, however they end.
/// @throws FileError when the lock file cannot be opened.
int LockRunFolder(const std::string& folder);

/// Starts the worker of run job `job`; nullopt when another batch holds its folder's lock.
/// Temporary files that killed writers left in the folder are removed first.
/// A worker whose log cannot be written or whose executable cannot be run ends at once with
/// kExitCannotStart, its report saying why.
/// @throws std::system_error (FileError among them) when the run folder, its lock or the
///         pipe cannot be made, or no process can be created.
std::optional<WorkerProcess> StartWorker(const BatchPlan& plan, const Job& job,
                                         const BatchOptions& options, bool resumable);

/// What the worker reported, once it has ended; closes the pipe.
WorkerReport CollectReport(WorkerProcess& worker);

}  // namespace srl::runtime::batch
