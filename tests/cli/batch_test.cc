// `srl batch` end to end: the srl binary on tiny experiments copied into a scratch folder,
// with workers as real processes. Job counts come from the log.txt of each run (one header
// line per worker started), so "executed exactly once" is read from the files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "runtime/core/atomic_file.h"
#include "runtime/core/random.h"
#include "runtime/report/iteration_record.h"
#include "runtime/report/manifest.h"

namespace {

namespace fs = std::filesystem;
using srl::runtime::ReadFile;
using srl::runtime::WriteFileAtomically;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

// Two variants of two seeds on the true pendulum state: four runs of about 0.1 s each. Runs
// of experiments with the same settings and `seed` are the same runs (the batch copies them).
std::string Experiment(const std::string& name, int rollouts_b, const std::string& extra = "",
                       int seed = 1) {
  return "experiment " + name + " {\n  seed = " + std::to_string(seed) +
         "\n  seeds = 2\n  iterations = 3\n}\n"
         "world pendulum {\n  max_steps = 30\n}\n"
         "sensor state {\n  sees = pendulum\n}\n"
         "learner npreps {\n  features = state\n  initial_rollouts = 4\n  rollouts = 2\n"
         "  cv_evaluations = 5\n  rff_features = 20\n}\n"
         "evaluate {\n  rollouts = 3\n}\n"
         "variant a {\n  npreps.rollouts = 2\n}\n"
         "variant b {\n  npreps.rollouts = " +
         std::to_string(rollouts_b) + "\n}\n" + extra;
}

const char* kTableAndFigure =
    "table main {\n  metric = both\n  title = \"Main result\"\n}\n"
    "figure curves {\n  kind = curves\n  title = \"Learning curves\"\n}\n";

class BatchCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-batch-cli-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "exp");
    WriteExperiments(3);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  void WriteExperiments(int rollouts_b) {
    WriteFileAtomically((scratch_ / "exp/one.srl").string(),
                        Experiment("one", rollouts_b, kTableAndFigure));
    WriteFileAtomically((scratch_ / "exp/two.srl").string(), Experiment("two", 3, "", 2));
    WriteFileAtomically((scratch_ / "exp/base.srl").string(), "evaluate.rollouts = 3\n");
  }

  // Runs `srl ARGS` in the scratch folder.
  Result Srl(const std::string& args) { return Shell(std::string(SRL_BINARY) + " " + args); }

  // Runs a shell command in the scratch folder, capturing its output.
  Result Shell(const std::string& line) {
    const fs::path out = scratch_ / "stdout", err = scratch_ / "stderr";
    const std::string command = "cd " + scratch_.string() + " && " + line + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = ReadFile(out.string());
    result.err = ReadFile(err.string());
    return result;
  }

  // Worker starts per run, from the header lines of every log.txt under `out`/runs.
  std::map<std::string, int> Starts(const std::string& out = "res") {
    std::map<std::string, int> starts;
    const fs::path runs = scratch_ / out / "runs";
    if (!fs::exists(runs)) return starts;
    for (const auto& entry : fs::recursive_directory_iterator(runs)) {
      if (entry.path().filename() != "log.txt") continue;
      std::istringstream log(ReadFile(entry.path().string()));
      int count = 0;
      for (std::string line; std::getline(log, line);)
        if (line.rfind("== ", 0) == 0) ++count;
      starts[fs::relative(entry.path().parent_path(), runs).string()] = count;
    }
    return starts;
  }

  // Every file whose bytes are a function of the inputs: curves and tables.
  std::map<std::string, std::string> DeterministicFiles(const std::string& out) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(scratch_ / out)) {
      const std::string name = entry.path().filename().string();
      const std::string extension = entry.path().extension().string();
      if (name == "curve.csv" || extension == ".md" || extension == ".tex" ||
          (extension == ".csv" && name != "timings.csv")) {
        files[fs::relative(entry.path(), scratch_ / out).string()] =
            ReadFile(entry.path().string());
      }
    }
    return files;
  }

  void ExpectGolden(const std::string& text, const std::string& name) {
    const fs::path path = fs::path(SRL_SOURCE_DIR) / "tests/cli/testdata" / name;
    if (std::getenv("SRL_UPDATE_GOLDEN")) {
      WriteFileAtomically(path.string(), text);
      return;
    }
    ASSERT_TRUE(fs::exists(path)) << "missing golden file " << path;
    EXPECT_EQ(text, ReadFile(path.string())) << "golden file " << path;
  }

  fs::path scratch_;
};

