// `srl batch` when the system refuses a write, and when a run folder is damaged. A full disk
// during the runs, during a table and during the index, and a read-only file system, on a
// small tmpfs (mounted by the test, which needs root; skipped otherwise); a truncated or
// altered curve.csv, checkpoint or encoder weight file in a scratch folder. Each test ends
// with a batch whose outputs are byte-identical to an undisturbed batch of the same
// experiments.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

#include "runtime/core/atomic_file.h"
#include "runtime/report/manifest.h"
#include "tests/small_disk.h"

namespace {

namespace fs = std::filesystem;
using srl::runtime::ReadFile;
using srl::runtime::WriteFileAtomically;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

// Two variants of two seeds on the true pendulum state, a table and a figure: four runs of
// about 0.1 s each.
std::string Experiment() {
  return "experiment one {\n  seed = 1\n  seeds = 2\n  iterations = 3\n}\n"
         "world pendulum {\n  max_steps = 30\n}\n"
         "sensor state {\n  sees = pendulum\n}\n"
         "learner npreps {\n  features = state\n  initial_rollouts = 4\n  rollouts = 2\n"
         "  cv_evaluations = 5\n  rff_features = 20\n}\n"
         "evaluate {\n  rollouts = 3\n}\n"
         "variant a {\n  npreps.rollouts = 2\n}\n"
         "variant b {\n  npreps.rollouts = 3\n}\n"
         "table main {\n  metric = both\n  title = \"Main result\"\n}\n"
         "figure curves {\n  kind = curves\n  title = \"Learning curves\"\n}\n";
}

const std::vector<std::string> kRuns = {"one/a/seed-0", "one/a/seed-1", "one/b/seed-0",
                                        "one/b/seed-1"};

class BatchFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-batch-faults-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    WriteFileAtomically((scratch_ / "exp/one.srl").string(), Experiment());
  }
  void TearDown() override {
    disk_.reset();  // unmounted before its folder goes
    fs::remove_all(scratch_);
  }

  // A tmpfs of `bytes` at <scratch>/disk; false (the test then skips) when it cannot be had.
  bool MountDisk(size_t bytes) {
    disk_ = std::make_unique<srl::testing::SmallDisk>(scratch_ / "disk", bytes);
    return disk_->mounted();
  }

  // `srl ARGS` in the scratch folder, after the shell commands `before` (a limit, say).
  Result Srl(const std::string& args, const std::string& before = "") {
    const fs::path out = scratch_ / "stdout", err = scratch_ / "stderr";
    const std::string command = "cd " + scratch_.string() + " && " + before + SRL_BINARY + " " + args +
                                " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = ReadFile(out.string());
    result.err = ReadFile(err.string());
    return result;
  }

  // The undisturbed batch of exp/one.srl, made once for all tests of this program.
  static fs::path SharedReference() {
    return fs::temp_directory_path() /
           ("srl-batch-faults-" + std::to_string(::getpid()) + "-reference");
  }
  static void TearDownTestSuite() { fs::remove_all(SharedReference()); }
  void UseSharedReference() {
    reference_ = SharedReference();
    if (fs::exists(reference_ / "README.md")) return;
    const Result r = Srl("batch exp --out " + reference_.string() + " -j 2 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // The undisturbed batch of `args`, in <scratch>/reference.
  void MakeReference(const std::string& args) {
    reference_ = scratch_ / "reference";
    const Result r = Srl("batch " + args + " --out reference -j 2 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }

  // Every file whose bytes are a function of the inputs: curves, records and tables.
  std::map<std::string, std::string> DeterministicFiles(const fs::path& out) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
      const std::string name = entry.path().filename().string();
      const std::string extension = entry.path().extension().string();
      if (extension == ".md" || extension == ".tex" ||
          (extension == ".csv" && name != "timings.csv")) {
        files[fs::relative(entry.path(), out).string()] = ReadFile(entry.path().string());
      }
    }
    return files;
  }

  // Worker starts per run, from the header lines of every log.txt under `out`/runs.
  std::map<std::string, int> Starts(const fs::path& out) {
    std::map<std::string, int> starts;
    for (const std::string& run : kRuns) {
      const fs::path log = out / "runs" / run / "log.txt";
      if (!fs::exists(log)) continue;
      std::istringstream lines(ReadFile(log.string()));
      for (std::string line; std::getline(lines, line);) starts[run] += line.rfind("== ", 0) == 0;
    }
    return starts;
  }

  // No file under `folder` is a temporary left behind, and no manifest records a failure.
  void ExpectNothingHalfWrittenAndNothingFailed(const fs::path& folder) {
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(name.find(".tmp."), std::string::npos) << entry.path();
      if (name != "manifest.json") continue;
      std::string error;
      const auto manifest =
          srl::runtime::ParseManifestJson(ReadFile(entry.path().string()), &error);
      ASSERT_TRUE(manifest) << entry.path() << ": " << error;
      EXPECT_NE(manifest->status, srl::runtime::RunStatus::kFailed) << entry.path();
    }
  }

  // After the space is back: a plain batch, no flag, completes with the reference's bytes.
  void ExpectNextBatchCompletesAsUndisturbed(const fs::path& out) {
    const Result dry = Srl("batch exp --out " + out.string() + " --dry-run");
    EXPECT_EQ(dry.out.find("failed"), std::string::npos) << dry.out;
    const Result r = Srl("batch exp --out " + out.string() + " -j 2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(DeterministicFiles(out), DeterministicFiles(reference_));
    const Result again = Srl("batch exp --out " + out.string());
    EXPECT_NE(again.err.find("0 jobs executed"), std::string::npos) << again.err;
  }

  fs::path scratch_;
  fs::path reference_;
  std::unique_ptr<srl::testing::SmallDisk> disk_;
};

TEST_F(BatchFaultTest, FullDiskBeforeTheRunsLeavesThemNotDoneThenTheNextBatchRunsThem) {
  if (!MountDisk(1 << 20)) GTEST_SKIP() << disk_->why();
  UseSharedReference();
  const fs::path out = disk_->folder() / "res";
  disk_->LeaveFree(0);
  const Result r = Srl("batch exp --out " + out.string() + " -j 2");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  // Not even log.txt takes a line: the workers say so through their report pipe.
  for (const std::string& run : kRuns) {
    EXPECT_NE(
        r.err.find("srl batch: error: " + run +
                   ": not done: worker could not start: "
                   "cannot write '" +
                   (out / "runs" / run / "log.txt").string() + "': No space left on device\n"),
        std::string::npos)
        << r.err;
  }
  EXPECT_NE(r.err.find("srl batch: error: one/main: not written: cannot write '" +
                       (out / "one/main.md").string() + "': No space left on device\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("stopped by the system, not by the runs (nothing is recorded as failed)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("exit code 127"), std::string::npos) << r.err;
  ExpectNothingHalfWrittenAndNothingFailed(out);
  EXPECT_FALSE(fs::exists(out / "one/main.md"));
  disk_->RemoveFiller();
  ExpectNextBatchCompletesAsUndisturbed(out);
}

TEST_F(BatchFaultTest, FullDiskDuringARunStopsItWithoutFailingItThenItResumes) {
  if (!MountDisk(1 << 20)) GTEST_SKIP() << disk_->why();
  UseSharedReference();
  const fs::path out = disk_->folder() / "res";
  // Room for a log, a manifest and a curve, not for a whole run: the first worker starts and
  // meets the full disk part-way, in one of its records.
  disk_->LeaveFree(3 * 4096);
  const Result r = Srl("batch exp --out " + out.string() + " -j 1");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const std::regex mid_run(
      "srl batch: error: one/a/seed-0: not done: cannot write '" +
      (out / "runs/one/a/seed-0/").string() +
      "(manifest\\.json|curve\\.csv|timings\\.csv|checkpoint\\.bin|final_policy\\.csv)': No "
      "space left on device\n");
  EXPECT_TRUE(std::regex_search(r.err, mid_run)) << r.err;
  EXPECT_EQ(r.err.find("failed in"), std::string::npos) << r.err;
  ExpectNothingHalfWrittenAndNothingFailed(out);
  const Result dry = Srl("batch exp --out " + out.string() + " --dry-run");
  EXPECT_NE(dry.out.find("* run one/a/seed-0  "), std::string::npos) << dry.out;
  disk_->RemoveFiller();
  ExpectNextBatchCompletesAsUndisturbed(out);
}

TEST_F(BatchFaultTest, FullDiskDuringATableLeavesItUnwrittenThenTheNextBatchMakesIt) {
  if (!MountDisk(1 << 20)) GTEST_SKIP() << disk_->why();
  UseSharedReference();
  const fs::path out = disk_->folder() / "res";
  // The runs only (--only makes no tables), then room for one small file.
  Result r = Srl("batch exp --out " + out.string() + " --only one/ -j 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  disk_->LeaveFree(4096);
  r = Srl("batch exp --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  // main.md took the last page; main.csv did not fit.
  EXPECT_NE(r.err.find("srl batch: error: one/main: not written: cannot write '" +
                       (out / "one/main.csv").string() + "': No space left on device\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "one/.keys/main.key"));
  EXPECT_FALSE(fs::exists(out / "one/main.csv"));
  ExpectNothingHalfWrittenAndNothingFailed(out);
  disk_->RemoveFiller();
  ExpectNextBatchCompletesAsUndisturbed(out);
  for (const auto& [run, starts] : Starts(out)) EXPECT_EQ(starts, 1) << run;
}

TEST_F(BatchFaultTest, FullDiskDuringTheIndexKeepsTheOldIndexThenTheNextBatchRedrawsIt) {
  if (!MountDisk(1 << 20)) GTEST_SKIP() << disk_->why();
  const std::string findings = "Variant a learns faster.\n";
  WriteFileAtomically((scratch_ / "reference/findings.md").string(), findings);
  MakeReference("exp");
  const fs::path out = disk_->folder() / "res";
  Result r = Srl("batch exp --out " + out.string() + " -j 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string old_index = ReadFile((out / "README.md").string());
  // Findings, new beside the results, make the index stale (it links them); the disk has no
  // room for it.
  WriteFileAtomically((out / "findings.md").string(), findings);
  disk_->LeaveFree(0);
  r = Srl("batch exp --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("srl batch: error: README.md: not written: cannot write '" +
                       (out / "README.md").string() + "': No space left on device\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(ReadFile((out / "README.md").string()), old_index);
  ExpectNothingHalfWrittenAndNothingFailed(out);
  disk_->RemoveFiller();
  ExpectNextBatchCompletesAsUndisturbed(out);
  EXPECT_NE(ReadFile((out / "README.md").string()).find("[findings.md](findings.md)"),
            std::string::npos);
}

TEST_F(BatchFaultTest, ReadOnlyFileSystemIsNamedAndNothingIsRecordedAsFailed) {
  if (!MountDisk(1 << 20)) GTEST_SKIP() << disk_->why();
  UseSharedReference();
  const fs::path out = disk_->folder() / "res";
  ASSERT_TRUE(disk_->SetReadOnly(true));
  const Result r = Srl("batch exp --out " + out.string() + " -j 2");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("srl batch: error: one/a/seed-0: not done: cannot create folder '" +
                       (out / "runs/one/a/seed-0").string() + "': Read-only file system\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(disk_->SetReadOnly(false));
  ExpectNextBatchCompletesAsUndisturbed(out);
}

// A run too large for the memory it may have (here `ulimit -v` below what 3 million random
// features need): the first batch names it with its peak and leaves it not done, the second
// records it as failed, the third leaves it alone, --retry-failed counts afresh.
TEST_F(BatchFaultTest, OutOfMemoryIsTriedOnceMoreThenFailedUntilRetried) {
  std::string big = Experiment();
  big.replace(big.find("rff_features = 20"), 17, "rff_features = 3000000");
  WriteFileAtomically((scratch_ / "big/one.srl").string(), big);
  const auto batch = [&](const std::string& flags) {
    return Srl("batch big --out res -j 2 --only a/seed-0 " + flags, "ulimit -v 2000000 && ");
  };
  Result r = batch("");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const std::regex named("srl batch: error: one/a/seed-0: not done: out of memory \\(peak [0-9]+ MiB\\)\n");
  EXPECT_TRUE(std::regex_search(r.err, named)) << r.err;
  r = batch("");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("one/a/seed-0: failed in memory at iteration 0: out of memory in 2 "
                       "attempts in a row, the last: out of memory (peak "),
            std::string::npos)
      << r.err;
  r = batch("");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("0 jobs executed"), std::string::npos) << r.err;
  r = batch("--retry-failed");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, named)) << r.err;
}

// Damaged files of a batch's run folders, on an ordinary disk.
class DamagedRunTest : public BatchFaultTest {
 protected:
  // The batch's run folder `run` as an interrupted run leaves it (status running, the curve
  // short of its end), so that the next batch resumes it from its checkpoint.
  void MakeInterrupted(const fs::path& out, const std::string& run) {
    const fs::path folder = out / "runs" / run;
    std::string error;
    auto manifest =
        srl::runtime::ParseManifestJson(ReadFile((folder / "manifest.json").string()), &error);
    ASSERT_TRUE(manifest) << error;
    manifest->status = srl::runtime::RunStatus::kRunning;
    manifest->iterations_completed = 1;
    manifest->checksums.clear();
    WriteFileAtomically((folder / "manifest.json").string(), srl::runtime::ManifestJson(*manifest));
    std::istringstream curve(ReadFile((folder / "curve.csv").string()));
    std::string kept, line;
    for (int row = 0; row < 3 && std::getline(curve, line); ++row) kept += line + "\n";
    WriteFileAtomically((folder / "curve.csv").string(), kept);
  }
};

// `bytes` with one bit flipped at `at`, or cut to `at` bytes.
std::string Damaged(std::string bytes, size_t at, bool truncate) {
  if (truncate) return bytes.substr(0, at);
  bytes[at] ^= 0x01;
  return bytes;
}

TEST_F(DamagedRunTest, CurveCutShortOrAlteredIsNamedAndComputedAgain) {
  UseSharedReference();
  const fs::path out = scratch_ / "res";
  ASSERT_EQ(Srl("batch exp --out res -j 2 --quiet").exit_code, 0);
  // One digit altered: the file still parses with every row, only the manifest's checksum
  // tells. Cut short: it no longer parses.
  const fs::path flipped = out / "runs/one/a/seed-1/curve.csv";
  const std::string curve = ReadFile(flipped.string());
  const size_t digit = curve.find_last_of("123456789");
  std::string altered = curve;
  altered[digit] = altered[digit] == '1' ? '2' : '1';
  WriteFileAtomically(flipped.string(), altered);
  const fs::path cut = out / "runs/one/b/seed-0/curve.csv";
  const std::string whole = ReadFile(cut.string());
  WriteFileAtomically(cut.string(), whole.substr(0, whole.size() - 40));
  const Result dry = Srl("batch exp --out res --dry-run");
  EXPECT_NE(dry.out.find("* run one/a/seed-1  stale (corrupt curve.csv: checksum mismatch "
                         "(manifest.json records "),
            std::string::npos)
      << dry.out;
  EXPECT_NE(dry.out.find("* run one/b/seed-0  stale (corrupt curve.csv: "), std::string::npos)
      << dry.out;
  const Result r = Srl("batch exp --out res --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("srl batch: warning: run one/a/seed-1: corrupt curve.csv: checksum "
                       "mismatch (manifest.json records "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("srl batch: warning: run one/b/seed-0: corrupt curve.csv: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("); not trusted, made again\n"), std::string::npos) << r.err;
  EXPECT_EQ(
      Starts(out),
      (std::map<std::string, int>{
          {"one/a/seed-0", 1}, {"one/a/seed-1", 2}, {"one/b/seed-0", 2}, {"one/b/seed-1", 1}}));
  EXPECT_EQ(DeterministicFiles(out), DeterministicFiles(reference_));
}

TEST_F(DamagedRunTest, CheckpointCutShortOrAlteredIsNamedAndNotResumedFrom) {
  UseSharedReference();
  const fs::path out = scratch_ / "res";
  ASSERT_EQ(Srl("batch exp --out res -j 2 --quiet").exit_code, 0);
  for (const bool truncate : {false, true}) {
    const std::string run = truncate ? "one/b/seed-1" : "one/a/seed-0";
    const fs::path checkpoint = out / "runs" / run / "checkpoint.bin";
    MakeInterrupted(out, run);
    // In the records the checkpoint keeps, which a resumed run would write back to curve.csv.
    const std::string bytes = ReadFile(checkpoint.string());
    const size_t records = bytes.find("iteration,");
    ASSERT_NE(records, std::string::npos);
    const size_t at = bytes.find_first_of("123456789", records + 200);
    WriteFileAtomically(checkpoint.string(), Damaged(bytes, at, truncate));
    const Result r = Srl("batch exp --out res --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("srl batch: warning: run " + run + ": not resumed from 'res/runs/" + run +
                         "/checkpoint.bin" +
                         "': checksum mismatch (corrupt or half-written checkpoint); starting "
                         "from the beginning\n"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(DeterministicFiles(out), DeterministicFiles(reference_)) << run;
  }
  // Without damage the same interrupted folder resumes, and says nothing.
  MakeInterrupted(out, "one/a/seed-1");
  const Result r = Srl("batch exp --out res --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(DeterministicFiles(out), DeterministicFiles(reference_));
}

TEST_F(DamagedRunTest, EncoderWeightsCutShortOrAlteredAreNamedAndNotResumedFrom) {
  // The tiny VAE run (experiments/tiny/vae.srl) with its include from the repository.
  std::string vae = ReadFile(std::string(SRL_SOURCE_DIR) + "/experiments/tiny/vae.srl");
  const std::string include = "include \"../base.srl\"";
  ASSERT_NE(vae.find(include), std::string::npos);
  vae.replace(vae.find(include), include.size(), "include \"base.srl\"");
  WriteFileAtomically((scratch_ / "vae/vae.srl").string(), vae);
  const std::string args = "vae --include-dir " + std::string(SRL_SOURCE_DIR) + "/experiments";
  MakeReference(args);
  const fs::path out = scratch_ / "res";
  ASSERT_EQ(Srl("batch " + args + " --out res --quiet").exit_code, 0);
  const std::string run = "tiny_vae/seed-0";
  for (const bool truncate : {false, true}) {
    MakeInterrupted(out, run);
    // The weights the final checkpoint names (after iteration 2 of 2).
    const fs::path weights = out / "runs" / run / "encoder-2.weights";
    const std::string bytes = ReadFile(weights.string());
    WriteFileAtomically(weights.string(), Damaged(bytes, bytes.size() / 2, truncate));
    const Result r = Srl("batch " + args + " --out res --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("srl batch: warning: run " + run + ": not resumed from res/runs/" + run +
                         "/encoder-2.weights: corrupt weight file: "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("; starting from the beginning\n"), std::string::npos) << r.err;
    EXPECT_EQ(DeterministicFiles(out), DeterministicFiles(reference_));
  }
}

}  // namespace
