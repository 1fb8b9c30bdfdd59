// End to end: an experiment file cannot make srl read a file outside its root. Every command
// that loads experiments refuses each way out with exit code 2, and the marker written into
// the file outside never appears on standard output or error.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/core/atomic_file.h"

namespace {

namespace fs = std::filesystem;
using srl::runtime::WriteFileAtomically;

constexpr char kSecret[] = "SECRET_51d0e2_MUST_NOT_LEAK";

// The smallest experiment that runs in a fraction of a second (true state, tiny learner).
constexpr char kExperiment[] =
    "experiment t {\n  seeds = 1\n  iterations = 1\n}\n"
    "world pendulum {\n  max_steps = 10\n}\n"
    "sensor state {\n  sees = pendulum\n}\n"
    "learner npreps {\n  features = state\n  initial_rollouts = 2\n  rollouts = 2\n"
    "  cv_evaluations = 3\n  rff_features = 10\n}\n"
    "evaluate {\n  rollouts = 2\n}\n";

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class IncludeRootCliTest : public ::testing::Test {
 protected:
  // scratch/outside/secret.srl   the file no include may reach (not valid srl: a read of it
  //                              would be quoted in a syntax error)
  // scratch/exp/                 the experiments; no .srl-root above, so each file's folder
  //                              is its root
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-include-cli-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "exp");
    scratch_ = fs::canonical(scratch_);
    Write("outside/secret.srl", std::string(kSecret) + " {{{\n");
  }
  void TearDown() override { fs::remove_all(scratch_); }

  void Write(const std::string& relative, const std::string& text) {
    fs::create_directories((scratch_ / relative).parent_path());
    WriteFileAtomically((scratch_ / relative).string(), text);
  }
  std::string Path(const std::string& relative) const { return (scratch_ / relative).string(); }

  // Runs `srl ARGS` from the repository root; fails the test if the secret shows up.
  Result Srl(const std::string& args) {
    const fs::path out = scratch_ / "stdout", err = scratch_ / "stderr";
    const std::string command = std::string(SRL_BINARY) + " " + args + " >" + out.string() + " 2>" +
                                err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = Slurp(out);
    result.err = Slurp(err);
    EXPECT_EQ(result.out.find(kSecret), std::string::npos) << args << "\n" << result.out;
    EXPECT_EQ(result.err.find(kSecret), std::string::npos) << args << "\n" << result.err;
    return result;
  }

  // Every command that loads `file` must refuse it with exit code 2.
  void ExpectEveryCommandRefuses(const std::string& file, const std::string& message) {
    const std::string out = Path("out");
    for (const std::string& command :
         {"check " + file, "graph " + file, "run " + file + " --quiet --out " + out,
          "simulate " + file + " --steps 2 --out " + out, "batch " + file + " --out " + out}) {
      const Result r = Srl(command);
      EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
      EXPECT_NE(r.err.find(message), std::string::npos) << command << "\n" << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing may run";
  }

  fs::path scratch_;
};