const std::map<std::string, int> kEveryRunOnce = {
    {"one/a/seed-0", 1}, {"one/a/seed-1", 1}, {"one/b/seed-0", 1}, {"one/b/seed-1", 1},
    {"two/a/seed-0", 1}, {"two/a/seed-1", 1}, {"two/b/seed-0", 1}, {"two/b/seed-1", 1}};

TEST_F(BatchCliTest, DryRunListsEveryJobWithItsStateAndCost) {
  const Result before = Srl("batch exp --out res --dry-run");
  EXPECT_EQ(before.exit_code, 0) << before.err;
  ExpectGolden(before.out, "batch_dry_run.golden.stdout");
  EXPECT_FALSE(fs::exists(scratch_ / "res"));
  ASSERT_EQ(Srl("batch exp --out res --quiet").exit_code, 0);
  const Result after = Srl("batch exp --out res --dry-run");
  EXPECT_NE(after.out.find("\n0 of 12 jobs to execute (0 runs, ~0s of one core)\n"),
            std::string::npos)
      << after.out;
}

TEST_F(BatchCliTest, BadInputExitsTwoAndRunsNothing) {
  WriteFileAtomically((scratch_ / "exp/bad.srl").string(), "experiment bad {\n  seeds = x\n}\n");
  Result r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.srl:2:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch_ / "res"));
  fs::remove(scratch_ / "exp/bad.srl");
  for (const char* args : {"batch", "batch exp -j 0", "batch exp --shard 4/3",
                           "batch exp --emit pbs", "batch exp --jbos 2", "batch missing.srl"}) {
    r = Srl(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
  }
  EXPECT_FALSE(fs::exists(scratch_ / "res"));
}

TEST_F(BatchCliTest, SecondBatchExecutesNothingAndAnEditRerunsOnlyItsSeeds) {
  Result r = Srl("batch exp --out res -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Starts(), kEveryRunOnce);
  for (const char* file : {"one/main.md", "one/main.csv", "one/main.tex", "one/curves.svg",
                           "one/curves.png", "two/results.md", "README.md"}) {
    EXPECT_TRUE(fs::exists(scratch_ / "res" / file)) << file;
  }
  const std::string readme = ReadFile((scratch_ / "res/README.md").string());
  EXPECT_NE(readme.find("| table main: [md](one/main.md), [csv](one/main.csv), [tex](one/main.tex) "
                        "| Main result | — |"),
            std::string::npos)
      << readme;
  r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("srl batch: 0 jobs executed, 12 up to date"), std::string::npos) << r.err;

  WriteExperiments(4);  // variant b of experiment one changes
  r = Srl("batch exp --out res --dry-run");
  EXPECT_NE(r.out.find("* run one/b/seed-0  stale (config changed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n5 of 12 jobs to execute (2 runs, "), std::string::npos) << r.out;
  r = Srl("batch exp --out res -j 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, int> expected = kEveryRunOnce;
  expected["one/b/seed-0"] = expected["one/b/seed-1"] = 2;
  EXPECT_EQ(Starts(), expected);
  EXPECT_NE(r.err.find("srl batch: 5 jobs executed, 7 up to date"), std::string::npos) << r.err;
}

TEST_F(BatchCliTest, NoRunsTabulatesWhatIsDoneAndCountsTheRest) {
  Result r = Srl("run exp/one.srl --run one/a/seed-0 --out res/runs --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Srl("batch exp/one.srl --out res --no-runs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Starts().size(), 0u);  // no worker started (srl run writes no log.txt)
  EXPECT_FALSE(fs::exists(scratch_ / "res/runs/one/a/seed-1"));
  const std::string table = ReadFile((scratch_ / "res/one/main.md").string());
  EXPECT_NE(table.find("| one/a | 2 | "), std::string::npos) << table;
  EXPECT_NE(table.find(" (1 of 2 runs) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| one/b | 2 | n/a (not run yet) | n/a (not run yet) |"),
            std::string::npos)
      << table;
  EXPECT_TRUE(fs::exists(scratch_ / "res/one/curves.png"));
  // Doing the rest later makes the tables stale and complete.
  r = Srl("batch exp/one.srl --out res");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile((scratch_ / "res/one/main.md").string()).find("runs)"), std::string::npos);
  EXPECT_NE(Srl("batch exp --no-runs --shard 1/2").exit_code, 0);
}

