// A run whose worker runs out of memory: named with its peak, tried once more, then failed.
#include "runtime/batch/out_of_memory.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "runtime/batch/worker_report.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/manifest.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;

const JobState kStale{Freshness::kStale, "incomplete (1 of 3 iterations)", 1};

TEST(OutOfMemoryTest, KernelKillIsNamedWithThePeak) {
  const WorkerVerdict verdict =
      JudgeWorker(kStale, W_EXITCODE(0, SIGKILL), {}, "log", WorkerUsage{3 * 1024 + 1, true});
  EXPECT_EQ(verdict.end, WorkerEnd::kFault);
  EXPECT_TRUE(verdict.out_of_memory);
  EXPECT_EQ(verdict.message, "worker killed by the kernel's out-of-memory killer (peak 4 MiB)");
  // A SIGKILL while the kernel killed nothing is someone else's.
  const WorkerVerdict other =
      JudgeWorker(kStale, W_EXITCODE(0, SIGKILL), {}, "log", WorkerUsage{4096, false});
  EXPECT_FALSE(other.out_of_memory);
  EXPECT_EQ(other.message, "worker killed by signal 9 (Killed)");
}

TEST(OutOfMemoryTest, RefusedAllocationReportedByTheWorkerIsOutOfMemory) {
  EXPECT_EQ(OutOfMemoryText(2048), "out of memory (peak 2 MiB)");
  WorkerReport report;
  report.faults = {OutOfMemoryText(2048)};
  const WorkerVerdict verdict = JudgeWorker(kStale, W_EXITCODE(kExitEnvironmentFault, 0), report,
                                            "log");
  EXPECT_EQ(verdict.end, WorkerEnd::kFault);
  EXPECT_TRUE(verdict.out_of_memory);
  report.faults = {"cannot write 'r/curve.csv': No space left on device"};
  EXPECT_FALSE(JudgeWorker(kStale, W_EXITCODE(kExitEnvironmentFault, 0), report, "log")
                   .out_of_memory);
}

TEST(OutOfMemoryTest, FreshFolderWithAReportedFaultIsTheFault) {
  WorkerReport report;
  report.faults = {"r is being run by another process (r/.lock is held)"};
  const WorkerVerdict verdict = JudgeWorker({Freshness::kFresh, "", 3},
                                            W_EXITCODE(kExitEnvironmentFault, 0), report, "log");
  EXPECT_EQ(verdict.end, WorkerEnd::kFault);
  EXPECT_EQ(verdict.message, report.faults[0]);
}

TEST(OutOfMemoryTest, OnlyTheTrailingStartsThatEndedOutOfMemoryCount) {
  const std::string start = "== 2026-12-25T10:00:00Z srl run x\n";
  const std::string oom = "-- 2026-12-25T10:01:00Z out of memory: out of memory (peak 9 MiB)\n";
  const std::string progress = "iteration 1: reward -30\n";
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(""), 0);
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + progress), 0);
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + progress + oom), 1);
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + oom + start + progress + oom), 2);
  // A start that ended otherwise breaks the streak; one still going ends it.
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + oom + start + progress + start + oom), 1);
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + oom + start + oom + start + progress), 0);
  // Stops counted into a failure do not count again when a retry is asked for.
  const std::string recorded = "-- 2026-12-25T10:02:00Z recorded as failed: out of memory\n";
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(start + oom + start + oom + recorded + start + oom), 1);
}

TEST(OutOfMemoryTest, SecondStopInARowRecordsTheRunAsFailed) {
  const fs::path folder = fs::temp_directory_path() /
                          ("srl-oom-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  Manifest manifest;
  manifest.run_name = "e/v/seed-0";
  manifest.iterations_planned = 3;
  manifest.iterations_completed = 1;
  WriteFileAtomically((folder / "manifest.json").string(), ManifestJson(manifest));
  const std::string log = (folder / "log.txt").string();
  AppendToFile(log, "== 2026-12-25T10:00:00Z srl run e\n");
  EXPECT_FALSE(RecordOutOfMemoryStop(folder.string(), OutOfMemoryText(9 * 1024)));
  std::string error;
  EXPECT_EQ(ParseManifestJson(ReadFile((folder / "manifest.json").string()), &error)->status,
            RunStatus::kRunning);
  AppendToFile(log, "== 2026-12-25T10:05:00Z srl run e\n");
  EXPECT_TRUE(RecordOutOfMemoryStop(folder.string(), OutOfMemoryText(9 * 1024)));
  const std::optional<Manifest> failed =
      ParseManifestJson(ReadFile((folder / "manifest.json").string()), &error);
  ASSERT_TRUE(failed.has_value()) << error;
  EXPECT_EQ(failed->status, RunStatus::kFailed);
  ASSERT_TRUE(failed->failure.has_value());
  EXPECT_EQ(failed->failure->stage, "memory");
  EXPECT_EQ(failed->failure->message,
            "out of memory in 2 attempts in a row, the last: out of memory (peak 9 MiB); not "
            "tried again until srl batch --retry-failed");
  EXPECT_EQ(failed->failure->iteration, 1);
  EXPECT_EQ(ConsecutiveOutOfMemoryStops(ReadFile(log)), 0);
  fs::remove_all(folder);
}

}  // namespace
}  // namespace srl::runtime::batch
