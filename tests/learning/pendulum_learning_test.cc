// The true-state pendulum learns the swing-up (docs/algorithms.md 6, 7): averaged over 5 seeds
// the evaluation reward per step rises from about -97 to better than -35 within 20 iterations
// (220 roll-outs), and once the mean curve has flattened no iteration loses more than a few
// units. One core: about 45 minutes in a native build of the previous learner, about 2 hours portable.
#include <gtest/gtest.h>

#include "tests/learning/learning_runs.h"

namespace srl::runtime {
namespace {

TEST(PendulumLearningSlowTest, TrueStateSwingUpOverFiveSeeds) {
  std::vector<std::vector<IterationRecord>> curves;
  ASSERT_NO_FATAL_FAILURE(testing::RunToCompletion(
      "experiments/pendulum_state.srl", [](const lang::RunSpec&) { return true; }, {}, &curves));
  ASSERT_EQ(curves.size(), 5u);
  ASSERT_EQ(curves.front().size(), 21u);
  const std::vector<double> mean = testing::MeanRewardCurve(curves);
  EXPECT_NEAR(mean.front(), -97.0, 5.0);  // the wide initial policy
  EXPECT_EQ(curves.front().back().rollouts, 220);
  EXPECT_GT(mean.back(), -35.0);
  // Flattened: from the first point within 10 units of the final value on.
  testing::ExpectNoLossOnceFlat(mean, 10.0, 5.0);
}

}  // namespace
}  // namespace srl::runtime
