// `srl run FILE`: train and evaluate every run of an experiment, then print a summary.
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <new>
#include <ostream>
#include <thread>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "cli/progress.h"
#include "cli/run_workers.h"
#include "runtime/batch/aggregate.h"
#include "runtime/batch/worker_report.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/figures.h"
#include "runtime/report/summary_table.h"
#include "runtime/run/run_key.h"
#include "runtime/run/run_loop.h"

namespace srl::cli {
namespace {

// A worker of `srl batch` is this command: the batch reads these codes.
static_assert(kExitEnvironmentFault == runtime::batch::kExitEnvironmentFault);
static_assert(kExitInterrupted == runtime::batch::kExitInterruptedBySignal);
static_assert(kExitBadInput == runtime::batch::kExitBadInput);

bool Selected(const std::string& name, const std::vector<std::string>& only,
              const std::vector<std::string>& exact) {
  if (!exact.empty() && std::find(exact.begin(), exact.end(), name) == exact.end()) return false;
  if (only.empty()) return true;
  for (const std::string& text : only)
    if (name.find(text) != std::string::npos) return true;
  return false;
}

// Progress, and the worker's report to the batch that started it (runtime/batch/
// worker_report.h) when --status-fd names one.
class ReportingPrinter : public ProgressPrinter {
 public:
  ReportingPrinter(std::ostream& err, Mode mode, int total_runs, int status_fd)
      : ProgressPrinter(err, mode, total_runs), status_fd_(status_fd) {}
  void OnNotResumed(const std::string& run, const std::string& reason) override {
    ProgressPrinter::OnNotResumed(run, reason);
    runtime::batch::WriteReport(status_fd_,
                                runtime::batch::WarningLine("not resumed from " + reason +
                                                            "; starting from the beginning"));
  }
  void Fault(const std::string& text) const {
    runtime::batch::WriteReport(status_fd_, runtime::batch::FaultLine(text));
  }

