// How a worker tells the batch what its run folder cannot: that the system stopped it (a
// file it could not write, a signal) or that it could not start, and what it noticed on the
// way (a damaged checkpoint). The report goes through a pipe, which needs no disk space. The
// run folder stays the judge of whether a run is done or failed; the report and the exit
// status only say why a run is neither.
#pragma once

#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/batch/freshness.h"

namespace srl::runtime::batch {

/// Exit code of `srl` when the system refused an operation: a file could not be written or
/// read (disk full, no permission, read-only file system, I/O error) or memory ran out
/// (docs/cli.md). A run stopped so is not done, and not failed.
inline constexpr int kExitEnvironmentFault = 4;
/// Exit code of a worker that could not start: the batch's child could not write the run's
/// log.txt or execute the worker. Its report says which and why.
inline constexpr int kExitCannotStart = 127;
/// Exit code of `srl` on bad input. A batch's worker gives it when the experiment file no
/// longer is what the batch planned (edited since, so the run's key differs: `--run-key`).
inline constexpr int kExitBadInput = 2;
/// Exit code of `srl` stopped by SIGINT or SIGTERM.
inline constexpr int kExitInterruptedBySignal = 130;

/// True for the exceptions of an operation the system refused (std::system_error, FileError
/// and std::filesystem::filesystem_error among them) and of exhausted memory (std::bad_alloc):
/// faults of the environment, never failures of a run.
bool IsSystemFault(const std::exception& error);

/// A line of the report, "fault: TEXT\n" or "warning: TEXT\n" (line breaks in TEXT become
/// spaces).
std::string FaultLine(std::string_view text);
std::string WarningLine(std::string_view text);
/// Writes `line` to `fd` whole, retrying on EINTR; best effort (async-signal-safe).
void WriteReport(int fd, std::string_view line);

/// What a worker reported.
struct WorkerReport {
  std::vector<std::string> faults;    // what stopped it: "cannot write '...': No space ..."
  std::vector<std::string> warnings;  // e.g. "not resumed from '.../checkpoint.bin': ..."
};
/// Reads the lines of FaultLine and WarningLine; other lines are ignored.
WorkerReport ParseWorkerReport(std::string_view text);

enum class WorkerEnd {
  kDone,    // the folder is fresh
  kFailed,  // the folder records a failure of the run: a result, kept until --retry-failed
  kFault,   // stopped by the system, killed by a signal or not started: not done, run again
  kBroken,  // anything else (a bug, an experiment file edited meanwhile): not done
};

struct WorkerVerdict {
  WorkerEnd end = WorkerEnd::kBroken;
  std::string message;  // why, when not done; names the file and the system's reason
  /// A fault of memory: the worker could not allocate, or the kernel's out-of-memory killer
  /// ended it. message then names the worker's peak memory.
  bool out_of_memory = false;
};

/// What the parent measured of an ended worker besides its wait status.
struct WorkerUsage {
  long peak_rss_kib = 0;    // wait4's ru_maxrss; 0 when not known
  bool oom_killed = false;  // the kernel's out-of-memory kills rose while the worker ran
};

/// The kernel's count of processes its out-of-memory killer ended, machine-wide
/// (/proc/vmstat oom_kill, which counts in every cgroup); -1 when it cannot be read.
long OutOfMemoryKills();

/// "out of memory (peak N MiB)": how a worker that could not allocate reports it.
std::string OutOfMemoryText(long peak_rss_kib);

/// Judges an ended worker from the state of its run folder (read after it ended), its wait
/// status (wait4) and its report. A fresh folder is done, whatever the exit, unless the
/// worker reported a fault (another process held the folder and finished it); else a fault
/// (a report of one, exit kExitEnvironmentFault, kExitCannotStart or 130, or a signal) comes
/// before what the folder says, since the folder was not brought up to date. A SIGKILL while
/// usage.oom_killed is named as the out-of-memory killer's, with the peak memory.
WorkerVerdict JudgeWorker(const JobState& state, int wait_status, const WorkerReport& report,
                          const std::string& log_path, const WorkerUsage& usage = {});

}  // namespace srl::runtime::batch
