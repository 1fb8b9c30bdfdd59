// `srl run -j N`: the runs of an experiment in N worker processes (each `srl run FILE --run
// NAME`, writing its own folder exactly as a run in this process would), with one progress
// line for the whole job and its ETA.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "lang/checker.h"
#include "runtime/report/manifest.h"
#include "runtime/report/iteration_record.h"

namespace srl::cli {

struct WorkerJobOptions {
  std::string experiment_file;
  std::string out;                        ///< the runs' parent folder
  std::vector<std::string> worker_flags;  ///< passed to every worker (--set, --include-dir, --fresh)
  int jobs = 1;
  enum class Progress { kTerminal, kLines, kQuiet } progress = Progress::kLines;
};

struct WorkerRunOutcome {
  bool failed = false;
  /// Not a failure of the run: the system stopped its worker (exit code 4: a file it could
  /// not write; or a signal). Nothing is recorded; the run resumes when started again.
  bool stopped = false;
  std::optional<runtime::RunFailure> failure;
  std::vector<runtime::IterationRecord> records;
};

/// Runs every run of `runs` (in order of start) in at most options.jobs workers at a time and
/// returns their outcomes in the same order, read back from each run's manifest.json and
/// curve.csv. A worker that dies without a manifest saying so is a failed run whose message
/// points at its log.txt, or a stopped one (WorkerRunOutcome::stopped).
std::vector<WorkerRunOutcome> ExecuteRunsInWorkers(const std::vector<const lang::RunSpec*>& runs,
                                                   const WorkerJobOptions& options,
                                                   std::ostream& err);

/// Whole-job ETA from updates done so far: nullopt until one update is done, since
/// iteration 0 (the initial roll-outs) says nothing about the cost of an update.
std::optional<double> JobEtaSeconds(double elapsed_seconds, int updates_done_here,
                                    int updates_left, int active_workers);

}  // namespace srl::cli
