// Claims jobs without workers: run folders written by the test as finished runs leave them.
#include "runtime/batch/claims_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "runtime/batch/aggregate.h"
#include "runtime/batch/runner.h"
#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;
using testing::ScratchTest;
using testing::WriteCompletedRun;

// Three variants of three seeds; the claims name two of them.
std::string ClaimsExperiment(const std::string& name, const std::string& title = "") {
  return "experiment " + name +
         " {\n  seeds = 3\n  iterations = 2\n}\n"
         "world pendulum {\n  max_steps = 20\n}\n"
         "sensor state {\n  sees = pendulum\n}\n"
         "learner npreps {\n  features = state\n  initial_rollouts = 4\n}\n"
         "variant a {\n  npreps.rollouts = 2\n}\n"
         "variant b {\n  npreps.rollouts = 3\n}\n"
         "variant c {\n  npreps.rollouts = 4\n}\n"
         "claim b_beats_a {\n  paper = \"b is better\"\n  better = b\n  than = a\n  title = \"" +
         title + "\"\n}\n";
}

class ClaimsJobTest : public ScratchTest {
 protected:
  BatchPlan MakeTestPlan(const std::string& title = "") {
    const auto& one = Load("one.srl", ClaimsExperiment("one", title));
    const auto& two = Load("two.srl", ClaimsExperiment("two", title));
    return MakePlan({&two, &one}, (scratch_ / "out").string());
  }
  // The runs of variant a get offsets 0, 1, 2 by seed, those of b 5, 7, 6: differences of
  // the final reward 5, 6, 4.
  void WriteRuns(const BatchPlan& plan, const std::string& skip = "") {
    const std::map<std::string, std::vector<double>> offsets = {
        {"a", {0, 1, 2}}, {"b", {5, 7, 6}}, {"c", {0, 0, 0}}};
    for (int j : plan.RunJobs()) {
      const lang::RunSpec& run = *plan.jobs[j].run;
      if (run.name == skip) continue;
      WriteCompletedRun(run, plan.jobs[j].outputs.front(),
                        offsets.at(run.variant).at(run.seed_index));
    }
  }
  std::vector<JobState> States(const BatchPlan& plan) {
    BatchOptions options;
    options.selected_runs = {};
    return PredictStates(plan, options);
  }
  const Job& JobNamed(const BatchPlan& plan, const std::string& name) {
    for (const Job& job : plan.jobs)
      if (job.name == name) return job;
    throw std::logic_error("no job " + name);
  }
};

TEST_F(ClaimsJobTest, PlanHasAClaimsJobPerExperimentThenOneForAllBeforeTheIndex) {
  const BatchPlan plan = MakeTestPlan();
  std::vector<std::string> aggregates;
  for (const Job& job : plan.jobs)
    if (job.kind != JobKind::kRun) aggregates.push_back(JobKindName(job.kind) + (" " + job.name));
  EXPECT_EQ(aggregates,
            (std::vector<std::string>{"table one/results", "claims one/claims", "table two/results",
                                      "claims two/claims", "claims claims.md", "index README.md"}));
  // An experiment's claims read the runs of the variants they name, not those of c.
  const Job& claims = JobNamed(plan, "one/claims");
  ASSERT_EQ(claims.inputs.size(), 6u);
  for (int input : claims.inputs) EXPECT_NE(plan.jobs[input].run->variant, "c");
  EXPECT_EQ(claims.outputs, (std::vector<std::string>{(scratch_ / "out/one/claims.md").string(),
                                                      (scratch_ / "out/one/claims.csv").string()}));
  EXPECT_EQ(KeyFile(plan, claims), (scratch_ / "out/one/.keys/claims.key").string());
  const Job& all = JobNamed(plan, "claims.md");
  EXPECT_EQ(all.experiment, -1);
  EXPECT_EQ(all.inputs.size(), 2u);
  EXPECT_EQ(KeyFile(plan, all), (scratch_ / "out/.keys/claims.md.key").string());
  const Job& index = plan.jobs.back();
  EXPECT_EQ(std::count(index.inputs.begin(), index.inputs.end(), &all - plan.jobs.data()), 1);
}

