#include "runtime/learn/policy_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/core/random.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime::learn {
namespace {

Eigen::MatrixXd Column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

TEST(PolicyStepTest, GaussianKlMatchesClosedForms) {
  // KL(N(1, 1) || N(0, 1)) = 1/2; KL(N(0, 4) || N(0, 1)) = (4 - 1 - log 4) / 2;
  // KL(N(0, 1) || N(0, 4)) = (1/4 - 1 + log 4) / 2; equal distributions give 0.
  const Eigen::VectorXd kl = GaussianKl(Column({1.0, 0.0, 0.0, 3.0}), Column({1.0, 2.0, 1.0, 0.5}),
                                        Column({0.0, 0.0, 0.0, 3.0}), Column({1.0, 1.0, 2.0, 0.5}));
  EXPECT_DOUBLE_EQ(kl[0], 0.5);
  EXPECT_NEAR(kl[1], 0.5 * (4.0 - 1.0 - std::log(4.0)), 1e-15);
  EXPECT_NEAR(kl[2], 0.5 * (0.25 - 1.0 + std::log(4.0)), 1e-15);
  EXPECT_EQ(kl[3], 0.0);
  // Two dimensions add.
  Eigen::MatrixXd m1(1, 2), s1(1, 2), m0(1, 2), s0(1, 2);
  m1 << 1.0, 2.0;
  s1 << 1.0, 1.0;
  m0 << 0.0, 0.0;
  s0 << 1.0, 1.0;
  EXPECT_DOUBLE_EQ(GaussianKl(m1, s1, m0, s0)[0], 0.5 + 2.0);
}

// The anchor rows' weighted squared errors are nu times the mean part of the mean KL, for any
// fitted means: that is what makes the refit the Lagrangian of the bound.
TEST(PolicyStepTest, AnchorRowsWeighTheMeanPartOfTheKl) {
  Rng rng(3);
  const int n = 5, p = 7, k = 2;
  const double nu = 12.5, noise_std = 0.7, weight = 2.0;
  PolicyAnchor anchor;
  anchor.x = Eigen::MatrixXd::Zero(p, 3);
  anchor.mean.resize(p, k);
  anchor.std.resize(p, k);
  Eigen::MatrixXd fitted(p, k);
  for (int j = 0; j < p; ++j) {
    const double s = UniformReal(rng, 0.5, 3.0);  // the same in both dimensions
    for (int c = 0; c < k; ++c) {
      anchor.mean(j, c) = Normal(rng, 0.0, 2.0);
      anchor.std(j, c) = s;
      fitted(j, c) = Normal(rng, 0.0, 2.0);
    }
  }
  const AnchoredData data =
      AnchorRows(Eigen::MatrixXd::Ones(n, 3), Eigen::MatrixXd::Zero(n, k),
                 Eigen::VectorXd::Constant(n, weight), nullptr, anchor, nu);
  ASSERT_EQ(data.x.rows(), n + p);
  ASSERT_EQ(data.weights.size(), n + p);
  EXPECT_TRUE((data.weights.head(n).array() == weight).all());
  EXPECT_NEAR(data.weights.tail(p).sum(), nu * n * weight, 1e-12 * nu * n * weight);
  EXPECT_EQ(data.sides.size(), 0);
  double penalty = 0.0;
  for (int j = 0; j < p; ++j) {
    penalty += data.weights[n + j] *
               (data.targets.row(n + j) - fitted.row(j)).squaredNorm() / (2 * noise_std * noise_std);
  }
  // The factor: nu W P / (sn^2 sum_j q_j), W the samples' weight, q_j = 1 / s_j^2.
  const double q = anchor.std.col(0).array().square().inverse().sum();
  const double factor = nu * n * weight * p / (noise_std * noise_std * q);
  const Eigen::VectorXd kl = GaussianKl(fitted, anchor.std, anchor.mean, anchor.std);  // mean part
  EXPECT_NEAR(penalty, factor * kl.mean(), 1e-12 * penalty);
  // With censoring, the anchor rows are observed exactly.
  const CensoredSides sides = CensoredSides::Constant(n, k, 1);
  const AnchoredData censored = AnchorRows(Eigen::MatrixXd::Ones(n, 3), Eigen::MatrixXd::Zero(n, k),
                                           Eigen::VectorXd::Ones(n), &sides, anchor, nu);
  ASSERT_EQ(censored.sides.rows(), n + p);
  EXPECT_TRUE((censored.sides.topRows(n) == 1).all());
  EXPECT_TRUE((censored.sides.bottomRows(p) == 0).all());
}

// A window whose re-weighted actions ask for a large move from the previous policy N(0, 0.4^2):
// a = 3 sin(2 x) + noise on x in [-1, 1].
struct StepProblem {
  Eigen::MatrixXd x, a;
  std::vector<int> ids;
  PolicyAnchor anchor;
  Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 10.0);
  RffPolicyOptions options;

