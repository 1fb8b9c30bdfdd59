// `srl batch DIR|FILE...`: regenerate every result of a set of experiments, executing only
// the jobs whose inputs changed (docs/batch.md).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "cli/progress.h"
#include "lang/frontend.h"
#include "runtime/batch/dry_run.h"
#include "runtime/batch/runner.h"
#include "runtime/batch/shard.h"

namespace srl::cli {
namespace {

namespace fs = std::filesystem;
namespace batch = runtime::batch;

// The experiment files named by the arguments: folders give their *.srl files (not
// recursive) that declare an experiment. A file that declares none is an include whose
// syntax must still be sound (ParsesCleanly), or a broken experiment file would be skipped
// silently. A file of a folder that links to outside it is not read. False on a missing
// path, an unparsable file or such a link.
bool ExperimentFiles(const std::vector<std::string>& arguments, std::vector<std::string>* files,
                     std::ostream& err) {
  bool ok = true;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    if (!fs::is_directory(argument, ec)) {
      files->push_back(argument);
      continue;
    }
    std::vector<std::string> found;
    const fs::path folder = fs::canonical(argument, ec);
    for (const fs::directory_entry& entry : fs::directory_iterator(argument, ec)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".srl") continue;
      // A shared folder must not read files elsewhere through a symbolic link, as an
      // include may not (docs/language.md).
      std::error_code resolve_error;
      const fs::path target = fs::canonical(entry.path(), resolve_error);
      if (resolve_error || !lang::IsInside(target, folder)) {
        err << "srl batch: error: '" << entry.path().string() << "' is a symbolic link to outside '"
            << argument << "'; not read\n";
        ok = false;
        continue;
      }
      found.push_back(entry.path().string());
    }
    std::sort(found.begin(), found.end());
    for (const std::string& path : found) {
      if (lang::DeclaresExperiment(path))
        files->push_back(path);
      else if (!ParsesCleanly(path, "srl batch", err))
        ok = false;
    }
  }
  return ok;
}

struct LoadedExperiments {
  std::vector<std::unique_ptr<lang::SourceSet>> sources;
  std::vector<lang::CheckedExperiment> experiments;
};

// `--quick`: every experiment cut to one seed and one update with a small evaluation, to
// see the whole batch (runs, tables, figures, index) work in minutes. Its numbers are not
// results.
std::vector<std::string> QuickProfile() {
  return {"experiment.seeds=1", "experiment.iterations=1", "evaluate.rollouts=10"};
}

// Loads and checks every file; false when any has an error (all are reported).
bool LoadAll(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
             const lang::IncludeOptions& includes, LoadedExperiments& loaded, std::ostream& err) {
  bool ok = true;
  loaded.experiments.reserve(files.size());
  for (const std::string& path : files) {
    loaded.sources.push_back(std::make_unique<lang::SourceSet>());
    LoadResult result = LoadAndCompile(path, overrides, includes, *loaded.sources.back(), err);
    if (result.experiment)
      loaded.experiments.push_back(std::move(*result.experiment));
    else
      ok = false;
  }
  return ok;
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("srl") : self.string();
}

// Progress on standard error: one rewritten line on a terminal (jobs done of total, the
// running runs with their iteration, ETA), one line per finished job otherwise.
class BatchProgress : public batch::BatchObserver {
 public:
  BatchProgress(const batch::BatchPlan& plan, std::ostream& err, ProgressPrinter::Mode mode)
      : plan_(plan), err_(err), mode_(mode) {}