// The index links the hand-written findings, figures first, and copies none of their text.
TEST_F(BatchCliTest, IndexLinksTheHandWrittenFindingsAndShowsFiguresFirst) {
  ASSERT_EQ(Srl("batch exp/one.srl --out res --no-runs").exit_code, 0);
  std::string readme = ReadFile((scratch_ / "res/README.md").string());
  EXPECT_EQ(readme.find("findings.md"), std::string::npos) << readme;
  EXPECT_LT(readme.find("![Learning curves](one/curves.svg)"), readme.find("| output |"))
      << readme;
  WriteFileAtomically((scratch_ / "res/findings.md").string(), "Variant a learns.\n");
  ASSERT_EQ(Srl("batch exp/one.srl --out res --no-runs").exit_code, 0);
  readme = ReadFile((scratch_ / "res/README.md").string());
  EXPECT_NE(readme.find("[findings.md](findings.md)"), std::string::npos) << readme;
  EXPECT_EQ(readme.find("Variant a learns."), std::string::npos) << readme;
  EXPECT_NE(readme.find("4 runs, 4 not run yet"), std::string::npos) << readme;
}

TEST_F(BatchCliTest, QuickProfileRunsOneSeedOfOneUpdateWithTheSameSettingsInItsWorkers) {
  Result r = Srl("batch exp --quick");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Starts("results-quick"),
            (std::map<std::string, int>{
                {"one/a/seed-0", 1}, {"one/b/seed-0", 1}, {"two/a/seed-0", 1}, {"two/b/seed-0", 1}}));
  std::string error;
  const auto curve = srl::runtime::ParseCurveCsv(
      ReadFile((scratch_ / "results-quick/runs/one/a/seed-0/curve.csv").string()), &error);
  ASSERT_TRUE(curve) << error;
  EXPECT_EQ(curve->size(), 2u);  // iteration 0 and one update
  // The workers ran the plan's configuration: a second quick batch finds everything fresh.
  r = Srl("batch exp --quick");
  EXPECT_NE(r.err.find("0 jobs executed"), std::string::npos) << r.err;
}

