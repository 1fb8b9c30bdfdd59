// `srl batch` on tiny experiments with claims: the claims files of each experiment and of all,
// their freshness, and that a hand edit of a claims file is undone by the next batch.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "runtime/core/atomic_file.h"

namespace {

namespace fs = std::filesystem;
using srl::runtime::ReadFile;
using srl::runtime::WriteFileAtomically;

// Two variants of three seeds on the true pendulum state (six runs of about 0.1 s) and two
// claims; `title` changes only the claims' text.
std::string Experiment(const std::string& name, const std::string& title, int seed = 1) {
  return "experiment " + name + " {\n  seed = " + std::to_string(seed) +
         "\n  seeds = 3\n  iterations = 2\n}\n"
         "world pendulum {\n  max_steps = 30\n}\n"
         "sensor state {\n  sees = pendulum\n}\n"
         "learner npreps {\n  features = state\n  initial_rollouts = 4\n  rollouts = 2\n"
         "  cv_evaluations = 5\n  rff_features = 20\n}\n"
         "evaluate {\n  rollouts = 3\n}\n"
         "variant a {}\n"
         "variant b {\n  npreps.rollouts = 3\n}\n"
         "claim b_beats_a {\n  paper = \"II: more roll-outs per update learn faster\"\n"
         "  better = b\n  than = a\n  title = \"" +
         title +
         "\"\n}\n"
         "claim early {\n  paper = \"II: and sooner\"\n  better = b\n  than = [a]\n"
         "  metric = after\n  after = 6 rollouts\n}\n";
}

class BatchClaimsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-batch-claims-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "exp");
    WriteFileAtomically((scratch_ / "exp/one.srl").string(), Experiment("one", "b first"));
    WriteFileAtomically((scratch_ / "exp/two.srl").string(), Experiment("two", "b again", 2));
  }
  void TearDown() override { fs::remove_all(scratch_); }

  struct Result {
    int exit_code = -1;
    std::string out, err;
  };
  // Runs `srl ARGS` in the scratch folder.
  Result Srl(const std::string& args) {
    const fs::path out = scratch_ / "stdout", err = scratch_ / "stderr";
    const std::string command = "cd " + scratch_.string() + " && " + SRL_BINARY + " " + args +
                                " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = ReadFile(out.string());
    result.err = ReadFile(err.string());
    return result;
  }
  std::string Read(const std::string& file) { return ReadFile((scratch_ / file).string()); }

  fs::path scratch_;
};

TEST_F(BatchClaimsTest, ClaimsFilesAreWrittenPerExperimentAndForAll) {
  Result r = Srl("batch exp --out res --dry-run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("* table one/results  missing\n* claims one/claims  missing\n"
                       "* table two/results  missing\n* claims two/claims  missing\n"
                       "* claims claims.md  missing\n* index README.md  missing\n"),
            std::string::npos)
      << r.out;
  r = Srl("batch exp --out res --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = Read("res/one/claims.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "experiment,claim,title,paper,better,other,metric,n,planned,seeds,mean_difference,std,"
            "t_p,wilcoxon_p,verdict");
  // One row per claim and compared variant, the three seeds paired, a verdict of the rule.
  const std::regex row(
      "one,b_beats_a,b first,II: more roll-outs per update learn faster,b,a,final,3,3,0 1 2,"
      "-?[0-9]+\\.[0-9]{6},[0-9]+\\.[0-9]{6},[0-9.e-]+,[0-9.e-]+,\"?(reproduced|same direction, "
      "not significant|no difference|opposite direction, not significant|contradicted)\"?\n"
      "one,early,,II: and sooner,b,a,after 6 rollouts,3,3,0 1 2,.*\n");
  EXPECT_TRUE(std::regex_search(csv, row)) << csv;
  const std::string md = Read("res/one/claims.md");
  EXPECT_NE(md.find("# Claims of one\n"), std::string::npos) << md;
  EXPECT_NE(md.find("## b_beats_a: b first\n\nPaper: II: more roll-outs per update learn faster\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| b | a | after 6 rollouts | 3 | 0, 1, 2 | "), std::string::npos) << md;
  // The claims of all: the rows of both experiments, in file order.
  const std::string all = Read("res/claims.csv");
  EXPECT_EQ(all, csv + Read("res/two/claims.csv").substr(csv.find('\n') + 1));
  EXPECT_NE(Read("res/claims.md").find("| two | early | b | a | after 6 rollouts | 3 | "),
            std::string::npos);
  const std::string readme = Read("res/README.md");
  EXPECT_NE(readme.find("[claims.md](claims.md), [csv](claims.csv)"), std::string::npos) << readme;
  EXPECT_NE(readme.find("| claims: [md](one/claims.md), [csv](one/claims.csv) | claims "
                        "b_beats_a, early | II: more roll-outs per update learn faster; II: and "
                        "sooner |"),
            std::string::npos)
      << readme;
  r = Srl("batch exp --out res --dry-run");
  EXPECT_NE(r.out.find("\n0 of 18 jobs to execute (0 runs, ~0s of one core)\n"), std::string::npos)
      << r.out;
}