  void OnPlan(const std::vector<int>& to_execute, const std::map<int, int>& copies) override {
    total_ = static_cast<int>(to_execute.size());
    copies_ = copies;
    for (int j : to_execute)
      if (plan_.jobs[j].kind == batch::JobKind::kRun && !copies_.count(j)) ++runs_left_;
    if (mode_ == ProgressPrinter::Mode::kLines)
      err_ << "srl batch: " << total_ << " of " << plan_.jobs.size() << " jobs to execute\n";
  }
  void OnJobEnd(int job, bool ok, const std::string& message) override;
  void OnWarning(int job, const std::string& message) override;
  void OnTick(const std::vector<batch::RunningRun>& running) override;
  void Finish() {
    if (line_open_) err_ << "\n";
    line_open_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string Eta() const;

  const batch::BatchPlan& plan_;
  std::ostream& err_;
  ProgressPrinter::Mode mode_;
  std::map<int, int> copies_;  // copy -> source; copies are instant, left out of the ETA
  int total_ = 0, done_ = 0, runs_left_ = 0, runs_done_ = 0;
  Clock::time_point started_ = Clock::now(), last_draw_;
  bool line_open_ = false;
};

void BatchProgress::OnJobEnd(int job, bool ok, const std::string& message) {
  ++done_;
  const batch::Job& j = plan_.jobs[job];
  const bool copy = copies_.count(job) > 0;
  if (j.kind == batch::JobKind::kRun && !copy) ++runs_done_, --runs_left_;
  if (mode_ == ProgressPrinter::Mode::kQuiet) return;
  if (mode_ == ProgressPrinter::Mode::kLines || !ok) {
    if (line_open_) err_ << "\r\033[K";
    line_open_ = false;
    const std::string done = copy ? " copied from " + plan_.jobs[copies_.at(job)].name : " done";
    // What the system stopped ("not done: ...", "not written: ...") is no failure of the job.
    const bool stopped =
        message.rfind("not done: ", 0) == 0 || message.rfind("not written: ", 0) == 0;
    err_ << "[" << done_ << "/" << total_ << "] " << batch::JobKindName(j.kind) << " " << j.name
         << (ok ? done : (stopped ? " " : " FAILED: ") + message) << "\n";
  }
}

void BatchProgress::OnWarning(int job, const std::string& message) {
  // Even with --quiet: a damaged file is news, though no failure.
  if (line_open_) err_ << "\r\033[K";
  line_open_ = false;
  err_ << "srl batch: warning: " << batch::JobKindName(plan_.jobs[job].kind) << " "
       << plan_.jobs[job].name << ": " << message << "\n";
}

std::string BatchProgress::Eta() const {
  if (runs_done_ == 0 || runs_left_ == 0) return "?";
  const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
  // Wall time per finished run already reflects -j: N workers finish N runs at a time.
  return FormatDuration(elapsed / runs_done_ * runs_left_);
}

void BatchProgress::OnTick(const std::vector<batch::RunningRun>& running) {
  if (mode_ != ProgressPrinter::Mode::kTerminal) return;
  const Clock::time_point now = Clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  std::ostringstream line;
  line << "[" << done_ << "/" << total_ << "]";
  for (const batch::RunningRun& run : running) {
    const batch::Job& job = plan_.jobs[run.job];
    line << "  " << job.name << " " << UpdatesRecorded(job.outputs.front()) << "/"
         << job.run->iterations;
  }
  line << "  ETA " << Eta();
  std::string text = line.str();
  if (text.size() > 160) text = text.substr(0, 157) + "...";
  err_ << "\r\033[K" << text << std::flush;
  line_open_ = true;
}

extern "C" void OnBatchSignal(int signal) { batch::RequestStop(signal); }

// Signals stop the batch gracefully while it runs; the previous handlers come back after.
class StopOnSignals {
 public:
  StopOnSignals() {
    struct sigaction action = {};
    action.sa_handler = OnBatchSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

// Which run jobs this invocation may execute; false with a message on a bad --shard.
bool SelectRuns(const batch::BatchPlan& plan, const ParsedFlags& flags,
                batch::BatchOptions& options, std::string* error) {
  const std::vector<std::string> only = flags.Values("only");
  if (const auto shard_text = flags.Value("shard")) {
    std::optional<batch::Shard> shard = *shard_text == "auto"
                                            ? batch::ShardFromEnvironment(std::getenv, error)
                                            : batch::ParseShard(*shard_text, error);
    if (!shard) return false;
    options.selected_runs = batch::ShardRunJobs(plan, shard->index, shard->count);
  } else {
    options.selected_runs = plan.RunJobs();
  }
  if (!only.empty()) {
    std::erase_if(options.selected_runs, [&](int j) {
      return std::none_of(only.begin(), only.end(), [&](const std::string& text) {
        return plan.jobs[j].name.find(text) != std::string::npos;
      });
    });
  }
  options.aggregate = !flags.Has("shard") && only.empty();
  if (flags.Has("no-runs")) {
    if (flags.Has("shard") || !only.empty()) {
      *error = "--no-runs executes no run; it cannot be combined with --shard or --only";
      return false;
    }
    options.selected_runs.clear();
  }
  return true;
}

std::vector<std::string> EmitArguments(const std::vector<std::string>& positional,
                                       const std::vector<std::string>& include_dirs,
                                       const std::string& out, bool quick) {
  std::vector<std::string> arguments = positional;
  for (const std::string& dir : include_dirs) arguments.insert(arguments.end(), {"--include-dir", dir});
  if (quick) arguments.push_back("--quick");
  arguments.insert(arguments.end(), {"--out", out});
  return arguments;
}

int Execute(const batch::BatchPlan& plan, const batch::BatchOptions& options,
            const ParsedFlags& flags, const Invocation& in) {
  const ProgressPrinter::Mode mode = flags.Has("quiet")   ? ProgressPrinter::Mode::kQuiet
                                     : in.err_is_terminal ? ProgressPrinter::Mode::kTerminal
                                                          : ProgressPrinter::Mode::kLines;
  BatchProgress progress(plan, in.err, mode);
  batch::ReportRenderer renderer;
  batch::BatchSummary summary;
  {
    const StopOnSignals stop_on_signals;
    summary = batch::ExecuteBatch(plan, options, renderer, progress);
  }
  progress.Finish();
  if (summary.stop_signal != 0) {
    in.err << "srl batch: interrupted; " << summary.executed
           << " jobs started, finished results are kept and the next batch resumes\n";
    return kExitInterrupted;
  }
  if (mode != ProgressPrinter::Mode::kQuiet) {
    in.err << "srl batch: " << summary.executed << " jobs executed, " << summary.skipped
           << (flags.Has("no-runs") ? " runs not executed (--no-runs)\n" : " up to date\n");
  }
  for (const std::string& failure : summary.failures)
    in.err << "srl batch: error: " << failure << "\n";
  for (const std::string& fault : summary.faults) in.err << "srl batch: error: " << fault << "\n";
  if (!summary.faults.empty()) {
    // Not results: a shard must not pass for done either.
    in.err << "srl batch: " << summary.faults.size()
           << (summary.faults.size() == 1 ? " job was" : " jobs were")
           << " stopped by the system, not by the runs (nothing is recorded as failed); run "
              "srl batch again once the cause is fixed\n";
    return kExitEnvironmentFault;
  }
  if (!summary.failures.empty() && !flags.Has("shard")) return kExitRunFailed;
  return kExitOk;
}

}  // namespace

int RunBatch(const Invocation& in, const ParsedFlags& flags) {
  std::string error;
  batch::BatchOptions options;
  options.worker = SelfPath();
  options.retry_failed = flags.Has("retry-failed");
  const std::optional<long> parallel = ParseCount(flags.Value("jobs").value_or("1"));
  const std::optional<std::string> emit = flags.Value("emit");
  if (!parallel || *parallel < 1 || (emit && *emit != "slurm")) {
    in.err << "srl batch: error: "
           << (emit && *emit != "slurm" ? "--emit knows only 'slurm'"
                                        : "-j expects a positive number")
           << "\n";
    return kExitBadInput;
  }
  options.parallel = static_cast<int>(*parallel);
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "batch", &includes, in.err)) return kExitBadInput;
  // Absolute, so a worker or a Slurm task started elsewhere reads the same folders.
  for (const std::string& dir : includes.include_dirs)
    options.include_dirs.push_back(fs::absolute(dir).lexically_normal().string());
  std::vector<std::string> files;
  LoadedExperiments loaded;
  if (flags.Has("quick")) options.overrides = QuickProfile();
  if (!ExperimentFiles(flags.positional, &files, in.err) ||
      !LoadAll(files, options.overrides, includes, loaded, in.err))
    return kExitBadInput;
  if (files.empty()) {
    in.err << "srl batch: error: no experiment file found\n";
    return kExitBadInput;
  }
  const std::string out =
      flags.Value("out").value_or(flags.Has("quick") ? "results-quick" : "results");
  std::vector<const lang::CheckedExperiment*> experiments;
  for (const lang::CheckedExperiment& experiment : loaded.experiments)
    experiments.push_back(&experiment);
  batch::BatchPlan plan;
  try {
    plan = batch::MakePlan(experiments, out);
  } catch (const std::invalid_argument& e) {
    in.err << "srl batch: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!SelectRuns(plan, flags, options, &error)) {
    in.err << "srl batch: error: " << error << "\n";
    return kExitBadInput;
  }
  if (emit) {
    // One task per run that is computed: copies of identical runs are made by the aggregation.
    const int tasks = std::max<int>(1, static_cast<int>(batch::ShardRunJobs(plan, 1, 1).size()));
    const std::vector<std::string> arguments =
        EmitArguments(flags.positional, options.include_dirs, out, flags.Has("quick"));
    in.out << batch::SlurmScript({SelfPath(), arguments, out, tasks});
    return kExitOk;
  }
  if (flags.Has("dry-run")) {
    in.out << batch::DryRunText(plan, options);
    return kExitOk;
  }
  return Execute(plan, options, flags, in);
}

}  // namespace srl::cli