TEST_F(BatchCliTest, DamagedOrOutdatedRunFoldersAreDetectedAndRerun) {
  ASSERT_EQ(Srl("batch exp --out res -j 2 --quiet").exit_code, 0);
  const fs::path runs = scratch_ / "res/runs";
  const std::string curve = ReadFile((runs / "one/a/seed-0/curve.csv").string());
  WriteFileAtomically((runs / "one/a/seed-0/curve.csv").string(),
                      curve.substr(0, curve.size() / 2));
  const std::string manifest = ReadFile((runs / "one/b/seed-1/manifest.json").string());
  WriteFileAtomically((runs / "one/b/seed-1/manifest.json").string(),
                      manifest.substr(0, manifest.size() / 3));
  std::string error;
  auto parsed = srl::runtime::ParseManifestJson(
      ReadFile((runs / "two/a/seed-1/manifest.json").string()), &error);
  ASSERT_TRUE(parsed);
  parsed->algorithm_version = "0";
  WriteFileAtomically((runs / "two/a/seed-1/manifest.json").string(),
                      srl::runtime::ManifestJson(*parsed));
  const Result dry = Srl("batch exp --out res --dry-run");
  EXPECT_NE(dry.out.find("* run one/a/seed-0  stale (corrupt curve.csv: "), std::string::npos)
      << dry.out;
  EXPECT_NE(dry.out.find("* run one/b/seed-1  stale (corrupt manifest.json: "), std::string::npos);
  EXPECT_NE(dry.out.find("* run two/a/seed-1  stale (algorithm version changed (0 -> "),
            std::string::npos);
  const Result r = Srl("batch exp --out res --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, int> expected = kEveryRunOnce;
  expected["one/a/seed-0"] = expected["one/b/seed-1"] = expected["two/a/seed-1"] = 2;
  EXPECT_EQ(Starts(), expected);
  EXPECT_EQ(ReadFile((runs / "one/a/seed-0/curve.csv").string()), curve);
}

TEST_F(BatchCliTest, ParallelWorkersGiveByteIdenticalResults) {
  ASSERT_EQ(Srl("batch exp --out serial -j 1 --quiet").exit_code, 0);
  ASSERT_EQ(Srl("batch exp --out parallel -j 2 --quiet").exit_code, 0);
  const auto serial = DeterministicFiles("serial");
  EXPECT_EQ(serial.size(), 8u + 8u + 3u + 3u + 1u);  // curves, final policies, two tables, README
  EXPECT_EQ(serial, DeterministicFiles("parallel"));
}

TEST_F(BatchCliTest, ShardsRunEachRunOnceThenAPlainBatchOnlyAggregates) {
  for (int k = 1; k <= 3; ++k) {
    const Result r = Srl("batch exp --out res --quiet --shard " + std::to_string(k) + "/3");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Starts(), kEveryRunOnce);
  EXPECT_FALSE(fs::exists(scratch_ / "res/README.md"));
  const Result r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("srl batch: 4 jobs executed, 8 up to date"), std::string::npos) << r.err;
  EXPECT_EQ(Starts(), kEveryRunOnce);
  ASSERT_EQ(Srl("batch exp --out reference -j 2 --quiet").exit_code, 0);
  EXPECT_EQ(DeterministicFiles("res"), DeterministicFiles("reference"));
}

TEST_F(BatchCliTest, RunsIdenticalToAnotherExperimentsAreCopiedNotComputedAgain) {
  // three.srl repeats the settings and seed of one.srl under another name: its runs are
  // one's, computed once and copied (as a figure's variant often repeats another's).
  WriteFileAtomically((scratch_ / "exp/three.srl").string(), Experiment("three", 3));
  Result r = Srl("batch exp --out res --dry-run");
  EXPECT_NE(r.out.find("* run three/a/seed-0  missing  copy of one/a/seed-0\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n17 of 17 jobs to execute (8 runs, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" of one core; 4 copied)\n"), std::string::npos) << r.out;
  r = Srl("batch exp --out res -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("run three/b/seed-1 copied from one/b/seed-1\n"), std::string::npos) << r.err;
  std::map<std::string, int> expected = kEveryRunOnce;
  for (const char* run : {"three/a/seed-0", "three/a/seed-1", "three/b/seed-0", "three/b/seed-1"})
    expected[run] = 0;  // a log line says where the results came from, no worker started
  EXPECT_EQ(Starts(), expected);
  const fs::path runs = scratch_ / "res/runs";
  for (const char* run : {"a/seed-0", "a/seed-1", "b/seed-0", "b/seed-1"}) {
    for (const char* file : {"curve.csv", "final_policy.csv", "timings.csv"}) {
      EXPECT_EQ(ReadFile((runs / "three" / run / file).string()),
                ReadFile((runs / "one" / run / file).string()))
          << run << " " << file;
    }
  }
  std::string error;
  const auto manifest = srl::runtime::ParseManifestJson(
      ReadFile((runs / "three/b/seed-1/manifest.json").string()), &error);
  ASSERT_TRUE(manifest) << error;
  EXPECT_EQ(manifest->run_name, "three/b/seed-1");
  EXPECT_EQ(manifest->experiment, "three");
  EXPECT_EQ(manifest->variant, "b");
  EXPECT_EQ(manifest->seed_index, 1);
  EXPECT_EQ(manifest->copied_from, "one/b/seed-1");
  EXPECT_EQ(manifest->status, srl::runtime::RunStatus::kCompleted);
  EXPECT_EQ(ReadFile((scratch_ / "res/three/results.md").string()).find("not run"),
            std::string::npos);
  r = Srl("batch exp --out res");
  EXPECT_NE(r.err.find("srl batch: 0 jobs executed, 17 up to date"), std::string::npos) << r.err;
  // The first run of a key, lost, comes back from a twin that is done.
  fs::remove_all(runs / "one/a/seed-0");
  r = Srl("batch exp --out res");
  EXPECT_NE(r.err.find("run one/a/seed-0 copied from three/a/seed-0\n"), std::string::npos)
      << r.err;
  EXPECT_EQ(Starts()["one/a/seed-0"], 0);

  // Shards compute the runs that are no copy, each once; the aggregating batch copies.
  for (int k = 1; k <= 3; ++k) {
    r = Srl("batch exp --out sharded --quiet --shard " + std::to_string(k) + "/3");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Starts("sharded"), kEveryRunOnce);
  ASSERT_EQ(Srl("batch exp --out sharded --quiet").exit_code, 0);
  EXPECT_EQ(DeterministicFiles("sharded"), DeterministicFiles("res"));
}

TEST_F(BatchCliTest, MpirunRanksShareTheRuns) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const Result r = Shell("mpirun -n 2 --oversubscribe --allow-run-as-root " +
                         std::string(SRL_BINARY) + " batch exp --out res --quiet --shard auto");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Starts(), kEveryRunOnce);
}