  explicit StepProblem(double previous_std = 0.4) {
    const int n = 120;
    Rng rng(11);
    x.resize(n, 1);
    a.resize(n, 1);
    for (int i = 0; i < n; ++i) {
      x(i, 0) = UniformReal(rng, -1.0, 1.0);
      a(i, 0) = 3.0 * std::sin(2.0 * x(i, 0)) + Normal(rng, 0.0, 0.3);
      ids.push_back(i / 12);
    }
    anchor.x = x.bottomRows(48);  // the newest four roll-outs
    anchor.mean = Eigen::MatrixXd::Zero(48, 1);
    anchor.std = Eigen::MatrixXd::Constant(48, 1, previous_std);
  }
  RffPolicyFit Fit(const CensoredSides* sides = nullptr, const Eigen::MatrixXd* actions = nullptr) const {
    return FitRffPolicy(x, actions ? *actions : a, Eigen::VectorXd::Ones(x.rows()),
                        SplitRollouts(ids), Eigen::VectorXd::Constant(1, 0.5), limit, options, 5,
                        sides);
  }
};

TEST(PolicyStepTest, BoundsTheKlFromThePreviousPolicy) {
  const StepProblem problem;
  RffPolicyFit fit = problem.Fit();
  const Eigen::MatrixXd free_mean = fit.policy->Mean(problem.anchor.x);
  const double free_kl = MeanKlFrom(*fit.policy, problem.anchor);
  const double free_noise = fit.policy->fit().noise_std, free_prior = fit.policy->fit().prior_std;
  ASSERT_GT(free_kl, 1.0);  // the free fit moves well beyond the bound
  PolicyStepOptions step;
  step.bound = 0.5;
  const BoundedPolicy bounded =
      BoundPolicyStep(std::move(fit.policy), problem.x, problem.a, Eigen::VectorXd::Ones(120),
                      nullptr, problem.limit, problem.anchor, problem.options, step);
  EXPECT_EQ(bounded.outcome.free_kl, free_kl);
  EXPECT_TRUE(bounded.outcome.reached);
  EXPECT_GT(bounded.outcome.multiplier, 0.0);
  EXPECT_GT(bounded.outcome.fits, 0);
  EXPECT_LE(bounded.outcome.fits, step.max_fits);
  // The returned policy's KL is the recorded one, within [0.9, 1] of the bound.
  EXPECT_DOUBLE_EQ(MeanKlFrom(*bounded.policy, problem.anchor), bounded.outcome.kl);
  EXPECT_LE(bounded.outcome.kl, 0.5);
  EXPECT_GE(bounded.outcome.kl, 0.45);
  // It keeps the free fit's hyper-parameters and moves the mean towards the previous one (0),
  // in the same direction: on average it shrinks the move, it does not reverse it.
  EXPECT_EQ(bounded.policy->fit().noise_std, free_noise);
  EXPECT_EQ(bounded.policy->fit().prior_std, free_prior);
  const Eigen::MatrixXd mean = bounded.policy->Mean(problem.anchor.x);
  EXPECT_LT(mean.cwiseAbs().mean(), 0.8 * free_mean.cwiseAbs().mean());
  EXPECT_GT(mean.cwiseProduct(free_mean).sum(), 0.0);
  // The regression data for the reference GP: the window, then one row per anchor state.
  EXPECT_EQ(bounded.data.x.rows(), 120 + 48);
  EXPECT_EQ(bounded.data.targets.rows(), 120 + 48);
}

