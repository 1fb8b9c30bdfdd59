// The job graph without workers: run folders are written by the test as finished runs leave
// them, tables and figures go through a recording renderer.
#include "runtime/batch/runner.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include "runtime/batch/dry_run.h"
#include "runtime/report/goal_record.h"
#include "runtime/run/run_outputs.h"
#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;
using testing::ScratchTest;
using testing::TwoVariantExperiment;
using testing::WriteCompletedRun;

// Records what it is asked to draw and writes placeholder outputs.
class RecordingRenderer : public Renderer {
 public:
  void Table(const lang::CheckedExperiment&, const lang::ComponentSpec& table,
             const std::vector<SummaryRow>& rows, const std::string& stem) override {
    calls.push_back("table " + table.name);
    table_rows = rows;
    for (const char* extension : {".md", ".csv", ".tex"})
      WriteFileAtomically(stem + extension, "t");
  }
  void GoalTable(const lang::CheckedExperiment&, const lang::ComponentSpec& table,
                 const std::vector<GoalRow>& rows, const GoalCriterion&,
                 const std::string& stem) override {
    calls.push_back("goal " + table.name);
    goal_rows = rows;
    for (const char* extension : {".md", ".csv", ".tex"})
      WriteFileAtomically(stem + extension, "g");
  }
  void Curves(const lang::ComponentSpec& figure, const std::vector<GroupCurves>& groups,
              const std::string& stem) override {
    if (fail_figures) throw std::runtime_error("cannot draw");
    if (full_disk) throw FileError(ENOSPC, "write", stem + ".svg");
    calls.push_back("curves " + figure.name);
    curve_groups = groups;
    for (const char* extension : {".svg", ".png"}) WriteFileAtomically(stem + extension, "f");
  }
  void Latent(const lang::ComponentSpec& figure, const std::string& latent_csv,
              const std::string& stem) override {
    calls.push_back("latent " + figure.name + " " + latent_csv);
    for (const char* extension : {".svg", ".png"}) WriteFileAtomically(stem + extension, "l");
  }
  void Diagnostics(const lang::ComponentSpec& figure, const std::vector<DiagnosticsRun>& runs,
                   const std::string& stem) override {
    calls.push_back("diagnostics " + figure.name);
    diagnostics_runs = runs;
    for (const char* extension : {".svg", ".png"}) WriteFileAtomically(stem + extension, "d");
  }

  std::vector<std::string> calls;
  std::vector<SummaryRow> table_rows;
  std::vector<GoalRow> goal_rows;
  std::vector<GroupCurves> curve_groups;
  std::vector<DiagnosticsRun> diagnostics_runs;
  bool fail_figures = false;
  bool full_disk = false;
};

class CountingObserver : public BatchObserver {
 public:
  void OnJobStart(int job) override { started.push_back(job); }
  void OnWarning(int job, const std::string& message) override {
    warnings.push_back(std::to_string(job) + ": " + message);
  }
  std::vector<int> started;
  std::vector<std::string> warnings;
};

class RunnerTest : public ScratchTest {
 protected:
  BatchPlan MakeTestPlan(const std::string& extra) {
    const auto& e = Load("a.srl", TwoVariantExperiment("r", 2, extra));
    BatchPlan plan = MakePlan({&e}, (scratch_ / "out").string());
    options_.worker = "/nonexistent/srl";  // no run may be started by these tests
    options_.selected_runs = plan.RunJobs();
    return plan;
  }
  void WriteAllRuns(const BatchPlan& plan) {
    for (int j : plan.RunJobs())
      WriteCompletedRun(*plan.jobs[j].run, plan.jobs[j].outputs.front(), 10.0 * j);
  }
  BatchSummary Execute(const BatchPlan& plan) {
    observer_.started.clear();
    return ExecuteBatch(plan, options_, renderer_, observer_);
  }

  BatchOptions options_;
  RecordingRenderer renderer_;
  CountingObserver observer_;
};