TEST_F(BatchClaimsTest, StaleWhenTheClaimChangesAndAHandEditIsUndone) {
  ASSERT_EQ(Srl("batch exp --out res --quiet").exit_code, 0);
  const std::string md = Read("res/one/claims.md"), all = Read("res/claims.csv");
  Result r = Srl("batch exp --out res");
  EXPECT_NE(r.err.find("srl batch: 0 jobs executed, 18 up to date"), std::string::npos) << r.err;

  // A number edited by hand: the file no longer has the bytes its key file records.
  std::string edited = md;
  const size_t digit = edited.find_first_of("0123456789", edited.find("| b | a | final | "));
  ASSERT_NE(digit, std::string::npos);
  edited[digit] = edited[digit] == '9' ? '8' : '9';
  WriteFileAtomically((scratch_ / "res/one/claims.md").string(), edited);
  r = Srl("batch exp --out res --dry-run");
  EXPECT_NE(r.out.find("* claims one/claims  stale (claims.md changed since it was written)\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n1 of 18 jobs to execute (0 runs, "), std::string::npos) << r.out;
  r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("srl batch: 1 jobs executed, 17 up to date"), std::string::npos) << r.err;
  EXPECT_EQ(Read("res/one/claims.md"), md);

  // An edited claim makes its experiment's claims, the claims of all and the index stale, and
  // runs nothing.
  WriteFileAtomically((scratch_ / "exp/one.srl").string(), Experiment("one", "b wins"));
  r = Srl("batch exp --out res --dry-run");
  EXPECT_NE(
      r.out.find("* claims one/claims  stale (inputs changed)\n"
                 "  table two/results  fresh\n  claims two/claims  fresh\n"
                 "* claims claims.md  stale (inputs changed)\n"
                 "* index README.md  stale (inputs changed)\n3 of 18 jobs to execute (0 runs"),
      std::string::npos)
      << r.out;
  r = Srl("batch exp --out res");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("srl batch: 3 jobs executed, 15 up to date"), std::string::npos) << r.err;
  EXPECT_NE(Read("res/one/claims.md").find("## b_beats_a: b wins\n"), std::string::npos);
  EXPECT_NE(Read("res/claims.csv").find("one,b_beats_a,b wins,"), std::string::npos);
  EXPECT_EQ(Read("res/claims.csv").find("one,b_beats_a,b first,"), std::string::npos);
  EXPECT_NE(Read("res/claims.csv"), all);
}

TEST_F(BatchClaimsTest, QuickBatchHasTooFewSeedsAndCurvesTooShortForAfter) {
  // --quick: one seed, one update, so the curves end after 4 roll-outs, before 6.
  ASSERT_EQ(Srl("batch exp/one.srl --out res --quick --quiet").exit_code, 0);
  const std::string csv = Read("res/one/claims.csv");
  EXPECT_NE(csv.find(",b,a,final,1,1,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",b,a,after 6 rollouts,0,1,,,,,,too few seeds\n"), std::string::npos) << csv;
  const std::string md = Read("res/one/claims.md");
  EXPECT_NE(md.find("| b | a | after 6 rollouts | 0 of 1 | — | n/a | n/a | n/a | n/a | too few "
                    "seeds |\n"),
            std::string::npos)
      << md;
}

}  // namespace
