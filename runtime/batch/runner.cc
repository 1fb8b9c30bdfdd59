#include "runtime/batch/runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "runtime/batch/claims_job.h"
#include "runtime/batch/out_of_memory.h"
#include "runtime/batch/worker_process.h"
#include "runtime/batch/worker_report.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/manifest.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;

// What wait4 measured of a worker, and whether the kernel's out-of-memory killer ended a
// process while it ran (the count is machine-wide; a SIGKILL in that window is taken as its).
WorkerUsage Usage(const struct rusage& usage, long oom_kills_at_start) {
  const long now = OutOfMemoryKills();
  return {usage.ru_maxrss, oom_kills_at_start >= 0 && now > oom_kills_at_start};
}

// Runs the workers; after each round of reaping, `on_progress` is told which run jobs are
// still queued or running, so that aggregates whose inputs are all done can be made.
class Executor {
 public:
  using Progress = std::function<void(const std::vector<bool>& pending)>;
  Executor(const BatchPlan& plan, const BatchOptions& options, BatchObserver& observer,
           std::vector<JobState>& states, BatchSummary& summary)
      : plan_(plan),
        options_(options),
        observer_(observer),
        states_(states),
        summary_(summary),
        pending_(plan.jobs.size(), false) {}

  /// Computes the run jobs of `queue` and makes the copies of `copies` (copy -> source),
  /// each as soon as its source is done.
  void RunAll(std::vector<int> queue, const std::map<int, int>& copies,
              const Progress& on_progress);
  /// Why each executed run that did not complete failed, by job: its own failures, and
  /// faults of the system (a file it could not write, a signal, no start).
  const std::map<int, std::string>& failures() const { return failures_; }
  const std::map<int, std::string>& faults() const { return faults_; }
  const std::vector<bool>& pending() const { return pending_; }

 private:
  struct Running {
    RunningRun run;
    WorkerProcess process;
  };
  void Start(int job);
  void Reap();
  void Forward(int signal);
  bool OutOfMemoryFailsTheRun(int job, const std::string& message);
  void Copy(int job, int source);
  void NotCopied(int job, int source);
  void CopyWaitingOn(int source);
  void Ended(int job, bool ok, std::map<int, std::string>* why, const std::string& message);

  const BatchPlan& plan_;
  const BatchOptions& options_;
  BatchObserver& observer_;
  std::vector<JobState>& states_;
  BatchSummary& summary_;
  std::map<pid_t, Running> running_;
  std::map<int, std::string> failures_, faults_;
  std::vector<bool> pending_;
  std::map<int, int> copies_;  // copy -> source, for copies not made yet
};