TEST_F(RunnerTest, FreshRunsAreAggregatedOnceThenNothingExecutes) {
  const BatchPlan plan = MakeTestPlan("figure c {\n  kind = curves\n}\n");
  WriteAllRuns(plan);
  BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(summary.executed, 3);  // table, figure, index
  EXPECT_EQ(renderer_.calls, (std::vector<std::string>{"table results", "curves c"}));
  ASSERT_EQ(renderer_.curve_groups.size(), 2u);
  EXPECT_EQ(renderer_.curve_groups[0].label, "a");
  EXPECT_EQ(renderer_.curve_groups[0].runs.size(), 2u);
  EXPECT_EQ(renderer_.curve_groups[1].runs[1].back().eval_reward, 32.0);  // job 3, offset 30
  EXPECT_TRUE(fs::exists(scratch_ / "out" / "README.md"));
  renderer_.calls.clear();
  summary = Execute(plan);
  EXPECT_EQ(summary.executed, 0);
  EXPECT_EQ(summary.skipped, 7);
  EXPECT_TRUE(renderer_.calls.empty());
}

TEST_F(RunnerTest, GoalTableReadsFinalPolicyRecordsAndRedrawsWhenOneAppears) {
  const BatchPlan plan =
      MakeTestPlan("table g {\n  kind = goal\n  within = 2 deg\n  min_steps = 3\n}\n");
  WriteAllRuns(plan);
  // Only the first run of variant a has a record: 3 long roll-outs, 2 end within 2 deg.
  const std::vector<GoalRolloutRecord> record = {{0, 5, "reset", 180, 1.5, 1.0, -2},
                                                 {1, 4, "reset", 180, 2.5, 1.9, -2},
                                                 {2, 3, "step_limit", 180, 0.5, 0.5, -2},
                                                 {3, 2, "reset", 180, 9.0, 9.0, -2}};
  const std::string first = FinalPolicyFile(plan.jobs[0]);
  WriteFileAtomically(first, GoalCsv(record));
  Execute(plan);
  EXPECT_EQ(renderer_.calls, (std::vector<std::string>{"goal g"}));
  ASSERT_EQ(renderer_.goal_rows.size(), 2u);
  const GoalRow& a = renderer_.goal_rows[0];
  EXPECT_EQ(a.group, "r/a");
  EXPECT_EQ(a.counted, 1);
  EXPECT_EQ(a.without_record, 1);
  EXPECT_EQ(a.rollouts, 3);
  EXPECT_NEAR(a.ended_mean, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.reached_mean, 100.0);
  EXPECT_EQ(renderer_.goal_rows[1].without_record, 2);
  // Unchanged: nothing to do. A record appearing in another run redraws the table.
  renderer_.calls.clear();
  EXPECT_EQ(Execute(plan).executed, 0);
  WriteFileAtomically(FinalPolicyFile(plan.jobs[2]), GoalCsv(record));
  Execute(plan);
  EXPECT_EQ(renderer_.calls, (std::vector<std::string>{"goal g"}));
  EXPECT_EQ(renderer_.goal_rows[1].counted, 1);
}

TEST_F(RunnerTest, DamagedFinalPolicyRecordFailsTheGoalTable) {
  const BatchPlan plan = MakeTestPlan("table g {\n  kind = goal\n}\n");
  WriteAllRuns(plan);
  WriteFileAtomically(FinalPolicyFile(plan.jobs[0]), "rollout,steps\n1,2\n");
  const BatchSummary summary = Execute(plan);
  ASSERT_EQ(summary.failures.size(), 1u);
  EXPECT_NE(summary.failures[0].find("final_policy.csv: line 1: expected the header"),
            std::string::npos)
      << summary.failures[0];
}

TEST_F(RunnerTest, FailedRunIsCountedInTablesAndReportedNotRerun) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  Manifest manifest = testing::CompletedManifest(*plan.jobs[1].run);
  manifest.status = RunStatus::kFailed;
  manifest.failure = RunFailure{"learn.dual", "diverged", 1};
  WriteFileAtomically(plan.jobs[1].outputs.front() + "/manifest.json", ManifestJson(manifest));
  const BatchSummary summary = Execute(plan);
  ASSERT_EQ(summary.failures.size(), 1u);
  EXPECT_EQ(summary.failures[0], "r/a/seed-1: failed in learn.dual at iteration 1: diverged");
  ASSERT_EQ(renderer_.table_rows.size(), 2u);
  EXPECT_EQ(renderer_.table_rows[0].runs, 2);
  EXPECT_EQ(renderer_.table_rows[0].failed, 1);
  EXPECT_EQ(renderer_.table_rows[1].failed, 0);
  for (int j : observer_.started) EXPECT_NE(plan.jobs[j].kind, JobKind::kRun);
}

