#include "runtime/batch/worker_report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>
#include <system_error>

namespace srl::runtime::batch {
namespace {

std::string Line(std::string_view kind, std::string_view text) {
  std::string line(kind);
  line += ": ";
  for (char c : text) line += c == '\n' || c == '\r' ? ' ' : c;
  return line + "\n";
}

std::string Joined(const std::vector<std::string>& texts) {
  std::string joined;
  for (const std::string& text : texts) joined += (joined.empty() ? "" : "; ") + text;
  return joined;
}

}  // namespace

bool IsSystemFault(const std::exception& error) {
  return dynamic_cast<const std::system_error*>(&error) != nullptr ||
         dynamic_cast<const std::bad_alloc*>(&error) != nullptr;
}

std::string FaultLine(std::string_view text) { return Line("fault", text); }
std::string WarningLine(std::string_view text) { return Line("warning", text); }

void WriteReport(int fd, std::string_view line) {
  size_t written = 0;
  while (fd >= 0 && written < line.size()) {
    const ssize_t n = ::write(fd, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the batch is gone: nobody to tell
    written += static_cast<size_t>(n);
  }
}

WorkerReport ParseWorkerReport(std::string_view text) {
  WorkerReport report;
  std::istringstream lines{std::string(text)};
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("fault: ", 0) == 0) report.faults.push_back(line.substr(7));
    if (line.rfind("warning: ", 0) == 0) report.warnings.push_back(line.substr(9));
  }
  return report;
}

long OutOfMemoryKills() {
  std::ifstream vmstat("/proc/vmstat");
  std::string name;
  long value = 0;
  while (vmstat >> name >> value) {
    if (name == "oom_kill") return value;
  }
  return -1;
}

std::string OutOfMemoryText(long peak_rss_kib) {
  return "out of memory (peak " + std::to_string((peak_rss_kib + 1023) / 1024) + " MiB)";
}

WorkerVerdict JudgeWorker(const JobState& state, int wait_status, const WorkerReport& report,
                          const std::string& log_path, const WorkerUsage& usage) {
  // A fresh run whose worker reported a fault was finished by someone else (another process
  // held its folder): the fault, not the run, is this worker's outcome.
  if (state.freshness == Freshness::kFresh && report.faults.empty()) {
    return {WorkerEnd::kDone, ""};
  }
  const bool exited = WIFEXITED(wait_status);
  const int code = exited ? WEXITSTATUS(wait_status) : -1;
  if (!report.faults.empty()) {
    const bool memory = std::any_of(report.faults.begin(), report.faults.end(),
                                    [](const std::string& fault) {
                                      return fault.rfind("out of memory", 0) == 0;
                                    });
    return {WorkerEnd::kFault, Joined(report.faults), memory};
  }
  if (WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGKILL && usage.oom_killed) {
    return {WorkerEnd::kFault,
            "worker killed by the kernel's out-of-memory killer (peak " +
                std::to_string((usage.peak_rss_kib + 1023) / 1024) + " MiB)",
            true};
  }
  if (WIFSIGNALED(wait_status)) {
    const int signal = WTERMSIG(wait_status);
    return {WorkerEnd::kFault,
            "worker killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")"};
  }
  const std::string see = ", see " + log_path;
  if (code == kExitEnvironmentFault) {
    return {WorkerEnd::kFault, "stopped by the system (exit code 4)" + see};
  }
  if (code == kExitBadInput) {
    return {WorkerEnd::kBroken,
            "the worker refused the run: the experiment is no longer what this batch planned "
            "(exit code 2; edited since?)" + see};
  }
  if (code == kExitCannotStart) {
    return {WorkerEnd::kFault, "worker could not start (exit code 127)"};
  }
  if (code == kExitInterruptedBySignal) {
    return {WorkerEnd::kFault, "worker interrupted by SIGINT or SIGTERM (exit code 130)"};
  }
  if (state.freshness == Freshness::kFailed) return {WorkerEnd::kFailed, state.reason};
  std::string message = "worker ended with ";
  message += exited ? "exit code " + std::to_string(code) : "status " + std::to_string(wait_status);
  message += see;
  if (!state.reason.empty()) message += " (" + state.reason + ")";
  return {WorkerEnd::kBroken, message};
}

}  // namespace srl::runtime::batch