 private:
  int status_fd_;
};

// The most memory this process has held, KiB.
long PeakRssKib() {
  struct rusage usage = {};
  return getrusage(RUSAGE_SELF, &usage) == 0 ? usage.ru_maxrss : 0;
}

std::string CurvesTitle(const lang::CheckedExperiment& experiment) {
  return "Learning curves of " + experiment.name;
}

}  // namespace

int RunRun(const Invocation& in, const ParsedFlags& flags) {
  const std::string& path = flags.positional[0];
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "run", &includes, in.err)) return kExitBadInput;
  lang::SourceSet sources;
  LoadResult loaded = LoadAndCompile(path, flags.Values("set"), includes, sources, in.err);
  if (!loaded.experiment) return kExitBadInput;
  const std::string out = flags.Value("out").value_or("runs");
  const std::vector<std::string> only = flags.Values("only");
  const std::vector<std::string> exact = flags.Values("run");
  std::vector<const lang::RunSpec*> runs;
  for (const lang::RunSpec& run : loaded.experiment->runs)
    if (Selected(run.name, only, exact)) runs.push_back(&run);
  if (runs.empty()) {
    in.err << "srl run: error: no run matches --only or --run (see srl check --list)\n";
    return kExitBadInput;
  }
  // A batch's worker reads the experiment file again; if it was edited since the batch
  // planned, the run here is another one, and its records would stand in for the planned.
  if (const auto key = flags.Value("run-key")) {
    if (runs.size() != 1 || exact.size() != 1) {
      in.err << "srl run: error: --run-key takes exactly one --run\n";
      return kExitBadInput;
    }
    const std::string now = runtime::RunKey(*runs.front());
    if (now != *key) {
      in.err << "srl run: error: " << runs.front()->name << ": " << path
             << " is not what was planned: the run's key is " << now << ", not " << *key
             << " (the file or a file it includes changed since)\n";
      return kExitBadInput;
    }
  }
  const ProgressPrinter::Mode mode = flags.Has("quiet")  ? ProgressPrinter::Mode::kQuiet
                                     : in.err_is_terminal ? ProgressPrinter::Mode::kTerminal
                                                          : ProgressPrinter::Mode::kLines;
  const std::optional<long> jobs = flags.Value("jobs")
                                       ? ParseCount(*flags.Value("jobs"))
                                       : std::optional<long>(std::max(1u, std::thread::hardware_concurrency()));
  if (!jobs || *jobs < 1) {
    in.err << "srl run: error: -j takes a whole number of at least 1\n";
    return kExitBadInput;
  }
  int status_fd = -1;
  if (const auto fd = flags.Value("status-fd")) {
    const std::optional<long> parsed = ParseCount(*fd);
    if (!parsed || *parsed > 1 << 20) {
      in.err << "srl run: error: --status-fd takes a file descriptor number\n";
      return kExitBadInput;
    }
    status_fd = static_cast<int>(*parsed);
  }
  std::vector<runtime::RunResult> results;
  int failures = 0, faults = 0;
  auto report_failure = [&](const std::string& name, const std::optional<runtime::RunFailure>& f) {
    ++failures;
    in.err << "srl run: error: " << name << " failed";
    if (f) {
      in.err << " in " << f->stage;
      if (f->iteration >= 0) in.err << " at iteration " << f->iteration;
      in.err << ": " << f->message;
    }
    in.err << "\n";
  };
  const bool in_workers = *jobs > 1 && runs.size() > 1;
  if (in_workers) {
    WorkerJobOptions job;
    job.experiment_file = path;
    job.out = out;
    job.jobs = static_cast<int>(*jobs);
    for (const std::string& set : flags.Values("set")) job.worker_flags.insert(job.worker_flags.end(), {"--set", set});
    for (const std::string& dir : flags.Values("include-dir")) {
      job.worker_flags.insert(job.worker_flags.end(), {"--include-dir", dir});
    }
    if (flags.Has("fresh")) job.worker_flags.push_back("--fresh");
    if (flags.Has("save-windows")) job.worker_flags.push_back("--save-windows");
    job.progress = mode == ProgressPrinter::Mode::kQuiet      ? WorkerJobOptions::Progress::kQuiet
                   : mode == ProgressPrinter::Mode::kTerminal ? WorkerJobOptions::Progress::kTerminal
                                                              : WorkerJobOptions::Progress::kLines;
    const std::vector<WorkerRunOutcome> outcomes = ExecuteRunsInWorkers(runs, job, in.err);
    for (size_t i = 0; i < runs.size(); ++i) {
      if (outcomes[i].stopped) {
        ++faults;
        in.err << "srl run: error: " << runs[i]->name
               << " stopped: " << outcomes[i].failure->message << "\n";
        results.push_back({runtime::RunGroup(runs[i]->name), {}, false, true});
        continue;
      }
      if (outcomes[i].failed) report_failure(runs[i]->name, outcomes[i].failure);
      results.push_back({runtime::RunGroup(runs[i]->name), outcomes[i].records, outcomes[i].failed});
    }
  }
  ReportingPrinter progress(in.err, mode, static_cast<int>(runs.size()), status_fd);
  for (size_t i = 0; !in_workers && i < runs.size(); ++i) {
    const lang::RunSpec& run = *runs[i];
    runtime::RunOptions options;
    options.folder = (std::filesystem::path(out) / run.name).string();
    options.resume = !flags.Has("fresh");
    options.save_windows = flags.Has("save-windows");
    options.experiment_file = path;
    progress.BeginRun(static_cast<int>(i) + 1);
    runtime::RunOutcome outcome;
    try {
      try {
        outcome = runtime::ExecuteRun(run, options, progress);
      } catch (const std::invalid_argument& e) {
        // The run cannot be set up (e.g. a component without an implementation): it fails,
        // the others go on.
        outcome.status = runtime::RunStatus::kFailed;
        outcome.failure = runtime::RunFailure{"setup", e.what(), -1};
        runtime::WriteSetupFailure(run, options, *outcome.failure);
      }
    } catch (const std::exception& e) {
      if (!runtime::batch::IsSystemFault(e)) throw;
      // The system refused a file (or memory): no result of the run, so nothing is recorded
      // as failed; its folder holds what was written before, which a new start resumes.
      progress.EndRun();
      const std::string what = dynamic_cast<const std::bad_alloc*>(&e)
                                   ? runtime::batch::OutOfMemoryText(PeakRssKib())
                                   : std::string(e.what());
      ++faults;
      in.err << "srl run: error: " << run.name << " stopped: " << what << "\n";
      progress.Fault(what);
      results.push_back({runtime::RunGroup(run.name), {}, false, true});
      continue;
    }
    progress.EndRun();
    const bool failed = outcome.status != runtime::RunStatus::kCompleted;
    if (failed) report_failure(run.name, outcome.failure);
    results.push_back({runtime::RunGroup(run.name), outcome.records, failed});
  }
  const std::string table = runtime::SummaryMarkdown(runtime::Summarize(results));
  in.out << "\n" << table;
  // Workers of `srl batch` (--run) each hold one run: their summary would only be partial.
  // So would the summary of a job in which a run stopped (its folder in use by another
  // process, or a file the system refused): it would list that run as not run yet, over the
  // summary the other process or an earlier job wrote. The file is left as it is.
  const std::string summary =
      (std::filesystem::path(out) / loaded.experiment->name / "summary.md").string();
  if (exact.empty()) {
    if (faults == 0) {
      runtime::WriteFileAtomically(summary, table);
      const std::string figure =
          (std::filesystem::path(out) / loaded.experiment->name / "curves").string();
      const runtime::LineChart chart = runtime::batch::CurvesChart(
          CurvesTitle(*loaded.experiment), runtime::batch::CurvesOf(*loaded.experiment, results));
      runtime::WriteLineChart(chart, figure);
      in.err << "srl run: wrote " << summary << " and the learning curves " << figure
             << ".png (.svg); each run's records are in " << out << "/"
             << loaded.experiment->name << "/.../seed-<k>/\n";
    } else {
      in.err << "srl run: " << summary << " not written: " << faults << " of " << runs.size()
             << " runs stopped (the table above is partial)\n";
    }
  }
  if (faults > 0) return kExitEnvironmentFault;
  return failures > 0 ? kExitRunFailed : kExitOk;
}

}  // namespace srl::cli