TEST_F(RunnerTest, FailedRunsCurvesUpToTheirFailureGoToFiguresNotTables) {
  const BatchPlan plan = MakeTestPlan("figure c {\n  kind = curves\n}\n");
  WriteAllRuns(plan);
  Manifest manifest = testing::CompletedManifest(*plan.jobs[1].run);
  manifest.status = RunStatus::kFailed;
  manifest.failure = RunFailure{"learn.dual", "degenerate", 1};
  WriteFileAtomically(plan.jobs[1].outputs.front() + "/manifest.json", ManifestJson(manifest));
  Execute(plan);
  ASSERT_FALSE(renderer_.curve_groups.empty());
  const GroupCurves& group = renderer_.curve_groups[0];
  EXPECT_EQ(group.failed, 1);
  EXPECT_EQ(group.runs.size(), 1u);
  ASSERT_EQ(group.failed_runs.size(), 1u);  // its curve.csv up to the failure
  EXPECT_EQ(renderer_.table_rows[0].failed, 1);
}

TEST_F(RunnerTest, ChangedRunInputMakesItsAggregatesStale) {
  const BatchPlan plan = MakeTestPlan("figure c {\n  kind = curves\n}\n");
  WriteAllRuns(plan);
  Execute(plan);
  // Another result for one run (as if it were rerun and failed): every aggregate reading it,
  // and the index, execute again.
  Manifest manifest = testing::CompletedManifest(*plan.jobs[2].run);
  manifest.status = RunStatus::kFailed;
  WriteFileAtomically(plan.jobs[2].outputs.front() + "/manifest.json", ManifestJson(manifest));
  Execute(plan);
  EXPECT_EQ(observer_.started, (std::vector<int>{4, 5, 6}));
}

TEST_F(RunnerTest, FigureThatCannotBeDrawnFailsAloneAndStaysStale) {
  const BatchPlan plan = MakeTestPlan("figure c {\n  kind = curves\n}\n");
  WriteAllRuns(plan);
  renderer_.fail_figures = true;
  BatchSummary summary = Execute(plan);
  EXPECT_EQ(summary.failures, (std::vector<std::string>{"r/c: cannot draw"}));
  EXPECT_FALSE(fs::exists(KeyFile(plan, plan.jobs[5])));
  EXPECT_TRUE(fs::exists(KeyFile(plan, plan.jobs[4])));
  renderer_.fail_figures = false;
  summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(observer_.started, (std::vector<int>{5}));
}

TEST_F(RunnerTest, FigureTheSystemCannotWriteIsAFaultNotAFailure) {
  const BatchPlan plan = MakeTestPlan("figure c {\n  kind = curves\n}\n");
  WriteAllRuns(plan);
  renderer_.full_disk = true;
  BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  const std::string stem = (scratch_ / "out/r/c").string();
  EXPECT_EQ(summary.faults, (std::vector<std::string>{"r/c: not written: cannot write '" + stem +
                                                      ".svg': No space left on device"}));
  EXPECT_FALSE(fs::exists(KeyFile(plan, plan.jobs[5])));
  renderer_.full_disk = false;
  summary = Execute(plan);
  EXPECT_TRUE(summary.faults.empty());
  EXPECT_EQ(observer_.started, (std::vector<int>{5}));
}

