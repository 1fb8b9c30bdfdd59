// The tactile task learns from the 228 electrode values through the VAE (the paper III-C,
// Fig. 7 left): averaged over 5 seeds the evaluation reward per step improves clearly and
// stably, and the final mean policy keeps the pole within 1 degree of the centre in roll-outs
// of at least 10 steps. One core: about 17 minutes in a native build of the previous learner, 45 portable.
#include <gtest/gtest.h>

#include "runtime/core/atomic_file.h"
#include "runtime/report/goal_record.h"
#include "tests/learning/learning_runs.h"

namespace srl::runtime {
namespace {

TEST(TactileLearningSlowTest, LearnedFeaturesCentreThePoleOverFiveSeeds) {
  std::vector<std::vector<IterationRecord>> curves;
  int long_rollouts = 0, ended_within = 0;
  auto count_goal = [&](const lang::RunSpec&, const std::string& folder) {
    std::string error;
    const auto goal = ParseGoalCsv(ReadFile(folder + "/final_policy.csv"), &error);
    ASSERT_TRUE(goal) << error;
    for (const GoalRolloutRecord& r : *goal) {
      if (r.steps < 10) continue;
      ++long_rollouts;
      ended_within += r.final_deg < 1.0;
    }
  };
  ASSERT_NO_FATAL_FAILURE(testing::RunToCompletion(
      "experiments/tactile.srl", [](const lang::RunSpec& run) { return run.variant == "vae"; },
      count_goal, &curves));
  ASSERT_EQ(curves.size(), 5u);
  const std::vector<double> mean = testing::MeanRewardCurve(curves);
  // From 5 degrees the reward is about -20 per step; at the centre 0.
  EXPECT_NEAR(mean.front(), -20.3, 2.0);
  EXPECT_GT(mean.back(), -5.0);
  // Stable: from the first point within 1 of the final value on, no loss above 0.5.
  testing::ExpectNoLossOnceFlat(mean, 1.0, 0.5);
  // The paper's claim about the final policy, on the pooled long roll-outs of all seeds.
  ASSERT_GT(long_rollouts, 100);
  EXPECT_GT(static_cast<double>(ended_within) / long_rollouts, 0.9);
}

}  // namespace
}  // namespace srl::runtime
