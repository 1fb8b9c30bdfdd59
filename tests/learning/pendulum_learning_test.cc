// The true-state pendulum learns the swing-up on every seed (docs/algorithms.md 6, 7; AIS 2015
// Fig. 5): over 10 seeds, 220 roll-outs, the evaluation reward per step rises from about -97
// to better than -26 on average (AIS: about -27), every seed ends better than -30, the mean
// after 100 roll-outs is better than AIS's -34, and once a seed's curve has flattened it never
// loses more than 3 in one update. One core: about 25 minutes in a native build.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/learning/learning_runs.h"

namespace srl::runtime {
namespace {

TEST(PendulumLearningSlowTest, TrueStateSwingUpOnTenSeeds) {
  std::vector<std::vector<IterationRecord>> curves;
  ASSERT_NO_FATAL_FAILURE(testing::RunToCompletion(
      "experiments/pendulum_state.srl", [](const lang::RunSpec&) { return true; }, {}, &curves,
      {"experiment.seeds=10"}));
  ASSERT_EQ(curves.size(), 10u);
  ASSERT_EQ(curves.front().size(), 21u);
  const std::vector<double> mean = testing::MeanRewardCurve(curves);
  EXPECT_NEAR(mean.front(), -97.0, 5.0);  // the wide initial policy
  EXPECT_EQ(curves.front().back().rollouts, 220);
  EXPECT_EQ(curves.front()[8].rollouts, 100);
  EXPECT_GT(mean.back(), -26.0);
  EXPECT_GT(mean[8], -34.0);
  for (size_t seed = 0; seed < curves.size(); ++seed) {
    std::vector<double> curve;
    for (const IterationRecord& r : curves[seed]) curve.push_back(r.eval_reward);
    EXPECT_GT(curve.back(), -30.0) << "seed " << seed;
    SCOPED_TRACE("seed " + std::to_string(seed));
    testing::ExpectNoLossOnceFlat(curve, 5.0, 3.0);
  }
}

}  // namespace
}  // namespace srl::runtime