void Executor::RunAll(std::vector<int> queue, const std::map<int, int>& copies,
                      const Progress& on_progress) {
  for (int job : queue) pending_[job] = true;
  for (const auto& [copy, source] : copies) pending_[copy] = true;
  copies_ = copies;
  for (const auto& [copy, source] : copies)
    if (StopSignal() == 0 && !pending_[source]) Copy(copy, source);
  std::erase_if(copies_, [&](const auto& entry) { return !pending_[entry.first]; });
  std::reverse(queue.begin(), queue.end());
  on_progress(pending_);
  int forwarded = 0;
  while (!queue.empty() || !running_.empty()) {
    const int stop = StopSignal();
    if (stop != 0 && forwarded == 0) {
      queue.clear();
      Forward(stop);
      forwarded = stop;
    }
    while (!queue.empty() && static_cast<int>(running_.size()) < std::max(1, options_.parallel)) {
      const int job = queue.back();
      queue.pop_back();
      Start(job);
    }
    std::vector<RunningRun> running;
    for (const auto& [pid, worker] : running_) running.push_back(worker.run);
    observer_.OnTick(running);
    Reap();
    if (forwarded == 0) on_progress(pending_);
    if (!running_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Sources that were stopped or never started leave their copies undone.
  for (const auto& [copy, source] : copies_) NotCopied(copy, source);
  copies_.clear();
}

void Executor::Ended(int job, bool ok, std::map<int, std::string>* why,
                     const std::string& message) {
  pending_[job] = false;
  if (!ok) (*why)[job] = message;
  observer_.OnJobEnd(job, ok, message);
}

void Executor::Start(int job) {
  observer_.OnJobStart(job);
  std::optional<WorkerProcess> worker;
  try {
    worker = StartWorker(plan_, plan_.jobs[job], options_, states_[job].resumable);
  } catch (const std::exception& e) {
    // No folder, lock, pipe or process for it: the system's fault, not the run's.
    return Ended(job, false, &faults_, std::string("not done: ") + e.what());
  }
  if (!worker) {
    return Ended(
        job, false, &failures_,
        "being run by another batch (" + plan_.jobs[job].outputs.front() + "/batch.lock is held)");
  }
  running_[worker->pid] = {{job, Clock::now()}, *worker};
  ++summary_.executed;
}

void Executor::NotCopied(int job, int source) {
  pending_[job] = false;
  failures_[job] = "not copied: " + plan_.jobs[source].name + " did not complete";
}

void Executor::Copy(int job, int source) {
  const Job& run = plan_.jobs[job];
  const Freshness done = states_[source].freshness;
  if (done != Freshness::kFresh && done != Freshness::kFailed) return NotCopied(job, source);
  observer_.OnJobStart(job);
  ++summary_.executed;
  bool system_fault = false;
  try {
    CopyRun(plan_, source, job);
    states_[job] = RunJobState(*run.run, run.outputs.front());
  } catch (const std::exception& e) {
    system_fault = IsSystemFault(e);
    states_[job] = {Freshness::kStale,
                    system_fault ? std::string("not done: ") + e.what() : e.what(), 0};
  }
  const bool ok = states_[job].freshness == Freshness::kFresh;
  Ended(job, ok, system_fault ? &faults_ : &failures_, ok ? "" : states_[job].reason);
}

void Executor::CopyWaitingOn(int source) {
  if (StopSignal() != 0) return;  // the copies left are reported at the end
  std::vector<int> waiting;
  for (const auto& [copy, from] : copies_)
    if (from == source) waiting.push_back(copy);
  for (int copy : waiting) {
    copies_.erase(copy);
    Copy(copy, source);
  }
}

void Executor::Reap() {
  while (!running_.empty()) {
    int status = 0;
    struct rusage usage = {};
    const pid_t pid = wait4(-1, &status, WNOHANG, &usage);
    if (pid == 0) return;
    if (pid < 0) {
      if (errno == EINTR) continue;
      return;
    }
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;
    const int job = it->second.run.job;
    const long oom_kills_at_start = it->second.process.oom_kills_at_start;
    const WorkerReport report = CollectReport(it->second.process);
    const std::string log_path = it->second.process.log_path;
    running_.erase(it);
    const Job& run = plan_.jobs[job];
    for (const std::string& warning : report.warnings) {
      summary_.warnings.push_back(run.name + ": " + warning);
      observer_.OnWarning(job, warning);
    }
    // The folder says whether the run is done or failed; the exit and the report say why
    // it is neither.
    states_[job] = RunJobState(*run.run, run.outputs.front());
    const WorkerVerdict verdict = JudgeWorker(
        states_[job], status, report, log_path, Usage(usage, oom_kills_at_start));
    switch (verdict.end) {
      case WorkerEnd::kDone:
        Ended(job, true, nullptr, "");
        break;
      case WorkerEnd::kFault:
        if (verdict.out_of_memory && OutOfMemoryFailsTheRun(job, verdict.message)) break;
        Ended(job, false, &faults_, "not done: " + verdict.message);
        break;
      case WorkerEnd::kFailed:
      case WorkerEnd::kBroken:
        Ended(job, false, &failures_, verdict.message);
        break;
    }
    CopyWaitingOn(job);
  }
}

// An out-of-memory stop: the run is tried again by a later batch, or recorded as failed once
// it has run out of memory kOutOfMemoryAttempts times in a row (out_of_memory.h). True when
// it failed.
bool Executor::OutOfMemoryFailsTheRun(int job, const std::string& message) {
  const Job& run = plan_.jobs[job];
  bool failed = false;
  try {
    failed = RecordOutOfMemoryStop(run.outputs.front(), message);
  } catch (const FileError&) {
    return false;  // nothing recorded: a fault, as before
  }
  if (!failed) return false;
  states_[job] = RunJobState(*run.run, run.outputs.front());
  Ended(job, false, &failures_, states_[job].reason);
  return true;
}

void Executor::Forward(int signal) {
  for (const auto& [pid, worker] : running_) kill(pid, signal);
}

std::vector<JobState> InitialStates(const BatchPlan& plan) {
  std::vector<JobState> states(plan.jobs.size());
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    if (job.kind == JobKind::kRun) states[j] = RunJobState(*job.run, job.outputs.front());
  }
  return states;
}

// Runs one table, figure, claims job or the index; a failure is recorded, the batch goes
// on. Outputs the system refuses to write (a full disk) are faults: nothing half-written
// stays, the key is not written, and the next batch makes them.
void RunAggregate(const BatchPlan& plan, int j, const std::vector<JobState>& states,
                  Renderer& renderer, BatchObserver& observer, BatchSummary& summary,
                  std::vector<std::string>& failures, std::vector<std::string>& faults) {
  const Job& job = plan.jobs[j];
  const std::string key = AggregateKey(plan, job, states);
  if (AggregateJobState(plan, job, key).freshness == Freshness::kFresh) {
    ++summary.skipped;
    return;
  }
  observer.OnJobStart(j);
  ++summary.executed;
  try {
    if (job.kind == JobKind::kIndex) {
      ExecuteIndex(plan, job, states, key);
    } else if (job.kind == JobKind::kClaims) {
      ExecuteClaims(plan, job, states, key);
    } else {
      ExecuteAggregate(plan, job, states, key, renderer);
    }
    observer.OnJobEnd(j, true, "");
  } catch (const std::exception& e) {
    // A table or figure that cannot be drawn must not cost the other results.
    if (IsSystemFault(e)) {
      const std::string message = std::string("not written: ") + e.what();
      faults.push_back(job.name + ": " + message);
      observer.OnJobEnd(j, false, message);
    } else {
      failures.push_back(job.name + ": " + e.what());
      observer.OnJobEnd(j, false, e.what());
    }
  }
}

// Held by a batch that aggregates, while it runs: `<out>/aggregate.lock`. Whoever holds it
// is the only writer of the tables, figures and the index, so the temporaries that a killed
// batch left in their folders are removed first (on a nearly full disk they hold the space
// the tables need). A second batch on the same folder skips that and writes as before.
class AggregateLock {
 public:
  explicit AggregateLock(const BatchPlan& plan) {
    std::error_code ec;
    fs::create_directories(plan.out, ec);
    const std::string path = (fs::path(plan.out) / "aggregate.lock").string();
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0 || flock(fd_, LOCK_EX | LOCK_NB) != 0) return;
    std::set<std::string> folders = {plan.out};
    for (const Job& job : plan.jobs) {
      if (job.kind == JobKind::kRun) continue;
      for (const std::string& output : job.outputs) folders.insert(fs::path(output).parent_path());
    }
    for (const std::string& folder : folders) RemoveLeftoverTemporaries(folder);
  }
  ~AggregateLock() {
    if (fd_ >= 0) close(fd_);
  }
  AggregateLock(const AggregateLock&) = delete;
  AggregateLock& operator=(const AggregateLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

void RequestStop(int signal) { g_stop_signal = signal; }
int StopSignal() { return g_stop_signal; }
void ResetStop() { g_stop_signal = 0; }

namespace {

bool Selected(const BatchOptions& options, int job) {
  const auto& selected = options.selected_runs;
  return std::find(selected.begin(), selected.end(), job) != selected.end();
}

// Done: nothing left to do for the run in this batch (fresh, or failed and not retried).
bool Done(const JobState& state, const BatchOptions& options) {
  return state.freshness == Freshness::kFresh ||
         (state.freshness == Freshness::kFailed && !options.retry_failed);
}

// True when run job `job` is computed by a worker of this batch.
bool Computes(const BatchPlan& plan, int job, const std::vector<JobState>& states,
              const BatchOptions& options) {
  return Selected(options, job) && !Done(states[job], options) &&
         CopySource(plan, job, states, options) < 0;
}

}  // namespace

int CopySource(const BatchPlan& plan, int job, const std::vector<JobState>& states,
               const BatchOptions& options) {
  const Job& run = plan.jobs[job];
  if (run.kind != JobKind::kRun || Done(states[job], options)) return -1;
  // The runs with this key: the first of the plan (the one computed), then the others.
  const int first = run.same_as < 0 ? job : run.same_as;
  std::vector<int> twins = {first};
  for (size_t j = first + 1; j < plan.jobs.size(); ++j)
    if (plan.jobs[j].kind == JobKind::kRun && plan.jobs[j].same_as == first) twins.push_back(j);
  if (twins.size() == 1) return -1;
  const bool selected = Selected(options, job);
  // Whichever twin is done already, even a later one (results computed before a variant
  // was repeated elsewhere count as much as the first's).
  for (int twin : twins) {
    if (twin != job && Done(states[twin], options)) return selected || options.aggregate ? twin : -1;
  }
  if (job == first) return -1;
  return selected && Computes(plan, first, states, options) ? first : -1;
}

bool WillExecute(const BatchPlan& plan, int job, const std::vector<JobState>& states,
                 const BatchOptions& options) {
  if (plan.jobs[job].kind != JobKind::kRun) {
    return options.aggregate && states[job].freshness != Freshness::kFresh;
  }
  return CopySource(plan, job, states, options) >= 0 || Computes(plan, job, states, options);
}

std::vector<JobState> PredictStates(const BatchPlan& plan, const BatchOptions& options) {
  std::vector<JobState> states = InitialStates(plan);
  std::vector<JobState> after = states;
  // In plan order: a copy's source is done already (its state stays) or is the first run of
  // its key, predicted before it.
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    if (plan.jobs[j].kind != JobKind::kRun) continue;
    const int source = CopySource(plan, static_cast<int>(j), states, options);
    if (source >= 0) {
      after[j] = after[source];
    } else if (Computes(plan, static_cast<int>(j), states, options)) {
      after[j] = {Freshness::kFresh, "", plan.jobs[j].run->iterations};
    }
  }
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    if (job.kind != JobKind::kRun)
      states[j] = AggregateJobState(plan, job, AggregateKey(plan, job, after));
  }
  return states;
}