// A batch killed inside a table write (its temporary made, not yet renamed) leaves the
// temporary; the next batch removes it before it writes the experiment's outputs.
TEST_F(RunnerTest, TemporaryOfABatchKilledInsideATableWriteIsRemovedByTheNextBatch) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  const fs::path folder = scratch_ / "out" / "r";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The writer's side of WriteFileAtomically up to its rename, then the kill.
    class KilledInTable : public RecordingRenderer {
      void Table(const lang::CheckedExperiment&, const lang::ComponentSpec&,
                 const std::vector<SummaryRow>&, const std::string& stem) override {
        const fs::path target(stem + ".md");
        WriteFileAtomically((target.parent_path() / ("." + target.filename().string() +
                                                     ".tmp." + std::to_string(getpid())))
                                .string(),
                            "half a tab");
        raise(SIGKILL);
      }
    } renderer;
    CountingObserver observer;
    ExecuteBatch(plan, options_, renderer, observer);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const fs::path leftover = folder / (".results.md.tmp." + std::to_string(child));
  ASSERT_TRUE(fs::exists(leftover));
  const BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_FALSE(fs::exists(leftover));
  EXPECT_TRUE(fs::exists(folder / "results.md"));
  for (const auto& entry : fs::recursive_directory_iterator(scratch_ / "out"))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

// A second batch on the same folder while one aggregates leaves the first one's temporaries.
TEST_F(RunnerTest, TemporariesAreLeftWhileAnotherBatchAggregates) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  const fs::path live = scratch_ / "out" / "r" / ".results.md.tmp.1";
  WriteFileAtomically(live.string(), "another batch's");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t holder = fork();  // flock is per open file: the holder must be another process
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    const int fd = open((scratch_ / "out" / "aggregate.lock").c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0 || flock(fd, LOCK_EX) != 0) _exit(1);
    if (write(ready[1], "x", 1) != 1) _exit(1);
    pause();
    _exit(0);
  }
  close(ready[1]);
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);  // the holder has the lock
  close(ready[0]);
  Execute(plan);
  EXPECT_TRUE(fs::exists(live));
  kill(holder, SIGKILL);
  waitpid(holder, nullptr, 0);
  Execute(plan);
  EXPECT_FALSE(fs::exists(live));
}

TEST_F(RunnerTest, DamagedRunFolderIsNotTrustedAndSaidSo) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  // A completed run whose manifest knows its curve's bytes; the file was altered since.
  const std::string folder = plan.jobs[1].outputs.front();
  Manifest manifest = testing::CompletedManifest(*plan.jobs[1].run);
  const std::string curve = ReadFile(folder + "/curve.csv");
  manifest.checksums = {{"curve.csv", FileChecksum(curve)}};
  WriteFileAtomically(folder + "/manifest.json", ManifestJson(manifest));
  EXPECT_EQ(RunJobState(*plan.jobs[1].run, folder).freshness, Freshness::kFresh);
  std::string altered = curve;
  altered[altered.size() - 2] = altered[altered.size() - 2] == '1' ? '2' : '1';
  WriteFileAtomically(folder + "/curve.csv", altered);
  const JobState state = RunJobState(*plan.jobs[1].run, folder);
  EXPECT_EQ(state.freshness, Freshness::kStale);
  EXPECT_TRUE(state.damaged);
  const std::string reason = "corrupt curve.csv: checksum mismatch (manifest.json records " +
                             FileChecksum(curve) + ", the file has " + FileChecksum(altered) + ")";
  EXPECT_EQ(state.reason, reason);
  const BatchSummary summary = Execute(plan);
  EXPECT_EQ(observer_.warnings,
            (std::vector<std::string>{"1: " + reason + "; not trusted, made again"}));
  EXPECT_EQ(summary.warnings,
            (std::vector<std::string>{"r/a/seed-1: " + reason + "; not trusted, made again"}));
}

// Workers that stand in for srl: shell scripts that end as the system may end a real one.
// Once seeds of a configuration have run, their recorded wall time estimates the others.
TEST_F(RunnerTest, DryRunEstimatesFromTheRecordedRunsOfTheSameConfiguration) {
  const auto& e = Load("a.srl", TwoVariantExperiment("est", 3));
  const BatchPlan plan = MakePlan({&e}, (scratch_ / "out").string());
  options_.selected_runs = plan.RunJobs();
  for (const auto& [k, seconds] : {std::pair{0, 100.0}, std::pair{1, 140.0}}) {
    const Job& job = plan.jobs[k];
    WriteCompletedRun(*job.run, job.outputs.front());
    Manifest manifest = testing::CompletedManifest(*job.run);
    manifest.wall_seconds = seconds;
    WriteFileAtomically(job.outputs.front() + "/manifest.json", ManifestJson(manifest));
  }
  const std::string text = DryRunText(plan, options_);
  EXPECT_NE(text.find("* run est/a/seed-2  missing  ~2m00s (median of 2 recorded runs)\n"),
            std::string::npos)
      << text;
  // Variant b has no record: the model's estimate, without a note.
  const size_t b = text.find("* run est/b/seed-0  missing  ~");
  ASSERT_NE(b, std::string::npos) << text;
  EXPECT_EQ(text.substr(b, text.find('\n', b) - b).find("median"), std::string::npos) << text;
}

