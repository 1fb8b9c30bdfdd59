#include "runtime/report/goal_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace srl::runtime {
namespace {

GoalRolloutRecord Rollout(int steps, double final_deg, double min_deg) {
  return {0, steps, "reset", 5.0, final_deg, min_deg, -1.0};
}

// Run 1: 4 long roll-outs (2 end within 1 deg, 3 come within), 1 short one (ignored).
// Run 2: 2 long roll-outs, both end within.
std::vector<GoalRunResult> TwoRuns() {
  GoalRunResult first{"exp/vae", false, false,
                      std::vector<GoalRolloutRecord>{Rollout(10, 0.5, 0.2), Rollout(20, 0.9, 0.1),
                                                     Rollout(15, 2.0, 0.5), Rollout(30, 3.0, 2.0),
                                                     Rollout(9, 0.1, 0.1)}};
  GoalRunResult second{"exp/vae", false, false,
                       std::vector<GoalRolloutRecord>{Rollout(12, 0.4, 0.4), Rollout(11, 0.6, 0.3)}};
  return {first, second};
}

TEST(GoalTableTest, CountsLongRolloutsPerRunAndPoolsTheMedian) {
  const std::vector<GoalRow> rows = SummarizeGoal(TwoRuns(), {1.0, 10});
  ASSERT_EQ(rows.size(), 1u);
  const GoalRow& row = rows[0];
  EXPECT_EQ(row.runs, 2);
  EXPECT_EQ(row.counted, 2);
  EXPECT_EQ(row.rollouts, 6);
  // Ended within: 50 % and 100 %; came within: 75 % and 100 %.
  EXPECT_DOUBLE_EQ(row.ended_mean, 75.0);
  EXPECT_NEAR(row.ended_std, std::sqrt(2 * 25.0 * 25.0), 1e-12);
  EXPECT_DOUBLE_EQ(row.reached_mean, 87.5);
  // Final distances 0.4 0.5 0.6 0.9 2 3: median (0.6 + 0.9) / 2.
  EXPECT_DOUBLE_EQ(row.median_final_deg, 0.75);
}

TEST(GoalTableTest, TheCriterionDecidesWhatCounts) {
  const std::vector<GoalRow> rows = SummarizeGoal(TwoRuns(), {2.5, 15});
  // Long: run 1 has 20, 15 and 30 steps (finals 0.9, 2.0, 3.0); run 2 none.
  EXPECT_EQ(rows[0].counted, 1);
  EXPECT_EQ(rows[0].rollouts, 3);
  EXPECT_NEAR(rows[0].ended_mean, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(rows[0].reached_mean, 100.0);
  EXPECT_DOUBLE_EQ(rows[0].median_final_deg, 2.0);
}

TEST(GoalTableTest, MarkdownSaysWhyARowHasNoNumbers) {
  std::vector<GoalRunResult> runs = TwoRuns();
  runs.push_back({"exp/vae", false, true, std::nullopt});  // not run yet
  runs.push_back({"exp/raw", true, false, std::nullopt});
  runs.push_back({"exp/raw", false, false, std::nullopt});
  runs.push_back({"exp/old", false, false, std::nullopt});
  runs.push_back({"exp/new", false, true, std::nullopt});
  const GoalCriterion criterion{1.0, 10};
  EXPECT_EQ(GoalTableMarkdown(SummarizeGoal(runs, criterion), criterion),
            "| variant | runs | roll-outs of ≥ 10 steps | ended within 1° (%) | came within 1° (%) "
            "| median final distance (°) |\n"
            "| --- | ---: | ---: | ---: | ---: | ---: |\n"
            "| exp/vae | 3 | 6 (2 of 3 runs) | 75.0 ± 35.4 | 87.5 ± 17.7 | 0.75 |\n"
            "| exp/raw | 2 | n/a (1 of 2 runs failed) | n/a (1 of 2 runs failed) | n/a (1 of 2 "
            "runs failed) | n/a (1 of 2 runs failed) |\n"
            "| exp/old | 1 | n/a (no final-policy record) | n/a (no final-policy record) | n/a (no "
            "final-policy record) | n/a (no final-policy record) |\n"
            "| exp/new | 1 | n/a (not run yet) | n/a (not run yet) | n/a (not run yet) | n/a (not "
            "run yet) |\n");
}

TEST(GoalTableTest, CsvLeavesNumbersEmptyWithoutCountedRuns) {
  std::vector<GoalRunResult> runs = TwoRuns();
  runs.push_back({"exp/raw", true, false, std::nullopt});
  EXPECT_EQ(GoalTableCsv(SummarizeGoal(runs, {1.0, 10})),
            "variant,runs,failed,missing,without_record,counted,rollouts,ended_mean,ended_std,"
            "reached_mean,reached_std,median_final_deg\n"
            "exp/vae,2,0,0,0,2,6,75,35.35533905932738,87.5,17.67766952966369,0.75\n"
            "exp/raw,1,1,0,0,0,0,,,,,\n");
}

TEST(GoalTableTest, LatexEscapesNamesAndShowsTheCriterion) {
  const GoalCriterion criterion{0.5, 10};
  std::vector<GoalRunResult> runs = TwoRuns();
  for (GoalRunResult& run : runs) run.group = "exp/vae_dyn";
  const std::string tex = GoalTableLatex(SummarizeGoal(runs, criterion), criterion, "Goal & more");
  EXPECT_NE(tex.find("\\caption{Goal \\& more}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("ended within $0.5^\\circ$"), std::string::npos) << tex;
  EXPECT_NE(tex.find("exp/vae\\_dyn & 2 & 6 & "), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\bottomrule"), std::string::npos);
}

}  // namespace
}  // namespace srl::runtime
