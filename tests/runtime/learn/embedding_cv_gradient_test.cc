// The embedding CV's analytic gradient against central differences, and the quasi-Newton
// search (cv_search = quasi_newton) against Nelder-Mead.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/learn/embedding_cv.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/npreps.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

// A pendulum window (features cos theta, sin theta, thetadot) with the inputs an update gives
// the CV; `groups` = {0, 0, 0} is the shared multiplier, {0, 0, 1} a blocked layout.
struct PendulumWindow {
  SampleBatch batch;
  Rollouts rollouts;
  Eigen::MatrixXd reps;
  Eigen::VectorXd ks, base_action;
  std::vector<int> groups;

  PendulumWindow(int rollout_count, int steps, std::vector<int> state_groups)
      : batch(testing::PendulumBatch(5, 0, rollout_count, steps)), groups(std::move(state_groups)) {
    rollouts = SplitRollouts(batch.rollout_id);
    reps = RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
    ks = MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1);
    base_action = MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, 1);
  }
  EmbeddingCvObjective Objective(const EmbeddingCvOptions& options = {}) const {
    const std::vector<int> eval =
        SeededSubset(static_cast<int>(reps.rows()), options.evaluation_representers, 3);
    return EmbeddingCvObjective(batch.x, batch.actions, batch.x_next, rollouts, groups, ks,
                                base_action, SelectRows(reps, eval), ks, options);
  }
  EmbeddingCvResult Run(const EmbeddingCvOptions& options) const {
    return CrossValidateEmbedding(batch.x, batch.actions, batch.x_next, rollouts, groups, ks,
                                  base_action, reps, ks, options, 3);
  }
};

Eigen::VectorXd CentralDifferences(const EmbeddingCvObjective& objective,
                                   const Eigen::VectorXd& theta, double step) {
  Eigen::VectorXd g(theta.size());
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    Eigen::VectorXd up = theta, down = theta;
    up[k] += step;
    down[k] -= step;
    g[k] = (objective(up) - objective(down)) / (2.0 * step);
  }
  return g;
}

// Interior points of the box: the start, and points on both sides of the optimum in every
// coordinate (bandwidths from a third to three times the median rule, lambda 1e-4 to 0.5).
std::vector<Eigen::VectorXd> Thetas(int state_groups) {
  const int p = state_groups + 2;
  std::vector<Eigen::VectorXd> thetas;
  const double logs[][4] = {{0.0, 0.0, std::log(1e-2), 0.0},
                            {0.6, -0.4, std::log(1e-4), -0.9},
                            {-1.1, 0.9, std::log(0.5), 0.3},
                            {0.3, 1.1, std::log(3e-3), 1.0}};
  for (const auto& row : logs) {
    Eigen::VectorXd theta(p);
    for (int k = 0; k < state_groups; ++k) theta[k] = row[k == 0 ? 0 : 3];
    theta[state_groups] = row[1];
    theta[state_groups + 1] = row[2];
    thetas.push_back(theta);
  }
  return thetas;
}

void ExpectGradientMatchesDifferences(const PendulumWindow& window, int state_groups) {
  const EmbeddingCvObjective objective = window.Objective();
  ASSERT_EQ(objective.parameter_count(), state_groups + 2);
  for (const Eigen::VectorXd& theta : Thetas(state_groups)) {
    Eigen::VectorXd analytic;
    const double value = objective.ValueAndGradient(theta, &analytic);
    EXPECT_EQ(value, objective(theta));  // the same arithmetic as the value alone
    const Eigen::VectorXd numeric = CentralDifferences(objective, theta, 1e-4);
    ASSERT_EQ(analytic.size(), numeric.size());
    // Relative to the gradient's size: a component near 0 has no relative error of its own.
    const double scale = analytic.lpNorm<Eigen::Infinity>();
    EXPECT_GT(scale, 0.0);
    for (Eigen::Index k = 0; k < theta.size(); ++k) {
      EXPECT_LT(std::abs(analytic[k] - numeric[k]), 1e-5 * scale)
          << "theta = " << theta.transpose() << ", k = " << k << ": analytic " << analytic[k]
          << ", differences " << numeric[k];
    }
  }
}