class WorkerFaultTest : public RunnerTest {
 protected:
  // A worker running `body` with $fd the report's file descriptor.
  void UseWorker(const std::string& body) {
    const std::string path = (scratch_ / "worker.sh").string();
    WriteFileAtomically(path,
                        "#!/bin/sh\n"
                        "while [ $# -gt 0 ]; do [ \"$1\" = --status-fd ] && fd=$2; shift; done\n" +
                            body + "\n");
    fs::permissions(path, fs::perms::owner_all);
    options_.worker = path;
  }
  BatchPlan OneRunPlan() {
    BatchPlan plan = MakeTestPlan("");
    options_.selected_runs = {0};
    return plan;
  }
};

TEST_F(WorkerFaultTest, WorkerThatCannotWriteIsReportedWithTheFileAndTheReason) {
  const BatchPlan plan = OneRunPlan();
  UseWorker(
      "eval \"echo \\\"fault: cannot write 'out/curve.csv': No space left on device\\\" >&$fd\"\n"
      "exit 4");
  const BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(summary.faults,
            (std::vector<std::string>{
                "r/a/seed-0: not done: cannot write 'out/curve.csv': No space left on device"}));
  // Nothing is recorded: the run is still to be done, with no flag.
  EXPECT_EQ(RunJobState(*plan.jobs[0].run, plan.jobs[0].outputs.front()).freshness,
            Freshness::kMissing);
  EXPECT_TRUE(WillExecute(plan, 0, PredictStates(plan, options_), options_));
}

TEST_F(WorkerFaultTest, WorkerKilledByASignalIsNotDone) {
  const BatchPlan plan = OneRunPlan();
  // A writer killed before its rename left a temporary: it goes before the next worker.
  const std::string leftover = plan.jobs[0].outputs.front() + "/.checkpoint.bin.tmp.4242";
  WriteFileAtomically(leftover, "half");
  UseWorker("kill -9 $$");
  const BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(summary.faults,
            (std::vector<std::string>{"r/a/seed-0: not done: worker killed by signal 9 (Killed)"}));
  EXPECT_FALSE(fs::exists(leftover));
  EXPECT_TRUE(fs::exists(plan.jobs[0].outputs.front() + "/log.txt"));
}

TEST_F(WorkerFaultTest, WorkerThatCannotStartSaysWhy) {
  const BatchPlan plan = OneRunPlan();
  options_.worker = (scratch_ / "no-such-srl").string();
  BatchSummary summary = Execute(plan);
  EXPECT_EQ(summary.faults,
            (std::vector<std::string>{"r/a/seed-0: not done: worker could not start: cannot "
                                      "execute '" +
                                      options_.worker + "': No such file or directory"}));
  // Its log has the header: the start was attempted.
  const std::string log = ReadFile(plan.jobs[0].outputs.front() + "/log.txt");
  EXPECT_EQ(log.rfind("== ", 0), 0u) << log;
  // A worker that ends otherwise (a bug) is neither done nor stopped by the system.
  UseWorker("exit 3");
  summary = Execute(plan);
  EXPECT_TRUE(summary.faults.empty());
  ASSERT_EQ(summary.failures.size(), 1u);
  EXPECT_EQ(summary.failures[0].rfind("r/a/seed-0: worker ended with exit code 3, see ", 0), 0u)
      << summary.failures[0];
}