TEST_F(IncludeRootCliTest, DotDotOutOfTheRootIsRefusedWithALocatedDiagnostic) {
  Write("exp/main.srl",
        "# Reaches outside.\ninclude \"../outside/secret.srl\"\n" + std::string(kExperiment));
  const Result r = Srl("check " + Path("exp/main.srl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  const std::string at = Path("exp/main.srl") + ":2:9: ", root = "'" + Path("exp") + "'";
  const std::string expected =
      at + "error: include path '../outside/secret.srl' leads outside the experiment root " + root +
      "\n" +
      "  include \"../outside/secret.srl\"\n"
      "          ^~~~~~~~~~~~~~~~~~~~~~~\n" +
      at + "note: an include names a file by a relative path that stays inside the experiment " +
      "root " + root +
      " (the nearest folder above the main file that holds a .srl-root file, else the main "
      "file's folder) or inside a folder given with --include-dir\n";
  EXPECT_EQ(r.err, expected);
  ExpectEveryCommandRefuses(Path("exp/main.srl"), "leads outside the experiment root");
}

TEST_F(IncludeRootCliTest, AbsolutePathIsRefused) {
  Write("exp/main.srl", "include \"" + Path("outside/secret.srl") + "\"\n" + kExperiment);
  ExpectEveryCommandRefuses(Path("exp/main.srl"), "is absolute; includes are relative");
  Write("exp/passwd.srl", "include \"/etc/passwd\"\n" + std::string(kExperiment));
  const Result r = Srl("check " + Path("exp/passwd.srl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.find("root:"), std::string::npos) << r.err;  // no line of /etc/passwd
}

TEST_F(IncludeRootCliTest, SymlinkToOutsideIsRefused) {
  fs::create_symlink(Path("outside/secret.srl"), Path("exp/world.srl"));
  Write("exp/main.srl", "include \"world.srl\"\n" + std::string(kExperiment));
  ExpectEveryCommandRefuses(Path("exp/main.srl"), "through a symbolic link");
}

TEST_F(IncludeRootCliTest, ChainOfIncludesIsCheckedAtEveryStep) {
  Write("exp/lib/a.srl", "include \"b.srl\"\n");
  Write("exp/lib/b.srl", "include \"../../outside/secret.srl\"\n");
  Write("exp/main.srl", "include \"lib/a.srl\"\n" + std::string(kExperiment));
  ExpectEveryCommandRefuses(Path("exp/main.srl"), Path("exp/lib/b.srl") +
                                                      ":1:9: error: include path "
                                                      "'../../outside/secret.srl' leads outside");
}

TEST_F(IncludeRootCliTest, SetCannotNameAnInclude) {
  Write("exp/main.srl", kExperiment);
  const std::string set = "--set 'include \"" + Path("outside/secret.srl") + "\"'";
  const Result r = Srl("check " + Path("exp/main.srl") + " " + set);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("<command line>:1:1: error: an override is written 'block.key=value'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(
      Srl("run " + Path("exp/main.srl") + " --quiet --out " + Path("out") + " " + set).exit_code,
      2);
}

TEST_F(IncludeRootCliTest, IncludeDirAdmitsAnOutsideFolder) {
  Write("shared/evaluate.srl", "evaluate.rollouts = 3\n");
  Write("exp/main.srl", "include \"evaluate.srl\"\n" + std::string(kExperiment));
  EXPECT_EQ(Srl("check " + Path("exp/main.srl")).exit_code, 2);
  const std::string dir = " --include-dir " + Path("shared");
  for (const std::string command : {"check", "graph"}) {
    const Result r = Srl(command + " " + Path("exp/main.srl") + dir);
    EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.err;
  }
  const Result r = Srl("run " + Path("exp/main.srl") + " --quiet --out " + Path("out") + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const Result sim =
      Srl("simulate " + Path("exp/main.srl") + " --steps 2 --out " + Path("sim") + dir);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

TEST_F(IncludeRootCliTest, IncludeDirMustBeAFolder) {
  Write("exp/main.srl", kExperiment);
  for (const std::string command : {"check", "fmt", "graph", "run", "simulate", "batch"}) {
    const Result r =
        Srl(command + " " + Path("exp/main.srl") + " --include-dir " + Path("no_such_folder"));
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_EQ(r.err, "srl " + command + ": error: --include-dir '" + Path("no_such_folder") +
                         "': no such folder\n");
  }
}

TEST_F(IncludeRootCliTest, ExperimentsFolderCopiedOutsideTheCheckoutStillChecks) {
  // experiments/.srl-root makes the folder its own root, so `include "../base.srl"` in
  // experiments/tiny/ works wherever the folder is copied.
  fs::create_directories(scratch_ / "copy");
  fs::copy(fs::path(SRL_SOURCE_DIR) / "experiments", scratch_ / "copy/experiments",
           fs::copy_options::recursive);
  const Result r = Srl("check " + Path("copy/experiments/tiny/vae.srl") + " " +
                       Path("copy/experiments/tiny/variants.srl") + " " +
                       Path("copy/experiments/tiny/pendulum_state.srl"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  fs::remove(scratch_ / "copy/experiments/.srl-root");
  EXPECT_EQ(Srl("check " + Path("copy/experiments/tiny/vae.srl")).exit_code, 2);
}

}  // namespace