TEST(PolicyStepTest, LeavesAFitWithinTheBoundAlone) {
  const StepProblem problem;
  RffPolicyFit fit = problem.Fit();
  const RffPolicy* free = fit.policy.get();
  PolicyStepOptions step;
  step.bound = 1e3;
  const BoundedPolicy loose =
      BoundPolicyStep(std::move(fit.policy), problem.x, problem.a, Eigen::VectorXd::Ones(120),
                      nullptr, problem.limit, problem.anchor, problem.options, step);
  EXPECT_EQ(loose.policy.get(), free);
  EXPECT_EQ(loose.outcome.multiplier, 0.0);
  EXPECT_EQ(loose.outcome.fits, 0);
  EXPECT_EQ(loose.outcome.kl, loose.outcome.free_kl);
  EXPECT_EQ(loose.data.x.rows(), 120);
  // Without an anchor there is nothing to bound: the KL is unknown and the fit stands.
  RffPolicyFit again = problem.Fit();
  const BoundedPolicy unanchored =
      BoundPolicyStep(std::move(again.policy), problem.x, problem.a, Eigen::VectorXd::Ones(120),
                      nullptr, problem.limit, PolicyAnchor{}, problem.options, PolicyStepOptions{});
  EXPECT_TRUE(std::isnan(unanchored.outcome.free_kl));
  EXPECT_EQ(unanchored.outcome.fits, 0);
}

TEST(PolicyStepTest, BoundsACensoredFit) {
  StepProblem problem;
  problem.limit = Eigen::VectorXd::Constant(1, 2.0);  // a third of the actions lie beyond it
  const Eigen::MatrixXd executed = ClipActions(problem.a, problem.limit);
  const CensoredSides sides = CensoredSidesOf(executed, problem.limit);
  ASSERT_GT((sides != 0).count(), 20);
  RffPolicyFit fit = problem.Fit(&sides, &executed);
  ASSERT_GT(MeanKlFrom(*fit.policy, problem.anchor), 1.0);
  const BoundedPolicy bounded =
      BoundPolicyStep(std::move(fit.policy), problem.x, executed, Eigen::VectorXd::Ones(120),
                      &sides, problem.limit, problem.anchor, problem.options, PolicyStepOptions{});
  EXPECT_TRUE(bounded.outcome.reached);
  EXPECT_LE(bounded.outcome.kl, 0.5);
  EXPECT_GE(bounded.outcome.kl, 0.45);
  EXPECT_EQ(bounded.data.sides.rows(), 120 + 48);
}

// A previous policy far narrower than the fitted noise: the variance part of the KL alone
// exceeds the bound, which no pull on the mean can remove. The largest nu is returned and
// the outcome says so; its mean is at the previous one.
TEST(PolicyStepTest, SaysWhenOnlyTheNoiseExceedsTheBound) {
  const StepProblem problem(0.01);
  RffPolicyFit fit = problem.Fit();
  const BoundedPolicy bounded =
      BoundPolicyStep(std::move(fit.policy), problem.x, problem.a, Eigen::VectorXd::Ones(120),
                      nullptr, problem.limit, problem.anchor, problem.options, PolicyStepOptions{});
  EXPECT_FALSE(bounded.outcome.reached);
  EXPECT_GT(bounded.outcome.kl, 0.5);
  EXPECT_LT(bounded.outcome.kl, bounded.outcome.free_kl);
  EXPECT_LT(bounded.policy->Mean(problem.anchor.x).cwiseAbs().maxCoeff(), 0.05);
}

}  // namespace
}  // namespace srl::runtime::learn