TEST_F(RunnerTest, DiagnosticsFigureReadsItsSeedsAndRedrawsOnlyWhenOneChanges) {
  // Jobs: runs r/a/seed-0, r/a/seed-1, r/b/seed-0, r/b/seed-1, table 4, figure 5, index 6.
  const BatchPlan plan =
      MakeTestPlan("figure d {\n  kind = diagnostics\n  diagnostics_of = b\n  seeds = [1]\n}\n");
  ASSERT_EQ(plan.jobs[5].inputs, (std::vector<int>{3}));
  WriteAllRuns(plan);
  Execute(plan);
  EXPECT_EQ(renderer_.calls, (std::vector<std::string>{"table results", "diagnostics d"}));
  ASSERT_EQ(renderer_.diagnostics_runs.size(), 1u);
  EXPECT_EQ(renderer_.diagnostics_runs[0].label, "seed 1");
  ASSERT_EQ(renderer_.diagnostics_runs[0].records.size(), 3u);
  EXPECT_EQ(renderer_.diagnostics_runs[0].records.back().eval_reward, 32.0);  // offset 30
  // Another seed of b changes: the figure does not read it.
  Manifest manifest = testing::CompletedManifest(*plan.jobs[2].run);
  manifest.status = RunStatus::kFailed;
  WriteFileAtomically(plan.jobs[2].outputs.front() + "/manifest.json", ManifestJson(manifest));
  Execute(plan);
  EXPECT_EQ(observer_.started, (std::vector<int>{4, 6}));
  // Its own run fails: redrawn, the failed run up to where it got.
  manifest = testing::CompletedManifest(*plan.jobs[3].run);
  manifest.status = RunStatus::kFailed;
  manifest.failure = RunFailure{"learn.dual", "degenerate", 2};
  WriteFileAtomically(plan.jobs[3].outputs.front() + "/manifest.json", ManifestJson(manifest));
  Execute(plan);
  EXPECT_EQ(observer_.started, (std::vector<int>{4, 5, 6}));
  ASSERT_EQ(renderer_.diagnostics_runs.size(), 1u);
  EXPECT_EQ(renderer_.diagnostics_runs[0].label, "seed 1 (failed after 2 updates)");
  EXPECT_EQ(renderer_.diagnostics_runs[0].records.size(), 3u);
}

TEST_F(RunnerTest, DiagnosticsFigureNamesSeedsNotRunYet) {
  const BatchPlan plan =
      MakeTestPlan("figure d {\n  kind = diagnostics\n  diagnostics_of = a\n}\n");
  WriteCompletedRun(*plan.jobs[1].run, plan.jobs[1].outputs.front(), 10.0);
  options_.selected_runs.clear();  // --no-runs
  Execute(plan);
  ASSERT_EQ(renderer_.diagnostics_runs.size(), 2u);
  EXPECT_EQ(renderer_.diagnostics_runs[0].label, "seed 0 (not run yet)");
  EXPECT_TRUE(renderer_.diagnostics_runs[0].records.empty());
  EXPECT_EQ(renderer_.diagnostics_runs[1].label, "seed 1");
  EXPECT_EQ(renderer_.diagnostics_runs[1].records.size(), 3u);
}

TEST_F(RunnerTest, LatentFigureReadsTheRunsLatentCsv) {
  const BatchPlan plan = MakeTestPlan("figure z {\n  kind = latent\n  latent_of = b\n}\n");
  WriteAllRuns(plan);
  WriteFileAtomically(plan.jobs[2].outputs.front() + "/latent.csv", "z1\n0.5\n");
  const BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(renderer_.calls.back(), "latent z z1\n0.5\n");
}

TEST_F(RunnerTest, ShardsNeverAggregate) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  options_.aggregate = false;
  options_.selected_runs = ShardRunJobs(plan, 1, 2);
  const BatchSummary summary = Execute(plan);
  EXPECT_EQ(summary.executed, 0);
  EXPECT_TRUE(renderer_.calls.empty());
  EXPECT_FALSE(fs::exists(scratch_ / "out" / "README.md"));
}

TEST_F(RunnerTest, StopRequestLaunchesNothingAndMakesNoTable) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  RequestStop(SIGTERM);
  const BatchSummary summary = Execute(plan);
  ResetStop();
  EXPECT_EQ(summary.stop_signal, SIGTERM);
  EXPECT_EQ(summary.executed, 0);
  EXPECT_TRUE(renderer_.calls.empty());
  EXPECT_EQ(StopSignal(), 0);
}

