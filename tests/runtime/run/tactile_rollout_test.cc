// The tactile world and fingertip sensor together in lockstep roll-outs: what the learner
// sees carries the hidden pole angles, and lockstep collection changes nothing.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <string>

#include "runtime/run/rollout.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/tactile.h"

namespace srl::runtime {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<Rollout> Collect(const TactilePlatform& env, const TactileArray& sensor, uint64_t seed,
                             uint64_t first_index, int count, int max_steps) {
  const UniformRandomPolicy policy(env.action_limit());
  RolloutOptions options;
  options.seed = seed;
  options.first_index = first_index;
  options.count = count;
  options.max_steps = max_steps;
  return CollectRollouts(env, sensor, IdentityFeaturizer(), policy, options);
}

// Observations (with a constant column) and (alpha, beta) in degrees of every state.
void Stack(const std::vector<Rollout>& rollouts, Eigen::MatrixXd& x, Eigen::MatrixXd& y) {
  Eigen::Index rows = 0;
  for (const Rollout& r : rollouts) rows += r.observations.rows();
  x.resize(rows, rollouts.front().observations.cols() + 1);
  y.resize(rows, 2);
  Eigen::Index at = 0;
  for (const Rollout& r : rollouts) {
    const Eigen::Index n = r.observations.rows();
    x.block(at, 0, n, x.cols() - 1) = r.observations;
    x.col(x.cols() - 1).segment(at, n).setOnes();
    y.block(at, 0, n, 2) = r.states.leftCols(2) / kDeg;
    at += n;
  }
}

// Ridge-regularised least squares fit on (x, y), R^2 of each output on held-out (xt, yt).
Eigen::Vector2d HeldOutR2(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                          const Eigen::MatrixXd& xt, const Eigen::MatrixXd& yt) {
  Eigen::MatrixXd gram = x.transpose() * x;
  gram.diagonal().array() += 1e-6 * gram.diagonal().mean();
  const Eigen::MatrixXd w = gram.ldlt().solve(x.transpose() * y);
  const Eigen::MatrixXd residual = yt - xt * w;
  Eigen::Vector2d r2;
  for (int j = 0; j < 2; ++j) {
    const double variance = (yt.col(j).array() - yt.col(j).mean()).square().sum();
    r2[j] = 1.0 - residual.col(j).squaredNorm() / variance;
  }
  return r2;
}

class TactileRolloutTest : public ::testing::Test {
 protected:
  TactilePlatform env_{TactileConfig{}};
  TactileArray sensor_{TactileArrayConfig{}};
};

TEST_F(TactileRolloutTest, LinearReadoutRecoversTheHiddenAnglesButSingleElectrodesDoNot) {
  Eigen::MatrixXd x, y, xt, yt;
  Stack(Collect(env_, sensor_, 1, 0, 30, 30), x, y);
  Stack(Collect(env_, sensor_, 2, 0, 15, 30), xt, yt);
  ASSERT_GT(x.rows(), 300);
  ASSERT_GT(xt.rows(), 150);
  const Eigen::Vector2d all = HeldOutR2(x, y, xt, yt);
  EXPECT_GT(all[0], 0.8);
  EXPECT_GT(all[1], 0.8);
  // One electrode's 12 samples: the best of the 19 explains much less.
  double best_single = 0.0;
  for (int e = 0; e < 19; ++e) {
    Eigen::MatrixXd xs(x.rows(), 13), xts(xt.rows(), 13);
    for (int k = 0; k < 12; ++k) {
      xs.col(k) = x.col(19 * k + e);
      xts.col(k) = xt.col(19 * k + e);
    }
    xs.col(12).setOnes();
    xts.col(12).setOnes();
    best_single = std::max(best_single, HeldOutR2(xs, y, xts, yt).minCoeff());
  }
  EXPECT_LT(best_single, 0.5);
  // Quiet: the values appear in --gtest_output=xml only.
  RecordProperty("r2_alpha", std::to_string(all[0]));
  RecordProperty("r2_beta", std::to_string(all[1]));
  RecordProperty("r2_best_single_electrode", std::to_string(best_single));
}

TEST_F(TactileRolloutTest, TwentyRolloutsInLockstepEqualCollectingThemOneByOne) {
  const std::vector<Rollout> lockstep = Collect(env_, sensor_, 5, 0, 20, 15);
  ASSERT_EQ(lockstep.size(), 20u);
  for (uint64_t i = 0; i < 20; ++i) {
    const std::vector<Rollout> alone = Collect(env_, sensor_, 5, i, 1, 15);
    ASSERT_EQ(alone.size(), 1u);
    EXPECT_EQ(alone[0].index, lockstep[i].index);
    EXPECT_EQ(alone[0].states, lockstep[i].states) << i;
    EXPECT_EQ(alone[0].observations, lockstep[i].observations) << i;
    EXPECT_EQ(alone[0].actions, lockstep[i].actions) << i;
    EXPECT_EQ(alone[0].rewards, lockstep[i].rewards) << i;
  }
}

TEST_F(TactileRolloutTest, RolloutsEndWithTheResetProbability) {
  const std::vector<Rollout> rollouts = Collect(env_, sensor_, 9, 0, 60, 1000);
  long steps = 0;
  for (const Rollout& r : rollouts) {
    EXPECT_EQ(r.end_reason, EndReason::kReset);
    steps += r.steps();
  }
  // Geometric lengths with p = 0.05: mean 20, std of the mean of 60 = sqrt(380 / 60) = 2.5.
  EXPECT_NEAR(static_cast<double>(steps) / 60.0, 20.0, 4 * 2.5);
}

TEST(TactileSensorSamplesTest, AnyReadingCountWorksAndDivisorsOfTwelveAreUnchanged) {
  const TactileConfig paper;
  for (int samples : {1, 2, 3, 4, 6, 12}) {
    EXPECT_EQ(paper.ForSensorSamples(samples).samples_per_window, 12) << samples;
  }
  EXPECT_EQ(paper.ForSensorSamples(8).samples_per_window, 24);
  EXPECT_EQ(paper.ForSensorSamples(5).samples_per_window, 60);
  EXPECT_EQ(paper.ForSensorSamples(0).samples_per_window, 12);
  // Eight readings per window: the world records 24 samples, a roll-out runs.
  TactileArrayConfig eight;
  eight.samples = 8;
  const TactilePlatform env(paper.ForSensorSamples(eight.samples));
  const TactileArray sensor(eight);
  const std::vector<Rollout> rollouts = Collect(env, sensor, 3, 0, 2, 4);
  ASSERT_EQ(rollouts.size(), 2u);
  EXPECT_EQ(rollouts[0].observations.cols(), 8 * 19);
  EXPECT_EQ(rollouts[0].states.cols(), 13 + 6 * 24);
  EXPECT_TRUE(rollouts[0].observations.allFinite());
}

}  // namespace
}  // namespace srl::runtime
