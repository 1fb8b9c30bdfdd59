#include "cli/run_workers.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include "cli/command.h"
#include "cli/progress.h"
#include "runtime/batch/freshness.h"
#include "runtime/batch/worker_report.h"

namespace srl::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadWhole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Worker {
  size_t index = 0;
  pid_t pid = -1;
  int report_fd = -1;  // the read end of its --status-fd pipe
  std::string report;  // what it reported so far
  long oom_kills_at_start = -1;
};

// Starts `args` with a pipe for its report (worker_report.h), whose write end the worker is
// told as --status-fd. Its stderr goes to the log. pid -1 when no process could be made.
Worker StartWorker(std::vector<std::string> args, const fs::path& log_path) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return {};
  // Never 0-2, which the child replaces with /dev/null and its log.
  for (int& fd : fds) {
    if (fd > STDERR_FILENO) continue;
    const int moved = fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
    close(fd);
    fd = moved;
  }
  args.insert(args.end(), {"--status-fd", std::to_string(fds[1])});
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // The child: no worker outlives an `srl run` that is killed.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(runtime::batch::kExitCannotStart);
    const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const int null = open("/dev/null", O_RDWR | O_CLOEXEC);
    if (log < 0 || null < 0) {
      const std::string what = log < 0 ? "cannot write '" + log_path.string() + "'"
                                       : std::string("cannot open '/dev/null'");
      runtime::batch::WriteReport(fds[1], runtime::batch::FaultLine(
                                              "worker could not start: " + what + ": " +
                                              std::strerror(errno)));
      _exit(runtime::batch::kExitCannotStart);
    }
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    fcntl(fds[1], F_SETFD, 0);  // the report pipe survives exec
    execv("/proc/self/exe", argv.data());
    runtime::batch::WriteReport(
        fds[1], runtime::batch::FaultLine(std::string("worker could not start: cannot execute "
                                                      "'/proc/self/exe': ") +
                                          std::strerror(errno)));
    _exit(runtime::batch::kExitCannotStart);
  }
  close(fds[1]);
  if (pid < 0) {
    close(fds[0]);
    return {};
  }
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  return {0, pid, fds[0], "", runtime::batch::OutOfMemoryKills()};
}

// Reads what the worker has reported since the last call; closes the pipe at its end.
void DrainReport(Worker& worker) {
  char buffer[4096];
  while (worker.report_fd >= 0) {
    const ssize_t n = read(worker.report_fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return;  // nothing more for now
    if (n == 0) {
      close(worker.report_fd);
      worker.report_fd = -1;
      return;
    }
    worker.report.append(buffer, static_cast<size_t>(n));
  }
}

// The run's outcome as `srl batch` judges its workers (runtime/batch/worker_report.h): the run
// folder says done or failed; the report, the exit status or a signal say why it is neither.
WorkerRunOutcome ReadOutcome(const lang::RunSpec& run, const fs::path& folder,
                             int wait_status, const std::string& report,
                             const runtime::batch::WorkerUsage& usage) {
  WorkerRunOutcome out;
  std::string error;
  const std::optional<std::vector<runtime::IterationRecord>> records =
      runtime::ParseCurveCsv(ReadWhole(folder / "curve.csv"), &error);
  if (records) out.records = *records;
  const runtime::batch::JobState state = runtime::batch::RunJobState(run, folder.string());
  const runtime::batch::WorkerVerdict verdict = runtime::batch::JudgeWorker(
      state, wait_status, runtime::batch::ParseWorkerReport(report), (folder / "log.txt").string(),
      usage);
  switch (verdict.end) {
    case runtime::batch::WorkerEnd::kDone:
      return out;
    case runtime::batch::WorkerEnd::kFailed: {
      out.failed = true;
      const std::optional<runtime::Manifest> manifest =
          runtime::ParseManifestJson(ReadWhole(folder / "manifest.json"), &error);
      out.failure = manifest && manifest->failure
                        ? *manifest->failure
                        : runtime::RunFailure{"worker", verdict.message, -1};
      return out;
    }
    case runtime::batch::WorkerEnd::kFault:
      out.failed = out.stopped = true;
      out.failure = runtime::RunFailure{"worker", verdict.message, -1};
      return out;
    case runtime::batch::WorkerEnd::kBroken:
      break;
  }
  out.failed = true;
  out.failure = runtime::RunFailure{"worker", verdict.message, -1};
  return out;
}

}  // namespace