TEST_F(RunnerTest, PredictionMarksRunsToExecuteAndTheirAggregates) {
  const BatchPlan plan = MakeTestPlan("");
  WriteAllRuns(plan);
  Execute(plan);
  fs::remove(plan.jobs[3].outputs.front() + "/manifest.json");
  const std::vector<JobState> states = PredictStates(plan, options_);
  EXPECT_EQ(states[3].freshness, Freshness::kMissing);
  EXPECT_EQ(states[0].freshness, Freshness::kFresh);
  // The run will be completed anew with the same key: its table stands (runs are
  // deterministic); a failure would change the key.
  EXPECT_EQ(states[4].freshness, Freshness::kFresh);
  EXPECT_TRUE(WillExecute(plan, 3, states, options_));
  EXPECT_FALSE(WillExecute(plan, 0, states, options_));
}

// Experiments r and s with the same settings and seed: s's runs (jobs 4-7) are r's (0-3).
class CopyTest : public RunnerTest {
 protected:
  BatchPlan MakeTwinPlan() {
    const auto& r = Load("a.srl", TwoVariantExperiment("r", 2));
    const auto& s = Load("b.srl", TwoVariantExperiment("s", 2));
    BatchPlan plan = MakePlan({&r, &s}, (scratch_ / "out").string());
    options_.worker = "/nonexistent/srl";  // nothing may be computed
    options_.selected_runs = plan.RunJobs();
    return plan;
  }
  void WriteSources(const BatchPlan& plan) {
    for (int j = 0; j < 4; ++j)
      WriteCompletedRun(*plan.jobs[j].run, plan.jobs[j].outputs.front(), 10.0 * j);
  }
  static std::string Read(const Job& run, const char* file) {
    return ReadFile(run.outputs.front() + "/" + file);
  }
};

TEST_F(CopyTest, DoneRunIsCopiedIntoItsTwinWhichIsThenFresh) {
  const BatchPlan plan = MakeTwinPlan();
  WriteSources(plan);
  WriteFileAtomically(FinalPolicyFile(plan.jobs[1]), "record");
  // An older computation's leftovers in a copy's folder go; its log stays.
  WriteFileAtomically(plan.jobs[5].outputs.front() + "/encoder-3.weights", "old");
  WriteFileAtomically(plan.jobs[5].outputs.front() + "/log.txt", "== earlier\n");
  BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(summary.executed, 4 + 3);  // the copies, two tables, the index
  EXPECT_EQ(observer_.started, (std::vector<int>{4, 5, 6, 7, 8, 9, 10}));
  for (int j = 4; j < 8; ++j) {
    EXPECT_EQ(RunJobState(*plan.jobs[j].run, plan.jobs[j].outputs.front()).freshness,
              Freshness::kFresh);
    EXPECT_EQ(Read(plan.jobs[j], "curve.csv"), Read(plan.jobs[j - 4], "curve.csv"));
  }
  EXPECT_EQ(Read(plan.jobs[5], "final_policy.csv"), "record");
  EXPECT_FALSE(fs::exists(plan.jobs[5].outputs.front() + "/encoder-3.weights"));
  const std::string log = Read(plan.jobs[5], "log.txt");
  EXPECT_EQ(log.rfind("== earlier\n-- ", 0), 0u) << log;
  EXPECT_NE(log.find(" srl batch copied the results of r/a/seed-1 (same configuration and seed)"),
            std::string::npos);
  std::string error;
  const auto manifest = ParseManifestJson(Read(plan.jobs[5], "manifest.json"), &error);
  ASSERT_TRUE(manifest) << error;
  EXPECT_EQ(manifest->run_name, "s/a/seed-1");
  EXPECT_EQ(manifest->experiment, "s");
  EXPECT_EQ(manifest->experiment_file, (scratch_ / "b.srl").string());
  EXPECT_EQ(manifest->variant, "a");
  EXPECT_EQ(manifest->seed_index, 1);
  EXPECT_EQ(manifest->copied_from, "r/a/seed-1");
  ASSERT_EQ(renderer_.table_rows.size(), 2u);  // s's table, drawn last, from the copies
  EXPECT_EQ(renderer_.table_rows[1].runs, 2);
  EXPECT_EQ(renderer_.table_rows[1].failed, 0);
  summary = Execute(plan);
  EXPECT_EQ(summary.executed, 0);
}