namespace {

// Appends `text` to a log file; @throws FileError when the system refuses.

}  // namespace

void CopyRun(const BatchPlan& plan, int source, int copy) {
  const Job& from_job = plan.jobs[source];
  const Job& to_job = plan.jobs[copy];
  const fs::path from = from_job.outputs.front(), to = to_job.outputs.front();
  fs::create_directories(to);
  const int lock = LockRunFolder(to.string());
  if (lock < 0) {
    throw std::runtime_error("being run by another batch (" + (to / "batch.lock").string() +
                             " is held)");
  }
  struct Unlock {
    int fd;
    ~Unlock() { close(fd); }
  } unlock{lock};
  std::string error;
  std::optional<Manifest> manifest =
      ParseManifestJson(ReadFile((from / "manifest.json").string()), &error);
  if (!manifest) throw std::runtime_error("corrupt " + (from / "manifest.json").string() + ": " + error);
  const auto kept = [](const fs::path& file) {
    const std::string name = file.filename().string();
    return name == "log.txt" || name == "batch.lock" || name == "run.lock";
  };
  fs::remove(to / "manifest.json");
  for (const auto& entry : fs::directory_iterator(to))
    if (entry.is_regular_file() && !kept(entry.path())) fs::remove(entry.path());
  for (const auto& entry : fs::directory_iterator(from)) {
    if (!entry.is_regular_file() || kept(entry.path()) || entry.path().filename() == "manifest.json")
      continue;
    WriteFileAtomically((to / entry.path().filename()).string(), ReadFile(entry.path().string()));
  }
  const lang::RunSpec& run = *to_job.run;
  manifest->run_name = run.name;
  manifest->experiment = run.experiment;
  manifest->experiment_file = plan.experiments[to_job.experiment]->file;
  manifest->variant = run.variant;
  manifest->seed_index = run.seed_index;
  manifest->copied_from = from_job.name;
  // Not a "== " line: those count the workers started for the run. Before the manifest, so
  // that a log the system refuses leaves the copy undone rather than unrecorded.
  AppendToFile((to / "log.txt").string(), "-- " + UtcNowIso8601() +
                                             " srl batch copied the results of " + from_job.name +
                                             " (same configuration and seed)\n");
  WriteFileAtomically((to / "manifest.json").string(), ManifestJson(*manifest));
}

