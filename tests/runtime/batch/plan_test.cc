#include "runtime/batch/plan.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

using testing::ScratchTest;
using testing::TwoVariantExperiment;

class PlanTest : public ScratchTest {};

std::vector<std::string> Names(const BatchPlan& plan) {
  std::vector<std::string> names;
  for (const Job& job : plan.jobs)
    names.push_back(std::string(JobKindName(job.kind)) + " " + job.name);
  return names;
}

TEST_F(PlanTest, RunsOfSortedFilesThenTablesFiguresThenIndex) {
  const auto& second =
      Load("b.srl", TwoVariantExperiment("second", 1, "figure curves {\n  kind = curves\n}\n"));
  const auto& first =
      Load("a.srl", TwoVariantExperiment("first", 1, "table t {\n  metric = final\n}\n"));
  const BatchPlan plan = MakePlan({&second, &first}, "out");
  EXPECT_EQ(Names(plan), (std::vector<std::string>{"run first/a/seed-0", "run first/b/seed-0",
                                                   "run second/a/seed-0", "run second/b/seed-0",
                                                   "table first/t", "table second/results",
                                                   "figure second/curves", "index README.md"}));
  const Job& table = plan.jobs[4];
  EXPECT_EQ(table.inputs, (std::vector<int>{0, 1}));
  EXPECT_EQ(table.outputs,
            (std::vector<std::string>{"out/first/t.md", "out/first/t.csv", "out/first/t.tex"}));
  EXPECT_EQ(KeyFile(plan, table), "out/first/.keys/t.key");
  EXPECT_EQ(plan.jobs[6].outputs,
            (std::vector<std::string>{"out/second/curves.svg", "out/second/curves.png"}));
  EXPECT_EQ(plan.jobs[5].block.Symbol("metric"), "both");  // the default table
  EXPECT_EQ(plan.jobs[7].inputs, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(plan.jobs[0].outputs.front(), "out/runs/first/a/seed-0");
  EXPECT_EQ(plan.jobs[0].run->name, "first/a/seed-0");
}

TEST_F(PlanTest, LatentFigureReadsTheFirstSeedOfItsVariant) {
  const auto& e = Load("a.srl", TwoVariantExperiment("lat", 3,
                                                     "figure z {\n  kind = latent\n"
                                                     "  latent_of = b\n}\n"));
  const BatchPlan plan = MakePlan({&e}, "out");
  const Job& figure = plan.jobs[7];
  ASSERT_EQ(figure.kind, JobKind::kFigure);
  ASSERT_EQ(figure.inputs.size(), 1u);
  EXPECT_EQ(plan.jobs[figure.inputs.front()].name, "lat/b/seed-0");
}

TEST_F(PlanTest, DiagnosticsFigureReadsTheChosenSeedsOfItsVariant) {
  const auto& e = Load("a.srl", TwoVariantExperiment("diag", 4,
                                                     "figure some {\n  kind = diagnostics\n"
                                                     "  diagnostics_of = b\n  seeds = [3, 1]\n}\n"
                                                     "figure all {\n  kind = diagnostics\n"
                                                     "  diagnostics_of = a\n}\n"));
  const BatchPlan plan = MakePlan({&e}, "out");
  // Runs 0-3 are a's seeds, 4-7 b's; then the default table, the two figures, the index.
  const Job& some = plan.jobs[9];
  ASSERT_EQ(some.name, "diag/some");
  EXPECT_EQ(some.inputs, (std::vector<int>{5, 7}));  // in plan order
  EXPECT_EQ(plan.jobs[5].name, "diag/b/seed-1");
  EXPECT_EQ(plan.jobs[7].name, "diag/b/seed-3");
  EXPECT_EQ(some.outputs, (std::vector<std::string>{"out/diag/some.svg", "out/diag/some.png"}));
  const Job& all = plan.jobs[10];
  ASSERT_EQ(all.name, "diag/all");
  EXPECT_EQ(all.inputs, (std::vector<int>{0, 1, 2, 3}));
}

TEST_F(PlanTest, CurvesFigureReadsTheRunsOfItsVariantsInTheirOrder) {
  const auto& e = Load("a.srl", TwoVariantExperiment("cur", 2,
                                                     "figure ba {\n  kind = curves\n"
                                                     "  variants = [b, a]\n}\n"
                                                     "figure b {\n  kind = curves\n"
                                                     "  variants = [b]\n}\n"
                                                     "figure all {\n  kind = curves\n}\n"));
  const BatchPlan plan = MakePlan({&e}, "out");
  // Runs 0-1 are a's seeds, 2-3 b's; then the default table and the three figures.
  ASSERT_EQ(plan.jobs[5].name, "cur/ba");
  EXPECT_EQ(plan.jobs[5].inputs, (std::vector<int>{2, 3, 0, 1}));
  ASSERT_EQ(plan.jobs[6].name, "cur/b");
  EXPECT_EQ(plan.jobs[6].inputs, (std::vector<int>{2, 3}));
  ASSERT_EQ(plan.jobs[7].name, "cur/all");
  EXPECT_EQ(plan.jobs[7].inputs, (std::vector<int>{0, 1, 2, 3}));
}

TEST_F(PlanTest, DiagnosticsFigureWithoutVariantsReadsTheExperimentsRuns) {
  std::string text = TwoVariantExperiment("solo", 3);
  text.erase(text.find("variant a"));  // no variants: runs solo/seed-0 .. solo/seed-2
  text += "figure d {\n  kind = diagnostics\n  seeds = [2, 0]\n}\n";
  const auto& e = Load("a.srl", text);
  const BatchPlan plan = MakePlan({&e}, "out");
  // Runs 0-2, the default table, the figure, the index.
  const Job& figure = plan.jobs[4];
  ASSERT_EQ(figure.name, "solo/d");
  EXPECT_EQ(figure.inputs, (std::vector<int>{0, 2}));
  EXPECT_EQ(plan.jobs[2].name, "solo/seed-2");
}

TEST_F(PlanTest, DiagnosticsFigureOfASweptVariantReadsItsFirstSweepPoint) {
  std::string text = TwoVariantExperiment("sw", 2,
                                          "figure d {\n  kind = diagnostics\n"
                                          "  diagnostics_of = b\n}\n");
  text.replace(text.find("npreps.rollouts = 3"), 19, "npreps.rollouts = [3, 5]");
  const auto& e = Load("a.srl", text);
  const BatchPlan plan = MakePlan({&e}, "out");
  // a/seed-0, a/seed-1, b/rollouts=3/seed-0, b/rollouts=3/seed-1, b/rollouts=5/...
  const Job& figure = plan.jobs[7];
  ASSERT_EQ(figure.kind, JobKind::kFigure);
  EXPECT_EQ(figure.inputs, (std::vector<int>{2, 3}));
  EXPECT_EQ(plan.jobs[3].name, "sw/b/rollouts=3/seed-1");
}

TEST_F(PlanTest, DiagnosticsFigureUnderACommandLineWithFewerSeedsShowsThoseThereAre) {
  const std::string figures =
      "figure some {\n  kind = diagnostics\n  diagnostics_of = b\n  seeds = [0, 3]\n}\n"
      "figure late {\n  kind = diagnostics\n  diagnostics_of = b\n  seeds = [3]\n}\n";
  // As with --quick: the files' 4 seeds cut to 2 on the command line.
  const auto& e = Load("a.srl", TwoVariantExperiment("cut", 4, figures), {"experiment.seeds=2"});
  const BatchPlan plan = MakePlan({&e}, "out");
  // Runs a/seed-0, a/seed-1, b/seed-0, b/seed-1; the default table; the two figures.
  ASSERT_EQ(plan.jobs[5].name, "cut/some");
  EXPECT_EQ(plan.jobs[5].inputs, (std::vector<int>{2}));  // seed 3 is left out
  ASSERT_EQ(plan.jobs[6].name, "cut/late");
  EXPECT_EQ(plan.jobs[6].inputs, (std::vector<int>{2, 3}));  // none listed is there: all
}

TEST_F(PlanTest, TwoFilesDeclaringOneExperimentAreRejected) {
  const auto& a = Load("a.srl", TwoVariantExperiment("same", 1));
  const auto& b = Load("b.srl", TwoVariantExperiment("same", 1));
  EXPECT_THROW(MakePlan({&a, &b}, "out"), std::invalid_argument);
}

TEST_F(PlanTest, ShardsPartitionTheRunsInPlanOrder) {
  const auto& e = Load("a.srl", TwoVariantExperiment("s", 4));  // 8 runs
  const BatchPlan plan = MakePlan({&e}, "out");
  std::multiset<int> all;
  for (int k = 1; k <= 3; ++k)
    for (int j : ShardRunJobs(plan, k, 3)) all.insert(j);
  const std::vector<int> runs = plan.RunJobs();
  EXPECT_EQ(std::vector<int>(all.begin(), all.end()), runs);
  EXPECT_EQ(ShardRunJobs(plan, 2, 3), (std::vector<int>{1, 4, 7}));
  EXPECT_EQ(ShardRunJobs(plan, 1, 1), runs);
}

TEST_F(PlanTest, RunsWithTheSameKeyAreCopiesOfTheFirstAndNoShardComputesThem) {
  const auto& first = Load("a.srl", TwoVariantExperiment("first", 2));
  std::string text = TwoVariantExperiment("second", 2);
  text.replace(text.find("npreps.rollouts = 3"), 19, "npreps.rollouts = 4");  // b differs
  const auto& second = Load("b.srl", text);
  const BatchPlan plan = MakePlan({&first, &second}, "out");
  std::vector<int> same_as;
  for (int j : plan.RunJobs()) same_as.push_back(plan.jobs[j].same_as);
  // first/a/0, first/a/1, first/b/0, first/b/1, second/a/0, second/a/1, second/b/0, second/b/1
  EXPECT_EQ(same_as, (std::vector<int>{-1, -1, -1, -1, 0, 1, -1, -1}));
  std::multiset<int> all;
  for (int k = 1; k <= 2; ++k)
    for (int j : ShardRunJobs(plan, k, 2)) all.insert(j);
  EXPECT_EQ(std::vector<int>(all.begin(), all.end()), (std::vector<int>{0, 1, 2, 3, 6, 7}));
  EXPECT_EQ(ShardRunJobs(plan, 2, 2), (std::vector<int>{1, 3, 7}));
}

}  // namespace
}  // namespace srl::runtime::batch