std::optional<double> JobEtaSeconds(double elapsed_seconds, int updates_done_here,
                                    int updates_left, int active_workers) {
  if (updates_left <= 0) return 0.0;
  if (updates_done_here <= 0 || active_workers <= 0) return std::nullopt;
  return elapsed_seconds / updates_done_here * updates_left;
}

std::vector<WorkerRunOutcome> ExecuteRunsInWorkers(const std::vector<const lang::RunSpec*>& runs,
                                                   const WorkerJobOptions& options,
                                                   std::ostream& err) {
  std::vector<WorkerRunOutcome> outcomes(runs.size());
  std::vector<fs::path> folders;
  int updates_total = 0, updates_at_start = 0;
  for (const lang::RunSpec* run : runs) {
    folders.push_back(fs::path(options.out) / run->name);
    fs::create_directories(folders.back());
    updates_total += run->iterations;
    updates_at_start += UpdatesRecorded(folders.back());
  }
  std::vector<Worker> active;
  size_t next = 0, finished = 0;
  const Clock::time_point start = Clock::now();
  std::string last_line;
  auto report = [&](bool force) {
    if (options.progress == WorkerJobOptions::Progress::kQuiet) return;
    int updates = 0;
    for (const fs::path& folder : folders) updates += UpdatesRecorded(folder);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const std::optional<double> eta = JobEtaSeconds(
        elapsed, updates - updates_at_start, updates_total - updates, static_cast<int>(active.size()));
    std::ostringstream line;
    line << "[" << finished << "/" << runs.size() << " runs done, " << active.size()
         << " running] updates " << updates << "/" << updates_total << "  elapsed "
         << FormatDuration(elapsed) << "  ETA " << (eta ? FormatDuration(*eta) : "?");
    if (options.progress == WorkerJobOptions::Progress::kTerminal) {
      err << "\r\033[K" << line.str() << std::flush;
    } else if (force || line.str().substr(0, line.str().find("  elapsed")) !=
                            last_line.substr(0, last_line.find("  elapsed"))) {
      err << line.str() << "\n";
    }
    last_line = line.str();
  };
  while (finished < runs.size()) {
    while (active.size() < static_cast<size_t>(std::max(options.jobs, 1)) && next < runs.size()) {
      std::vector<std::string> args = {"srl", "run", options.experiment_file, "--run",
                                       runs[next]->name, "--out", options.out, "--quiet"};
      args.insert(args.end(), options.worker_flags.begin(), options.worker_flags.end());
      Worker worker = StartWorker(args, folders[next] / "log.txt");
      if (worker.pid < 0) {
        outcomes[next].failed = outcomes[next].stopped = true;
        outcomes[next].failure = runtime::RunFailure{
            "worker", std::string("cannot start a worker: ") + std::strerror(errno), -1};
        ++finished;
      } else {
        worker.index = next;
        active.push_back(std::move(worker));
      }
      ++next;
    }
    // Once per round, before waiting: the first line shows the job as it starts (a tiny
    // update can end within the wait), later ones what the last round reaped and started.
    report(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (auto it = active.begin(); it != active.end();) {
      int status = 0;
      struct rusage usage = {};
      DrainReport(*it);  // a full pipe would block the worker
      if (wait4(it->pid, &status, WNOHANG, &usage) == it->pid) {
        DrainReport(*it);
        if (it->report_fd >= 0) close(it->report_fd);  // a grandchild may hold it open
        const long kills = runtime::batch::OutOfMemoryKills();
        const runtime::batch::WorkerUsage measured{
            usage.ru_maxrss, it->oom_kills_at_start >= 0 && kills > it->oom_kills_at_start};
        outcomes[it->index] =
            ReadOutcome(*runs[it->index], folders[it->index], status, it->report, measured);
        ++finished;
        it = active.erase(it);
      } else {
        ++it;
      }
    }
  }
  report(false);  // the job as it ended
  if (options.progress == WorkerJobOptions::Progress::kTerminal) err << "\n";
  return outcomes;
}

}  // namespace srl::cli