TEST_F(CopyTest, FailedRunIsCopiedAsFailedAndBothAreReported) {
  const BatchPlan plan = MakeTwinPlan();
  WriteSources(plan);
  Manifest manifest = testing::CompletedManifest(*plan.jobs[1].run);
  manifest.status = RunStatus::kFailed;
  manifest.failure = RunFailure{"learn.dual", "diverged", 1};
  WriteFileAtomically(plan.jobs[1].outputs.front() + "/manifest.json", ManifestJson(manifest));
  BatchSummary summary = Execute(plan);
  EXPECT_EQ(summary.failures,
            (std::vector<std::string>{"r/a/seed-1: failed in learn.dual at iteration 1: diverged",
                                      "s/a/seed-1: failed in learn.dual at iteration 1: diverged"}));
  summary = Execute(plan);  // failed stays failed: nothing is copied again
  EXPECT_EQ(summary.executed, 0);
  EXPECT_EQ(summary.failures.size(), 2u);
}

TEST_F(CopyTest, ShardsCopyNothingAndAnyAggregatingBatchCopies) {
  const BatchPlan plan = MakeTwinPlan();
  WriteSources(plan);
  options_.aggregate = false;
  options_.selected_runs = ShardRunJobs(plan, 1, 1);
  EXPECT_EQ(options_.selected_runs, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(Execute(plan).executed, 0);
  EXPECT_FALSE(fs::exists(plan.jobs[4].outputs.front()));
  options_.aggregate = true;
  options_.selected_runs.clear();  // --no-runs: copying a done run computes nothing
  const BatchSummary summary = Execute(plan);
  EXPECT_EQ(summary.executed, 4 + 3);
  EXPECT_TRUE(summary.failures.empty());
}

TEST_F(CopyTest, FirstRunOfAKeyIsCopiedFromALaterTwinThatIsDone) {
  const BatchPlan plan = MakeTwinPlan();
  for (int j = 4; j < 8; ++j)  // s's runs were computed before r repeated them
    WriteCompletedRun(*plan.jobs[j].run, plan.jobs[j].outputs.front(), 10.0 * j);
  options_.aggregate = false;
  options_.selected_runs = ShardRunJobs(plan, 1, 1);  // a shard: r's runs only
  BatchSummary summary = Execute(plan);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(observer_.started, (std::vector<int>{0, 1, 2, 3}));  // copies, no worker
  for (int j = 0; j < 4; ++j)
    EXPECT_EQ(Read(plan.jobs[j], "curve.csv"), Read(plan.jobs[j + 4], "curve.csv"));
  std::string error;
  EXPECT_EQ(ParseManifestJson(Read(plan.jobs[2], "manifest.json"), &error)->copied_from,
            "s/b/seed-0");
  options_.aggregate = true;
  options_.selected_runs = plan.RunJobs();
  EXPECT_EQ(Execute(plan).executed, 3);  // the tables and the index
}

TEST_F(CopyTest, CopyOnlyOfASourceThatIsDoneOrComputedInTheSameBatch) {
  const BatchPlan plan = MakeTwinPlan();
  options_.aggregate = false;
  options_.selected_runs = {5};  // --only s/a/seed-1 while r/a/seed-1 is not done
  std::vector<JobState> states = PredictStates(plan, options_);
  EXPECT_EQ(CopySource(plan, 5, states, options_), -1);  // computed itself
  EXPECT_TRUE(WillExecute(plan, 5, states, options_));
  EXPECT_FALSE(WillExecute(plan, 1, states, options_));
  options_.selected_runs = {1, 5};
  states = PredictStates(plan, options_);
  EXPECT_EQ(CopySource(plan, 5, states, options_), 1);
  EXPECT_TRUE(WillExecute(plan, 1, states, options_));
  options_.aggregate = true;
  options_.selected_runs = plan.RunJobs();
  const std::string text = DryRunText(plan, options_);
  EXPECT_NE(text.find("* run s/a/seed-1  missing  copy of r/a/seed-1\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find(" of one core; 4 copied)\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace srl::runtime::batch
