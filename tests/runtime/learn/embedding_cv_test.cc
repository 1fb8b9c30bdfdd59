#include "runtime/learn/embedding_cv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "runtime/learn/kernels.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

using testing::LinearBatch;
using testing::LinearSystem;

struct CvFixture {
  SampleBatch batch;
  Rollouts rollouts;
  Eigen::MatrixXd reps;
  Eigen::VectorXd ks, base_action;

  CvFixture() {
    LinearSystem system;
    system.noise_std = 0.2;
    batch = LinearBatch(21, 12, 20, system);
    rollouts = SplitRollouts(batch.rollout_id);
    reps = RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
    ks = MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1);
    base_action = MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, 1);
  }
};

TEST(EmbeddingCvTest, PicksLambdaNearGridBest) {
  const CvFixture f;
  EmbeddingCvOptions options;
  const EmbeddingCvResult cv =
      CrossValidateEmbedding(f.batch.x, f.batch.actions, f.batch.x_next, f.rollouts, {0, 0}, f.ks,
                             f.base_action, f.reps, f.ks, options, 3);
  EXPECT_LE(cv.evaluations, options.max_evaluations);
  const std::vector<int> eval = SeededSubset(static_cast<int>(f.reps.rows()), 300, 3);
  const EmbeddingCvObjective objective(f.batch.x, f.batch.actions, f.batch.x_next, f.rollouts,
                                       {0, 0}, f.ks, f.base_action, SelectRows(f.reps, eval), f.ks,
                                       options);
  EXPECT_NEAR(objective(cv.theta), cv.error, 1e-9 * cv.error);
  // Brute force over lambda on a fine grid at the chosen bandwidths.
  double best_value = std::numeric_limits<double>::infinity(), best_log_lambda = 0.0;
  for (double log10_lambda = -6.0; log10_lambda <= 1.0 + 1e-9; log10_lambda += 0.05) {
    Eigen::VectorXd theta = cv.theta;
    theta[2] = log10_lambda * std::log(10.0);
    const double value = objective(theta);
    if (value < best_value) {
      best_value = value;
      best_log_lambda = theta[2];
    }
  }
  EXPECT_LE(cv.error, best_value * (1.0 + 1e-3));
  EXPECT_NEAR(cv.theta[2], best_log_lambda, std::log(2.0));
  // Nor does a coarse grid over all three parameters beat it.
  for (double a = -1.5; a <= 1.5; a += 0.5) {
    for (double b = -1.5; b <= 1.5; b += 0.5) {
      for (double c = -6.0; c <= 1.0; c += 1.0) {
        EXPECT_LE(cv.error, objective(Eigen::Vector3d(a, b, c * std::log(10.0))) * (1.0 + 1e-3));
      }
    }
  }
}

TEST(EmbeddingCvTest, LambdaStaysInBox) {
  const CvFixture f;
  EmbeddingCvOptions options;
  options.lambda_min = 0.5;
  options.lambda_max = 2.0;
  const EmbeddingCvResult cv =
      CrossValidateEmbedding(f.batch.x, f.batch.actions, f.batch.x_next, f.rollouts, {0, 0}, f.ks,
                             f.base_action, f.reps, f.ks, options, 3);
  EXPECT_GE(cv.parameters.lambda, 0.5);
  EXPECT_LE(cv.parameters.lambda, 2.0);
}

// The CV of a pendulum window, with the inputs an update gives it.
struct PendulumCv {
  SampleBatch batch;
  Rollouts rollouts;
  Eigen::MatrixXd reps;
  Eigen::VectorXd ks, base_action;

  explicit PendulumCv(int first) : batch(testing::PendulumBatch(5, first, 16, 30)) {
    rollouts = SplitRollouts(batch.rollout_id);
    reps = RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
    ks = MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1);
    base_action = MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, 1);
  }
  EmbeddingCvResult Run(const EmbeddingCvOptions& options) const {
    return CrossValidateEmbedding(batch.x, batch.actions, batch.x_next, rollouts, {0, 0, 0}, ks,
                                  base_action, reps, ks, options, 3);
  }
};

// A warm start (a previous optimum, the simplex edge and budget of warm_start = on) finds the
// cold search's optimum, to the stopping rule's tolerances, with fewer evaluations: from the
// optimum itself and from the optimum of the window four roll-outs earlier.
TEST(EmbeddingCvTest, WarmStartFindsTheColdOptimumWithFewerEvaluations) {
  const PendulumCv now(4), before(0);
  const EmbeddingCvOptions cold_options;
  const EmbeddingCvResult cold = now.Run(cold_options);
  const EmbeddingCvResult previous = before.Run(cold_options);
  ASSERT_EQ(cold.theta.size(), 3);
  EXPECT_GT((previous.theta - cold.theta).lpNorm<Eigen::Infinity>(), 0.02);  // truly elsewhere
  for (const Eigen::VectorXd& start : {cold.theta, previous.theta}) {
    EmbeddingCvOptions options;
    options.start = start;
    options.initial_step = 0.2;
    options.max_evaluations = 45;
    const EmbeddingCvResult warm = now.Run(options);
    EXPECT_LE(warm.error, cold.error * (1.0 + cold_options.value_tolerance)) << start.transpose();
    EXPECT_LE((warm.theta - cold.theta).lpNorm<Eigen::Infinity>(), 0.1) << warm.theta.transpose();
    EXPECT_LT(warm.evaluations, cold.evaluations);
    EXPECT_LE(warm.evaluations, 45);
  }
}

TEST(EmbeddingCvTest, StartOfAnotherSizeIsInvalidArgument) {
  const CvFixture f;
  EmbeddingCvOptions options;
  options.start = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(CrossValidateEmbedding(f.batch.x, f.batch.actions, f.batch.x_next, f.rollouts,
                                      {0, 0}, f.ks, f.base_action, f.reps, f.ks, options, 3),
               std::invalid_argument);
}

TEST(EmbeddingCvTest, NeedsTwoRollouts) {
  const SampleBatch batch = LinearBatch(1, 1, 10);
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  EXPECT_THROW(CrossValidateEmbedding(batch.x, batch.actions, batch.x_next, rollouts, {0, 0},
                                      Eigen::Vector2d(1, 1), Eigen::VectorXd::Ones(1), batch.x,
                                      Eigen::Vector2d(1, 1), {}, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime::learn
