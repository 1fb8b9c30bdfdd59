// Runs the srl binary as a user would and compares exit codes and output with golden files
// in tests/cli/testdata/ (SRL_UPDATE_GOLDEN=1 rewrites them).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "lang/frontend.h"
#include "runtime/core/atomic_file.h"
#include "runtime/graph/component_graph.h"
#include "runtime/run/run_folder_lock.h"
#include "runtime/run/run_setup.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() / ("srl-cli-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  // Runs `srl ARGS` through the shell from the repository root (the working directory).
  Result Srl(const std::string& args) {
    const fs::path out = scratch_ / "stdout", err = scratch_ / "stderr";
    const std::string command = std::string(SRL_BINARY) + " " + args + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = Slurp(out);
    result.err = Slurp(err);
    return result;
  }

  void ExpectGolden(const std::string& text, const std::string& name) {
    const fs::path path = fs::path("tests/cli/testdata") / name;
    if (std::getenv("SRL_UPDATE_GOLDEN")) {
      srl::runtime::WriteFileAtomically(path.string(), text);
      return;
    }
    ASSERT_TRUE(fs::exists(path)) << "missing golden file " << path;
    EXPECT_EQ(text, Slurp(path)) << "golden file " << path;
  }

  fs::path scratch_;
};

TEST_F(CliTest, NoArgumentsPrintsUsageAndExitsTwo) {
  const Result r = Srl("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("usage: srl COMMAND"), std::string::npos);
}

TEST_F(CliTest, HelpListsEveryCommand) {
  const Result r = Srl("--help");
  EXPECT_EQ(r.exit_code, 0);
  ExpectGolden(r.out, "help.golden.stdout");
}

TEST_F(CliTest, VersionNamesTheBuild) {
  const Result r = Srl("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("srl 0.1.0 (", 0), 0u) << r.out;
}

TEST_F(CliTest, MisspelledCommandSuggestsTheNearest) {
  const Result r = Srl("chek experiments/pendulum.srl");
  EXPECT_EQ(r.exit_code, 2);
  ExpectGolden(r.err, "misspelled_command.golden.stderr");
}

TEST_F(CliTest, MisspelledOptionSuggestsTheNearest) {
  const Result r = Srl("check --lst experiments/pendulum.srl");
  EXPECT_EQ(r.exit_code, 2);
  ExpectGolden(r.err, "misspelled_option.golden.stderr");
}

TEST_F(CliTest, EveryCommandHasHelp) {
  for (const char* command : {"run", "check", "fmt", "graph", "simulate", "batch"}) {
    const Result r = Srl(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find(std::string("usage: srl ") + command), std::string::npos) << command;
    EXPECT_NE(r.out.find("examples:"), std::string::npos) << command;
  }
}

// Each command's help, and its error when the files are missing (the same text for every
// command's flags is parsed in one place: cli/commands.cc).
TEST_F(CliTest, EveryCommandsHelpAndMissingFileErrorAreGolden) {
  for (const std::string command : {"run", "check", "fmt", "graph", "simulate", "batch"}) {
    const Result help = Srl(command + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_EQ(help.err, "") << command;
    ExpectGolden(help.out, "help_" + command + ".golden.stdout");
    const Result bare = Srl(command);
    EXPECT_EQ(bare.exit_code, 2) << command;
    EXPECT_EQ(bare.out, "") << command;
    ExpectGolden(bare.err, "no_file_" + command + ".golden.stderr");
  }
}

TEST_F(CliTest, CheckReportsEveryErrorOfAFileAtOnce) {
  const Result r = Srl("check tests/cli/testdata/bad_units.srl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  ExpectGolden(r.err, "bad_units.golden.stderr");
}

TEST_F(CliTest, CheckAcceptsEveryExperimentOfTheRepository) {
  const Result r = Srl("check experiments/*.srl experiments/tiny/*.srl");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST_F(CliTest, CheckOfAMissingFileIsBadInput) {
  const Result r = Srl("check no/such/file.srl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no/such/file.srl"), std::string::npos) << r.err;
}

TEST_F(CliTest, CheckListShowsTheExpandedRuns) {
  const Result r = Srl("check --list experiments/tiny/variants.srl");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectGolden(r.out, "variants_list.golden.stdout");
}

TEST_F(CliTest, SetOverrideIsCheckedLikeTheFile) {
  const Result r = Srl("check experiments/tiny/pendulum_state.srl --set npreps.epsilom=0.3");
  EXPECT_EQ(r.exit_code, 2);
  ExpectGolden(r.err, "bad_override.golden.stderr");
}

TEST_F(CliTest, FmtCheckPassesOnTheRepositoryExperiments) {
  const Result r = Srl("fmt --check experiments/*.srl experiments/tiny/*.srl");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST_F(CliTest, FmtCheckFlagsAFileOutOfLayout) {
  const fs::path file = scratch_ / "messy.srl";
  srl::runtime::WriteFileAtomically(file.string(), "experiment   x{seeds=1}\n");
  const Result r = Srl("fmt --check " + file.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, file.string() + "\n");
}

TEST_F(CliTest, GraphPrintsDotWithPortSizes) {
  const Result r = Srl("graph experiments/tiny/vae.srl");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectGolden(r.out, "tiny_vae.golden.dot");
}

// `srl check` and `srl graph` compile each run with CompileGraph; `srl run` builds its
// components from the graph it compiles the same way (BuildRunSetup): for every experiment
// of experiments/, the graph that `srl graph` draws is the one the run is built from.
TEST_F(CliTest, GraphDrawsTheGraphTheRunIsBuiltFrom) {
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator("experiments")) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".srl" || !srl::lang::DeclaresExperiment(path)) continue;
    const Result r = Srl("graph " + path);
    ASSERT_EQ(r.exit_code, 0) << path << ": " << r.err;
    srl::lang::SourceSet sources;
    srl::lang::DiagnosticSink sink;
    const auto experiment = srl::lang::LoadExperiment(path, {}, sources, sink);
    ASSERT_TRUE(experiment) << path;
    const srl::runtime::RunSetup setup = srl::runtime::BuildRunSetup(experiment->runs.front());
    EXPECT_EQ(srl::runtime::GraphToDot(setup.graph), r.out) << path;
    EXPECT_EQ(setup.world->state_size(), setup.graph.nodes[0].outputs[0].size) << path;
    EXPECT_EQ(setup.sensor->observation_size(),
              setup.graph.OutputSize(setup.graph.FindKeyword("sensor")->name, "observation"))
        << path;
    ++compared;
  }
  EXPECT_GT(compared, 8);
}

TEST_F(CliTest, GraphReportsASizeMismatchNamingBothEnds) {
  const Result r = Srl("graph experiments/tiny/vae.srl --set vae.latent=200");
  EXPECT_EQ(r.exit_code, 2);
  ExpectGolden(r.err, "size_mismatch.golden.stderr");
}

// The first run goes through two worker processes, the second runs one run after another in
// this process: the records must not depend on which.
TEST_F(CliTest, RunWritesRecordsAndASummaryAndIsReproducible) {
  const std::string a = (scratch_ / "a").string(), b = (scratch_ / "b").string();
  const Result first = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 2 --out " + a);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("| tiny_pendulum_state | 2 |"), std::string::npos) << first.out;
  const Result second = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 1 --out " + b);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  for (const char* seed : {"seed-0", "seed-1"}) {
    const std::string run = std::string("/tiny_pendulum_state/") + seed;
    for (const char* file : {"/curve.csv", "/manifest.json", "/timings.csv", "/checkpoint.bin"})
      EXPECT_TRUE(fs::exists(a + run + file)) << run << file;
    EXPECT_EQ(Slurp(a + run + "/curve.csv"), Slurp(b + run + "/curve.csv"));
  }
  EXPECT_EQ(first.out, second.out);
  EXPECT_EQ(Slurp(a + "/tiny_pendulum_state/summary.md"), Slurp(b + "/tiny_pendulum_state/summary.md"));
}

// A run whose folder another process holds stops (exit 4); the job's summary would list it
// as not run yet, so summary.md keeps what the complete job wrote, in one process or in workers.
TEST_F(CliTest, AStoppedRunLeavesTheSummaryAsItWas) {
  const std::string out = (scratch_ / "held").string();
  const Result complete = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 1 --out " + out);
  ASSERT_EQ(complete.exit_code, 0) << complete.err;
  const std::string summary = out + "/tiny_pendulum_state/summary.md";
  const std::string written = Slurp(summary);
  ASSERT_NE(written.find("| tiny_pendulum_state | 2 |"), std::string::npos) << written;
  const srl::runtime::RunFolderLock other(out + "/tiny_pendulum_state/seed-1");
  for (const char* jobs : {"1", "2"}) {
    const Result stopped =
        Srl("run experiments/tiny/pendulum_state.srl --quiet -j " + std::string(jobs) + " --out " + out);
    EXPECT_EQ(stopped.exit_code, 4) << jobs << stopped.err;
    EXPECT_NE(stopped.err.find("seed-1 is being run by another process"), std::string::npos)
        << stopped.err;
    EXPECT_NE(stopped.err.find(summary + " not written: 1 of 2 runs stopped"), std::string::npos)
        << stopped.err;
    EXPECT_EQ(Slurp(summary), written) << "-j " << jobs;
  }
}

// A batch's worker is told the key of the run the batch planned; a file edited since gives
// another key, and the worker runs nothing.
TEST_F(CliTest, RunRefusesARunWhoseKeyIsNotThePlannedOne) {
  const std::string out = (scratch_ / "keyed").string();
  const Result edited = Srl("run experiments/tiny/pendulum_state.srl --run tiny_pendulum_state/seed-0 "
                            "--run-key 0123456789abcdef --out " + out);
  EXPECT_EQ(edited.exit_code, 2);
  const std::string expected_start = "srl run: error: tiny_pendulum_state/seed-0: "
                                     "experiments/tiny/pendulum_state.srl is not what was planned: "
                                     "the run's key is ";
  EXPECT_EQ(edited.err.rfind(expected_start, 0), 0u) << edited.err;
  EXPECT_NE(edited.err.find(", not 0123456789abcdef (the file or a file it includes changed since)"),
            std::string::npos)
      << edited.err;
  EXPECT_FALSE(fs::exists(out + "/tiny_pendulum_state/seed-0/curve.csv"));
  // The key it names is the one that runs.
  const std::string key = edited.err.substr(expected_start.size(), 16);
  const Result planned = Srl("run experiments/tiny/pendulum_state.srl --quiet --run "
                             "tiny_pendulum_state/seed-0 --run-key " + key + " --out " + out);
  EXPECT_EQ(planned.exit_code, 0) << planned.err;
  EXPECT_TRUE(fs::exists(out + "/tiny_pendulum_state/seed-0/curve.csv"));
  const Result unclear = Srl("run experiments/tiny/pendulum_state.srl --run-key " + key);
  EXPECT_EQ(unclear.exit_code, 2);
  EXPECT_EQ(unclear.err, "srl run: error: --run-key takes exactly one --run\n");
}

TEST_F(CliTest, ParallelRunPrintsTheWholeJobsProgress) {
  const Result run =
      Srl("run experiments/tiny/pendulum_state.srl -j 2 --out " + (scratch_ / "ok").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // No ETA before an update is done (iteration 0 is no measure of an update's cost); the
  // last line counts every run and every update.
  const std::string first_line = run.err.substr(0, run.err.find('\n'));
  EXPECT_NE(first_line.find("updates 0/4"), std::string::npos) << run.err;
  EXPECT_NE(first_line.find("ETA ?"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("[2/2 runs done, 0 running] updates 4/4"), std::string::npos) << run.err;
  EXPECT_TRUE(fs::exists(scratch_ / "ok/tiny_pendulum_state/seed-1/log.txt"));
}

TEST_F(CliTest, KilledRunResumesToTheSameRecords) {
  const std::string whole = (scratch_ / "whole").string(), killed = (scratch_ / "killed").string();
  const std::string args = "run experiments/tiny/pendulum_state.srl --quiet --set "
                           "experiment.iterations=5 --set experiment.seeds=1 --out ";
  ASSERT_EQ(Srl(args + whole).exit_code, 0);
  // Start the same run and kill -9 it once its first update is checkpointed.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);  // its own process group, so the kill reaches nothing else
    const int null = open("/dev/null", O_RDWR);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execl(SRL_BINARY, SRL_BINARY, "run", "experiments/tiny/pendulum_state.srl", "--quiet",
          "--set", "experiment.iterations=5", "--set", "experiment.seeds=1", "--out",
          killed.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path curve = fs::path(killed) / "tiny_pendulum_state/seed-0/curve.csv";
  for (int i = 0; i < 6000; ++i) {  // poll; a bound, not a timing assertion
    const std::string text = fs::exists(curve) ? Slurp(curve) : "";
    if (std::count(text.begin(), text.end(), '\n') >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  const std::string partial = Slurp(curve);
  // The kill must have landed part-way (header + 6 rows when complete), or nothing is tested.
  ASSERT_LT(std::count(partial.begin(), partial.end(), '\n'), 7) << partial;
  const Result resumed = Srl(args + killed);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(Slurp(fs::path(whole) / "tiny_pendulum_state/seed-0/curve.csv"), Slurp(curve));
}

TEST_F(CliTest, TactileTaskRunsEndToEnd) {
  const std::string out = (scratch_ / "tactile").string();
  const Result r = Srl("run experiments/tiny/tactile.srl --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string curve = Slurp(out + "/tiny_tactile/seed-0/curve.csv");
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 4) << curve;  // header + 3 rows
}

// Beside its summary a job draws its learning curves, and its last line says where both are.
TEST_F(CliTest, RunDrawsTheLearningCurvesAndSaysWhereTheOutputsAre) {
  const std::string out = (scratch_ / "curves").string();
  const Result r = Srl("run experiments/tiny/pendulum_state.srl --quiet -j 1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string folder = out + "/tiny_pendulum_state";
  EXPECT_TRUE(fs::exists(folder + "/curves.png"));
  const std::string svg = Slurp(folder + "/curves.svg");
  EXPECT_NE(svg.find(">tiny_pendulum_state (2 runs)</text>"), std::string::npos) << svg;
  EXPECT_NE(svg.find(">tiny_pendulum_state, mean policy (dashed: no exploration)</text>"),
            std::string::npos);
  const std::string last = "srl run: wrote " + folder + "/summary.md and the learning curves " +
                           folder + "/curves.png (.svg); each run's records are in " + folder +
                           "/.../seed-<k>/\n";
  ASSERT_GE(r.err.size(), last.size());
  EXPECT_EQ(r.err.substr(r.err.size() - last.size()), last) << r.err;
}

TEST_F(CliTest, RunOfAMissingFileIsBadInput) {
  const Result r = Srl("run no/such/file.srl");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(CliTest, SimulateWritesTrajectoryAndFrames) {
  const std::string out = (scratch_ / "sim").string();
  const Result r =
      Srl("simulate experiments/pendulum.srl --policy random --steps 30 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/trajectory.csv"));
  EXPECT_TRUE(fs::exists(out + "/contact_sheet.png"));
  EXPECT_TRUE(fs::exists(out + "/frames/frame-0029.png"));
  const std::string csv = Slurp(out + "/trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 31);  // header + 30 steps
}

}  // namespace