BatchSummary ExecuteBatch(const BatchPlan& plan, const BatchOptions& options, Renderer& renderer,
                          BatchObserver& observer) {
  BatchSummary summary;
  std::vector<JobState> states = PredictStates(plan, options);
  std::vector<int> to_execute, queue;
  std::map<int, int> copies;  // copy -> source
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const bool run = plan.jobs[j].kind == JobKind::kRun;
    const int source = CopySource(plan, j, states, options);
    if (source >= 0) {
      to_execute.push_back(j);
      copies[j] = source;
    } else if (WillExecute(plan, j, states, options)) {
      to_execute.push_back(j);
      if (run) queue.push_back(j);
    } else if (run) {
      ++summary.skipped;
    }
  }
  observer.OnPlan(to_execute, copies);
  // A damaged folder is not trusted: say so, since its run is made again.
  for (int j : to_execute) {
    if (plan.jobs[j].kind != JobKind::kRun || !states[j].damaged) continue;
    const std::string warning = states[j].reason + "; not trusted, made again";
    summary.warnings.push_back(plan.jobs[j].name + ": " + warning);
    observer.OnWarning(j, warning);
  }
  // An experiment's tables, figures and claims are made as soon as every run they read is
  // done, so a long batch delivers each experiment's results when its runs end; the jobs over
  // all experiments (the claims of all, the index) come last.
  std::vector<std::string> aggregate_failures, aggregate_faults;
  std::optional<AggregateLock> aggregate_lock;
  if (options.aggregate) aggregate_lock.emplace(plan);
  std::vector<bool> made(plan.jobs.size(), false);
  const auto make_ready = [&](const std::vector<bool>& pending) {
    for (size_t j = 0; options.aggregate && j < plan.jobs.size(); ++j) {
      const Job& job = plan.jobs[j];
      if (job.kind == JobKind::kRun || job.experiment < 0 || made[j]) continue;
      if (StopSignal() != 0) return;
      if (std::any_of(job.inputs.begin(), job.inputs.end(), [&](int i) { return pending[i]; }))
        continue;
      made[j] = true;
      RunAggregate(plan, j, states, renderer, observer, summary, aggregate_failures,
                   aggregate_faults);
    }
  };
  Executor executor(plan, options, observer, states, summary);
  executor.RunAll(queue, copies, make_ready);
  const std::set<int> selected(options.selected_runs.begin(), options.selected_runs.end());
  for (int j : selected) {
    const auto failure = executor.failures().find(j);
    const auto fault = executor.faults().find(j);
    if (fault != executor.faults().end()) {
      summary.faults.push_back(plan.jobs[j].name + ": " + fault->second);
    } else if (failure != executor.failures().end()) {
      summary.failures.push_back(plan.jobs[j].name + ": " + failure->second);
    } else if (states[j].freshness == Freshness::kFailed) {
      summary.failures.push_back(plan.jobs[j].name + ": " + states[j].reason);
    }
  }
  if (StopSignal() == 0 && options.aggregate) {
    make_ready(executor.pending());
    for (size_t j = 0; j < plan.jobs.size() && StopSignal() == 0; ++j) {
      if (plan.jobs[j].kind == JobKind::kRun || plan.jobs[j].experiment >= 0) continue;
      RunAggregate(plan, static_cast<int>(j), states, renderer, observer, summary,
                   aggregate_failures, aggregate_faults);
    }
  }
  summary.stop_signal = StopSignal();
  summary.failures.insert(summary.failures.end(), aggregate_failures.begin(),
                          aggregate_failures.end());
  summary.faults.insert(summary.faults.end(), aggregate_faults.begin(), aggregate_faults.end());
  return summary;
}

}  // namespace srl::runtime::batch