TEST_F(ClaimsJobTest, RowsPairTheSeedsOfTheNamedVariants) {
  const BatchPlan plan = MakeTestPlan("b first");
  WriteRuns(plan);
  const std::vector<ClaimRow> rows = ClaimRows(plan, JobNamed(plan, "one/claims"), States(plan));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].experiment, "one");
  EXPECT_EQ(rows[0].title, "b first");
  EXPECT_EQ(rows[0].better + " " + rows[0].other + " " + rows[0].metric, "b a final");
  const ClaimComparison& c = rows[0].comparison;
  EXPECT_EQ(c.seeds, (std::vector<int>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(c.test.mean, 5.0);
  EXPECT_DOUBLE_EQ(c.test.std, 1.0);
  // t = 5 / (1 / sqrt 3) with 2 dof: p = 1 - t / sqrt(2 + t^2) (the closed form for 2 dof).
  const double t = 5.0 * std::sqrt(3.0);
  EXPECT_NEAR(c.test.t_p, 1 - t / std::sqrt(2 + t * t), 1e-12);
  EXPECT_DOUBLE_EQ(c.test.wilcoxon_p, 0.25);
  EXPECT_EQ(c.verdict, kReproduced);
  // The claims of all hold both experiments' rows, in plan order.
  const std::vector<ClaimRow> all = ClaimRows(plan, JobNamed(plan, "claims.md"), States(plan));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].experiment + " " + all[1].experiment, "one two");
}

TEST_F(ClaimsJobTest, ARunNotDoneIsNotPaired) {
  const BatchPlan plan = MakeTestPlan();
  WriteRuns(plan, "one/a/seed-1");
  const ClaimComparison c =
      ClaimRows(plan, JobNamed(plan, "one/claims"), States(plan)).at(0).comparison;
  EXPECT_EQ(c.planned, 3);
  EXPECT_EQ(c.seeds, (std::vector<int>{0, 2}));
  EXPECT_EQ(c.verdict, kTooFewSeeds);
}

TEST_F(ClaimsJobTest, KeyCoversTheClaimsAndAHandEditMakesTheJobStale) {
  const BatchPlan plan = MakeTestPlan("x");
  WriteRuns(plan);
  const std::vector<JobState> states = States(plan);
  const Job& claims = JobNamed(plan, "one/claims");
  const std::string key = AggregateKey(plan, claims, states);
  EXPECT_NE(key, AggregateKey(MakeTestPlan("y"), claims, states));  // another title
  EXPECT_EQ(AggregateJobState(plan, claims, key).freshness, Freshness::kMissing);
  ExecuteClaims(plan, claims, states, key);
  EXPECT_EQ(AggregateJobState(plan, claims, key).freshness, Freshness::kFresh);
  const std::string csv = claims.outputs[1];
  const std::string text = ReadFile(csv);
  WriteFileAtomically(csv, text + "\n");
  const JobState edited = AggregateJobState(plan, claims, key);
  EXPECT_EQ(edited.freshness, Freshness::kStale);
  EXPECT_EQ(edited.reason, "claims.csv changed since it was written");
  ExecuteClaims(plan, claims, states, key);
  EXPECT_EQ(ReadFile(csv), text);
  EXPECT_EQ(AggregateJobState(plan, claims, key).freshness, Freshness::kFresh);
}

TEST_F(ClaimsJobTest, BatchWritesEveryClaimsFileOnceThenNothing) {
  const BatchPlan plan = MakeTestPlan();
  WriteRuns(plan);
  BatchOptions options;
  options.worker = "/nonexistent/srl";  // every run is done: no worker may start
  options.selected_runs = plan.RunJobs();
  ReportRenderer renderer;
  BatchObserver observer;
  BatchSummary summary = ExecuteBatch(plan, options, renderer, observer);
  EXPECT_TRUE(summary.failures.empty());
  EXPECT_EQ(summary.executed, 6);  // two tables, three claims jobs, the index
  for (const char* file : {"one/claims.md", "two/claims.csv", "claims.md", "claims.csv"})
    EXPECT_TRUE(fs::exists(scratch_ / "out" / file)) << file;
  EXPECT_NE(ReadFile((scratch_ / "out/README.md").string()).find("(claims.md)"), std::string::npos);
  summary = ExecuteBatch(plan, options, renderer, observer);
  EXPECT_EQ(summary.executed, 0);
}

}  // namespace
}  // namespace srl::runtime::batch