TEST(EmbeddingCvGradientTest, MatchesCentralDifferencesWithOneStateGroup) {
  ExpectGradientMatchesDifferences(PendulumWindow(6, 20, {0, 0, 0}), 1);
}

TEST(EmbeddingCvGradientTest, MatchesCentralDifferencesWithBlockedStateGroups) {
  ExpectGradientMatchesDifferences(PendulumWindow(6, 20, {0, 0, 1}), 2);
}

// Outside the box the clamped objective is constant in that coordinate: its gradient there is
// 0; on a bound, the gradient is the inner one (one-sided), as at the clamped point.
TEST(EmbeddingCvGradientTest, IsZeroOutsideTheBoxAndOneSidedOnIt) {
  const PendulumWindow window(6, 20, {0, 0, 0});
  const EmbeddingCvObjective objective = window.Objective();
  const Eigen::VectorXd on_bound(Eigen::Vector3d(0.2, -0.3, std::log(10.0)));
  Eigen::VectorXd outside = on_bound;
  outside[2] = std::log(100.0);
  Eigen::VectorXd at_bound, beyond;
  const double value = objective.ValueAndGradient(on_bound, &at_bound);
  EXPECT_EQ(objective.ValueAndGradient(outside, &beyond), value);
  EXPECT_EQ(beyond[2], 0.0);
  EXPECT_EQ(beyond[0], at_bound[0]);
  EXPECT_EQ(beyond[1], at_bound[1]);
  const double step = 1e-4;
  Eigen::VectorXd inside = on_bound;
  inside[2] -= step;
  EXPECT_NEAR(at_bound[2], (value - objective(inside)) / step,
              1e-3 * at_bound.lpNorm<Eigen::Infinity>());
}

// cv_search = quasi_newton reaches the Nelder-Mead optimum (no worse, to 1e-6 of the error)
// with far fewer objective evaluations, for both layouts.
TEST(EmbeddingCvGradientTest, QuasiNewtonReachesTheNelderMeadOptimumInFewerEvaluations) {
  for (const std::vector<int>& groups : {std::vector<int>{0, 0, 0}, std::vector<int>{0, 0, 1}}) {
    const PendulumWindow window(16, 30, groups);
    EmbeddingCvOptions options;
    const EmbeddingCvResult simplex = window.Run(options);
    options.search = CvSearch::kQuasiNewton;
    const EmbeddingCvResult bfgs = window.Run(options);
    EXPECT_LE(bfgs.error, simplex.error * (1.0 + 1e-6))
        << "groups " << groups[2] << ": " << bfgs.theta.transpose() << " against "
        << simplex.theta.transpose();
    EXPECT_LE(2 * bfgs.evaluations, simplex.evaluations)
        << bfgs.evaluations << " against " << simplex.evaluations;
    EXPECT_EQ(bfgs.error, window.Objective()(bfgs.theta));
    EXPECT_LE((bfgs.theta - simplex.theta).lpNorm<Eigen::Infinity>(), 0.1);
    // A warm start from the optimum stops at once.
    options.start = bfgs.theta;
    options.initial_step = 0.2;
    options.max_evaluations = 45;
    const EmbeddingCvResult warm = window.Run(options);
    EXPECT_LE(warm.error, bfgs.error);
    EXPECT_LE(warm.evaluations, 3);
  }
}

TEST(EmbeddingCvGradientTest, DefaultSearchIsNelderMead) {
  EXPECT_EQ(EmbeddingCvOptions{}.search, CvSearch::kNelderMead);
  EXPECT_EQ(NpRepsConfig{}.cv_search, CvSearch::kNelderMead);
  // The default reports what an explicit Nelder-Mead search reports, bit for bit.
  const PendulumWindow window(8, 30, {0, 0, 0});
  const EmbeddingCvResult by_default = window.Run({});
  EmbeddingCvOptions explicit_options;
  explicit_options.search = CvSearch::kNelderMead;
  const EmbeddingCvResult simplex = window.Run(explicit_options);
  EXPECT_TRUE(by_default.theta == simplex.theta);
  EXPECT_EQ(by_default.error, simplex.error);
  EXPECT_EQ(by_default.evaluations, simplex.evaluations);
}

}  // namespace
}  // namespace srl::runtime::learn
