#include "runtime/batch/worker_process.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <vector>

#include "runtime/core/atomic_file.h"
#include "runtime/report/manifest.h"
#include "runtime/run/run_key.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;

// What the child could not do before it became the worker, as it reports it: "start: STEP
// ERRNO". Numbers only, since the child may call async-signal-safe functions alone.
enum StartStep { kOpenLog = 0, kWriteLog, kOpenNull, kHandLock, kExecute };

// Everything a forked child needs, prepared before fork so the child only calls
// async-signal-safe functions.
struct WorkerLaunch {
  std::vector<std::string> args;
  std::string log_path;
  std::string header;
  int lock_fd = -1;    // the run folder's lock, handed to the worker
  int report_fd = -1;  // the write end of the report pipe
};

WorkerLaunch MakeLaunch(const BatchPlan& plan, const Job& job, const BatchOptions& options,
                        bool resumable, int report_fd) {
  WorkerLaunch launch;
  const lang::CheckedExperiment& experiment = *plan.experiments[job.experiment];
  launch.args = {options.worker,
                 "run",
                 experiment.file,
                 "--run",
                 job.name,
                 "--out",
                 (fs::path(plan.out) / "runs").string(),
                 "--quiet",
                 "--status-fd",
                 std::to_string(report_fd),
                 // The worker reads the file again: it must find the run this plan holds.
                 "--run-key",
                 RunKey(*job.run)};
  for (const std::string& set : options.overrides) {
    launch.args.push_back("--set");
    launch.args.push_back(set);
  }
  for (const std::string& dir : options.include_dirs) {
    launch.args.push_back("--include-dir");
    launch.args.push_back(dir);
  }
  // A checkpoint is only continued for an interrupted run of the same key; a damaged or
  // outdated folder is recomputed from the start, so no stale file survives in it.
  if (!resumable) launch.args.push_back("--fresh");
  launch.log_path = (fs::path(job.outputs.front()) / "log.txt").string();
  launch.header = "== " + UtcNowIso8601() + " srl batch started:";
  for (const std::string& arg : launch.args) launch.header += " " + arg;
  launch.header += "\n";
  launch.report_fd = report_fd;
  return launch;
}

// Reports a step that failed to the batch and ends the child.
[[noreturn]] void CannotStart(int report_fd, StartStep step, int error_number) {
  char line[32] = "start: ";
  size_t at = std::strlen(line);
  line[at++] = static_cast<char>('0' + step);
  line[at++] = ' ';
  char digits[12];
  int count = 0;
  unsigned value = static_cast<unsigned>(error_number);
  do {
    digits[count++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value > 0 && count < 11);
  while (count > 0) line[at++] = digits[--count];
  line[at++] = '\n';
  WriteReport(report_fd, std::string_view(line, at));
  _exit(kExitCannotStart);
}

[[noreturn]] void ExecWorker(const WorkerLaunch& launch, const std::vector<char*>& argv,
                             pid_t parent) {
  // A worker must not outlive a batch killed with -9: it would race the next batch.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(kExitCannotStart);  // the batch is gone: nobody to tell
  const int report = launch.report_fd;
  // The worker writes its report here; the parent's copy is closed on exec elsewhere.
  fcntl(report, F_SETFD, 0);
  const int log = open(launch.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) CannotStart(report, kOpenLog, errno);
  size_t written = 0;
  while (written < launch.header.size()) {
    const ssize_t n = write(log, launch.header.data() + written, launch.header.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) CannotStart(report, kWriteLog, n < 0 ? errno : ENOSPC);
    written += static_cast<size_t>(n);
  }
  const int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null < 0) CannotStart(report, kOpenNull, errno);
  // A copy without close-on-exec: this worker, and no other child, keeps the lock until it
  // ends, even when the batch dies first.
  if (dup(launch.lock_fd) < 0) CannotStart(report, kHandLock, errno);
  dup2(null, STDIN_FILENO);
  dup2(log, STDOUT_FILENO);
  dup2(log, STDERR_FILENO);
  execv(argv[0], argv.data());
  CannotStart(report, kExecute, errno);
}

// The start failure of a "start: STEP ERRNO" line, as a person reads it.
std::string StartFailure(const std::string& line, const WorkerProcess& worker) {
  std::istringstream in(line.substr(7));
  int step = -1, error_number = 0;
  in >> step >> error_number;
  std::string what;
  switch (step) {
    case kOpenLog:
    case kWriteLog:
      what = "cannot write '" + worker.log_path + "'";
      break;
    case kOpenNull:
      what = "cannot open '/dev/null'";
      break;
    case kHandLock:
      what = "cannot hand the run folder's lock to the worker";
      break;
    case kExecute:
      what = "cannot execute '" + worker.executable + "'";
      break;
    default:
      what = "unknown step";
  }
  return "worker could not start: " + what + ": " + std::strerror(error_number);
}

}  // namespace

int LockRunFolder(const std::string& folder) {
  const std::string path = (fs::path(folder) / "batch.lock").string();
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(errno, "open", path);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

std::optional<WorkerProcess> StartWorker(const BatchPlan& plan, const Job& job,
                                         const BatchOptions& options, bool resumable) {
  const std::string& folder = job.outputs.front();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw FileError(ec.value(), "create folder", folder);
  const int lock = LockRunFolder(folder);
  if (lock < 0) return std::nullopt;
  // Under the lock no writer of this folder is alive: temporaries are leftovers, which on a
  // nearly full disk hold the space the run needs.
  RemoveLeftoverTemporaries(folder);
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) {
    const int error = errno;
    close(lock);
    throw std::system_error(error, std::generic_category(), "cannot make a pipe for a worker");
  }
  // Never 0-2, which the child replaces with its log and /dev/null.
  for (int& fd : pipe_fds) {
    if (fd > STDERR_FILENO) continue;
    const int moved = fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
    close(fd);
    fd = moved;
  }
  WorkerLaunch launch = MakeLaunch(plan, job, options, resumable, pipe_fds[1]);
  launch.lock_fd = lock;
  std::vector<char*> argv;
  for (const std::string& arg : launch.args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) ExecWorker(launch, argv, parent);
  const int fork_error = errno;
  close(lock);         // the worker holds it now
  close(pipe_fds[1]);  // the worker's end: end of file once it ends
  if (pid < 0) {
    close(pipe_fds[0]);
    throw std::system_error(fork_error, std::generic_category(), "cannot start a worker");
  }
  fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  return WorkerProcess{pid, pipe_fds[0], launch.log_path, options.worker, OutOfMemoryKills()};
}

WorkerReport CollectReport(WorkerProcess& worker) {
  std::string text;
  char buffer[4096];
  while (worker.report_fd >= 0) {
    const ssize_t n = read(worker.report_fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file, or nothing more (a grandchild keeps the pipe open)
    text.append(buffer, static_cast<size_t>(n));
  }
  if (worker.report_fd >= 0) close(worker.report_fd);
  worker.report_fd = -1;
  WorkerReport report = ParseWorkerReport(text);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("start: ", 0) == 0) report.faults.push_back(StartFailure(line, worker));
  return report;
}

}  // namespace srl::runtime::batch