// Starts `srl batch ARGS` in the scratch folder as the leader of its own process group, so
// that the batch and its workers can be killed together, as when a node goes down.
pid_t StartBatch(const fs::path& folder, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(folder.c_str()) != 0) _exit(127);
    const int null = open("/dev/null", O_RDWR);
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    std::vector<char*> argv = {const_cast<char*>(SRL_BINARY), const_cast<char*>("batch")};
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execv(SRL_BINARY, argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

int WaitExitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Every manifest.json and curve.csv under `folder` parses: no file is ever half-written.
void ExpectNoCorruptFile(const fs::path& folder) {
  if (!fs::exists(folder)) return;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    std::string error;
    const std::string name = entry.path().filename().string();
    if (name == "manifest.json") {
      EXPECT_TRUE(srl::runtime::ParseManifestJson(ReadFile(entry.path().string()), &error))
          << entry.path() << ": " << error;
    } else if (name == "curve.csv") {
      EXPECT_TRUE(srl::runtime::ParseCurveCsv(ReadFile(entry.path().string()), &error))
          << entry.path() << ": " << error;
    }
  }
}

using BatchCrashSlowTest = BatchCliTest;

TEST_F(BatchCrashSlowTest, KilledAtRandomMomentsThenResumedGivesTheUninterruptedResults) {
  // three repeats one: its runs are copied, and copies are killed part-way too.
  WriteFileAtomically((scratch_ / "exp/three.srl").string(), Experiment("three", 3));
  ASSERT_EQ(Srl("batch exp --out reference -j 2 --quiet").exit_code, 0);
  srl::runtime::Rng rng = srl::runtime::MakeStream(20261214, "kill moments");
  for (int kill = 0; kill < 10; ++kill) {
    const pid_t batch = StartBatch(scratch_, {"exp", "--out", "res", "-j", "2", "--quiet"});
    std::this_thread::sleep_for(std::chrono::milliseconds(srl::runtime::UniformInt(rng, 20, 700)));
    ::kill(-batch, SIGKILL);
    WaitExitCode(batch);
    ExpectNoCorruptFile(scratch_ / "res");
  }
  const Result r = Srl("batch exp --out res -j 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectNoCorruptFile(scratch_ / "res");
  EXPECT_EQ(DeterministicFiles("res"), DeterministicFiles("reference"));
  EXPECT_NE(Srl("batch exp --out res").err.find("0 jobs executed"), std::string::npos);
}

TEST_F(BatchCliTest, InterruptStopsWorkersAndExits130ThenTheNextBatchFinishes) {
  const pid_t batch = StartBatch(scratch_, {"exp", "--out", "res", "--quiet"});
  // Interrupt once the first worker has started.
  const fs::path first_log = scratch_ / "res/runs/one/a/seed-0/log.txt";
  for (int wait = 0; wait < 400 && !fs::exists(first_log); ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(batch, SIGINT);
  EXPECT_EQ(WaitExitCode(batch), 130);
  EXPECT_EQ(::kill(-batch, 0), -1) << "a worker outlived the batch";
  ExpectNoCorruptFile(scratch_ / "res");
  const Result r = Srl("batch exp --out res -j 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::map<std::string, int> starts = Starts();
  EXPECT_EQ(starts.size(), 8u);
}

TEST_F(BatchCliTest, FailedRunIsRecordedNotRetriedAndShownInItsTable) {
  // A reward weight of 1e308 is in the checker's range, but the rewards overflow: the run
  // fails with a stage error, the other variant completes.
  WriteFileAtomically((scratch_ / "failing/f.srl").string(),
                      Experiment("f", 3, "variant broken {\n  pendulum.angle_weight = 1e308\n}\n"));
  Result r = Srl("batch failing --out res -j 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("srl batch: error: f/broken/seed-0: failed"),
            std::string::npos)
      << r.err;
  const std::string table = ReadFile((scratch_ / "res/f/results.md").string());
  EXPECT_NE(table.find("| f/broken | 2 | n/a (2 of 2 runs failed) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| f/a | 2 | -"), std::string::npos) << table;
  r = Srl("batch failing --out res");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("0 jobs executed"), std::string::npos) << r.err;
  EXPECT_EQ(Starts()["f/broken/seed-1"], 1);
  // A shard reports the failure but exits 0: a failed run is a result.
  EXPECT_EQ(Srl("batch failing --out res --shard 1/1 --quiet").exit_code, 0);
  r = Srl("batch failing --out res --retry-failed --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(Starts()["f/broken/seed-1"], 2);
  EXPECT_EQ(Starts()["f/a/seed-1"], 1);
}

TEST_F(BatchCliTest, RunLockedByAnotherBatchIsLeftToIt) {
  const fs::path folder = scratch_ / "res/runs/two/b/seed-0";
  fs::create_directories(folder);
  const int lock = open((folder / "batch.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(flock(lock, LOCK_EX | LOCK_NB), 0);
  Result r = Srl("batch exp --out res -j 2 --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("two/b/seed-0: being run by another batch"), std::string::npos) << r.err;
  EXPECT_EQ(Starts().count("two/b/seed-0"), 0u);
  close(lock);
  r = Srl("batch exp --out res --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Starts(), kEveryRunOnce);
}

TEST_F(BatchCliTest, LatentFigureDrawsTheLatentCsvOfItsVariantsFirstSeed) {
  std::string vae = ReadFile(std::string(SRL_SOURCE_DIR) + "/experiments/tiny/vae.srl");
  const std::string include = "include \"../base.srl\"";
  ASSERT_NE(vae.find(include), std::string::npos);
  // The copy's folder is its root: base.srl comes from the repository through --include-dir,
  // which the workers must get too.
  vae.replace(vae.find(include), include.size(), "include \"base.srl\"");
  vae +=
      "variant three {\n  vae.latent = 3\n}\n"
      "figure z {\n  kind = latent\n  latent_of = three\n  title = \"VAE, 3 latent\"\n}\n";
  WriteFileAtomically((scratch_ / "latent/vae.srl").string(), vae);
  const std::string include_dir = " --include-dir " + std::string(SRL_SOURCE_DIR) + "/experiments";
  EXPECT_EQ(Srl("batch latent --out res").exit_code, 2);  // base.srl is outside the root
  Result r = Srl("batch latent --out res" + include_dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadFile((scratch_ / "res/runs/tiny_vae/three/seed-0/log.txt").string())
                .find(include_dir),
            std::string::npos);
  EXPECT_TRUE(fs::exists(scratch_ / "res/runs/tiny_vae/three/seed-0/latent.csv"));
  const std::string svg = ReadFile((scratch_ / "res/tiny_vae/z.svg").string());
  EXPECT_NE(svg.find("VAE, 3 latent"), std::string::npos);
  EXPECT_TRUE(fs::exists(scratch_ / "res/tiny_vae/z.png"));
  r = Srl("batch latent --out res" + include_dir);
  EXPECT_NE(r.err.find("0 jobs executed"), std::string::npos) << r.err;
}

TEST_F(BatchCliTest, EmitSlurmScriptSubmitsAnArrayWhoseTasksShareTheRuns) {
  const Result r = Srl("batch exp --out res --emit slurm");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("#SBATCH --array=1-8\n"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(scratch_ / "res"));
  WriteFileAtomically((scratch_ / "batch.sh").string(), r.out);
  // A stand-in sbatch that records its arguments and answers with a job id.
  WriteFileAtomically((scratch_ / "bin/sbatch").string(),
                      "#!/bin/bash\necho \"$*\" >> sbatch.calls\necho 41\n");
  fs::permissions(scratch_ / "bin/sbatch", fs::perms::owner_all);
  Result submit = Shell("PATH=" + (scratch_ / "bin").string() + ":$PATH bash batch.sh");
  EXPECT_EQ(submit.exit_code, 0) << submit.err;
  const std::string calls = ReadFile((scratch_ / "sbatch.calls").string());
  EXPECT_EQ(calls.rfind("--parsable --output=res/slurm/%A_%a.log batch.sh\n"
                        "--parsable --dependency=afterany:41 ",
                        0),
            0u)
      << calls;
  EXPECT_EQ(submit.out, "submitted job array 41 and its aggregation, job 41\n");
  // The aggregation's command line is quoted word by word (printf %q), then split by sh.
  EXPECT_NE(calls.find("--wrap " + std::string(SRL_BINARY) + " batch exp --out res \n"),
            std::string::npos)
      << calls;
  // The eight array tasks as Slurm would start them, then the aggregation.
  for (int task = 1; task <= 8; ++task) {
    const Result t = Shell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                           " SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=8 bash batch.sh");
    EXPECT_EQ(t.exit_code, 0) << t.err;
  }
  EXPECT_EQ(Starts(), kEveryRunOnce);
  const Result aggregate = Srl("batch exp --out res");
  EXPECT_EQ(aggregate.exit_code, 0) << aggregate.err;
  EXPECT_NE(aggregate.err.find("4 jobs executed, 8 up to date"), std::string::npos);
}

TEST_F(BatchCliTest, EmitSlurmPassesIncludeDirsToTheTasks) {
  fs::create_directories(scratch_ / "shared");
  const Result r = Srl("batch exp --out res --emit slurm --include-dir shared");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Absolute, so that a task started in another folder reads the same one.
  const std::string shared = (fs::canonical(scratch_) / "shared").string();
  EXPECT_NE(r.out.find("args=('exp' '--include-dir' '" + shared + "' '--out' 'res')"),
            std::string::npos)
      << r.out;
}

TEST_F(BatchCliTest, FileOfTheFolderLinkingOutsideIsNotRead) {
  const std::string secret = "SECRET_c4e8_MUST_NOT_LEAK";
  WriteFileAtomically((scratch_ / "outside/secret.srl").string(), secret + " {{{\n");
  fs::create_symlink(scratch_ / "outside/secret.srl", scratch_ / "exp/linked.srl");
  const Result r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exp/linked.srl' is a symbolic link to outside 'exp'; not read"),
            std::string::npos)
      << r.err;
  EXPECT_EQ((r.out + r.err).find(secret), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch_ / "res"));
}

}  // namespace
