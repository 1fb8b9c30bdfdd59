#include "runtime/learn/rff_policy.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "runtime/learn/embedding.h"
#include "runtime/learn/kernels.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

Eigen::MatrixXd RandomMatrix(uint64_t seed, int rows, int cols, double scale = 1.0) {
  Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = Normal(rng, 0.0, scale);
  }
  return m;
}

TEST(RffPolicyTest, FeaturesApproximateGaussianKernelAtRateOneOverSqrtF) {
  const Eigen::MatrixXd x = RandomMatrix(1, 40, 3);
  const Eigen::Vector3d l(0.8, 1.2, 1.0);
  const Eigen::MatrixXd exact = GaussianKernel(x, x, l);
  std::vector<double> scaled_errors;
  for (int f : {100, 400, 1600, 6400}) {
    double sum_sq = 0.0;
    for (uint64_t seed = 0; seed < 4; ++seed) {
      const Eigen::MatrixXd phi = RandomFourierFeatures(3, f, seed).Map(x, l);
      sum_sq += (phi * phi.transpose() - exact).squaredNorm();
    }
    const double rms = std::sqrt(sum_sq / (4.0 * static_cast<double>(exact.size())));
    scaled_errors.push_back(rms * std::sqrt(static_cast<double>(f)));
  }
  // rms error * sqrt(F) stays constant (Monte Carlo rate): within 25 % of its first value.
  for (double e : scaled_errors) EXPECT_NEAR(e, scaled_errors[0], 0.25 * scaled_errors[0]);
  EXPECT_GT(scaled_errors[0], 0.1);
}

TEST(RffPolicyTest, SharedMultiplierProjectionMatchesMap) {
  const RandomFourierFeatures rff(2, 50, 3);
  const Eigen::MatrixXd x = RandomMatrix(2, 10, 2);
  const Eigen::Vector2d base(0.5, 2.0);
  const Eigen::MatrixXd direct = rff.Map(x, 3.0 * base);
  const Eigen::MatrixXd via = rff.FromProjection(rff.Project(x, base), 1.0 / 3.0);
  EXPECT_LT((direct - via).cwiseAbs().maxCoeff(), 1e-12);
}

// Function-space closed form of ordinary Bayesian linear regression.
TEST(RffPolicyTest, EqualWeightsGiveOrdinaryBayesianRegression) {
  const Eigen::MatrixXd phi = RandomMatrix(4, 30, 12, 0.3);
  const Eigen::MatrixXd a = RandomMatrix(5, 30, 2);
  const Eigen::MatrixXd phi_star = RandomMatrix(6, 5, 12, 0.3);
  const double sp = 1.7, sn = 0.4;
  const BayesianLinearFit fit = FitTemperedRegression(phi, a, Eigen::VectorXd::Ones(30), sp, sn);
  const Eigen::MatrixXd gram =
      sp * sp * phi * phi.transpose() + sn * sn * Eigen::MatrixXd::Identity(30, 30);
  const Eigen::MatrixXd cross = sp * sp * phi_star * phi.transpose();
  const Eigen::MatrixXd mean = cross * gram.ldlt().solve(a);
  const Eigen::MatrixXd cov =
      sp * sp * phi_star * phi_star.transpose() - cross * gram.ldlt().solve(cross.transpose());
  EXPECT_LT((PredictiveMean(fit, phi_star) - mean).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::VectorXd var = PredictiveVariance(fit, phi_star);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(var[i], sn * sn + cov(i, i), 1e-10);
}

TEST(RffPolicyTest, ZeroWeightSamplesHaveNoInfluence) {
  const Eigen::MatrixXd phi = RandomMatrix(7, 20, 8, 0.3);
  const Eigen::MatrixXd a = RandomMatrix(8, 20, 1);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(20, 0.2, 2.0);
  Eigen::MatrixXd phi_more(25, 8), a_more(25, 1);
  phi_more << phi, RandomMatrix(9, 5, 8, 0.3);
  a_more << a, Eigen::MatrixXd::Constant(5, 1, 1e3);
  Eigen::VectorXd w_more(25);
  w_more << w, Eigen::VectorXd::Zero(5);
  const BayesianLinearFit base = FitTemperedRegression(phi, a, w, 1.0, 0.3);
  const BayesianLinearFit more = FitTemperedRegression(phi_more, a_more, w_more, 1.0, 0.3);
  EXPECT_LT((base.mean - more.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((base.covariance - more.covariance).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(TemperedLogEvidence(phi, a, w, 1.0, 0.3),
              TemperedLogEvidence(phi_more, a_more, w_more, 1.0, 0.3), 1e-9);
}

TEST(RffPolicyTest, IntegerWeightEqualsRepeatedSample) {
  const Eigen::MatrixXd phi = RandomMatrix(10, 6, 4, 0.5);
  const Eigen::MatrixXd a = RandomMatrix(11, 6, 1);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(6);
  w[2] = 3.0;
  Eigen::MatrixXd phi_rep(8, 4), a_rep(8, 1);
  phi_rep << phi, phi.row(2), phi.row(2);
  a_rep << a, a.row(2), a.row(2);
  const BayesianLinearFit tempered = FitTemperedRegression(phi, a, w, 1.0, 0.5);
  const BayesianLinearFit repeated =
      FitTemperedRegression(phi_rep, a_rep, Eigen::VectorXd::Ones(8), 1.0, 0.5);
  EXPECT_LT((tempered.mean - repeated.mean).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RffPolicyTest, TemperedEvidenceMatchesDenseFormula) {
  const Eigen::MatrixXd phi = RandomMatrix(12, 15, 6, 0.4);
  const Eigen::MatrixXd a = RandomMatrix(13, 15, 2);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(15, 0.3, 2.5);
  const double sp = 1.3, sn = 0.6;
  const Eigen::MatrixXd c =
      sp * sp * phi * phi.transpose() + Eigen::MatrixXd((sn * sn * w.cwiseInverse()).asDiagonal());
  const Eigen::LLT<Eigen::MatrixXd> llt(c);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  double expected = 0.0;
  for (int k = 0; k < 2; ++k) {
    expected += -0.5 * a.col(k).dot(llt.solve(a.col(k))) - 0.5 * log_det -
                7.5 * std::log(2 * std::numbers::pi);
    for (int i = 0; i < 15; ++i) {
      expected +=
          0.5 * (1 - w[i]) * std::log(2 * std::numbers::pi * sn * sn) - 0.5 * std::log(w[i]);
    }
  }
  EXPECT_NEAR(TemperedLogEvidence(phi, a, w, sp, sn), expected, 1e-9 * std::abs(expected));
}

RffPolicy MakePolicy(bool bound_mean = false) {
  const Eigen::MatrixXd x = RandomMatrix(14, 40, 2);
  Eigen::MatrixXd a(40, 1);
  for (int i = 0; i < 40; ++i) a(i, 0) = std::sin(x(i, 0));
  RandomFourierFeatures rff(2, 50, 4);
  const Eigen::Vector2d l(1.0, 1.0);
  BayesianLinearFit fit =
      FitTemperedRegression(rff.Map(x, l), a, Eigen::VectorXd::Ones(40), 1.0, 0.3);
  return RffPolicy(std::move(rff), l, std::move(fit), Eigen::VectorXd::Constant(1, 0.5),
                   bound_mean);
}

TEST(RffPolicyTest, ExplorationMatchesPredictiveMoments) {
  const RffPolicy policy = MakePolicy();
  const Eigen::MatrixXd state = Eigen::MatrixXd::Constant(1, 2, 0.3);
  const double mean = policy.Mean(state)(0, 0), var = policy.Variance(state)[0];
  std::vector<Rng> rngs{Rng(5)};
  const int draws = 20000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < draws; ++k) {
    const double a = policy.Act(state, rngs, true)(0, 0);
    sum += a;
    sum_sq += a * a;
  }
  const double sample_mean = sum / draws, sample_var = sum_sq / draws - sample_mean * sample_mean;
  EXPECT_NEAR(sample_mean, mean, 4.0 * std::sqrt(var / draws));
  EXPECT_NEAR(sample_var, var, 4.0 * var * std::sqrt(2.0 / draws));
}

TEST(RffPolicyTest, EachRowDrawsFromItsOwnStream) {
  const RffPolicy policy = MakePolicy();
  const Eigen::MatrixXd states = RandomMatrix(15, 3, 2);
  std::vector<Rng> rngs{Rng(1), Rng(2), Rng(3)};
  const Eigen::MatrixXd all = policy.Act(states, rngs, true);
  std::vector<Rng> one{Rng(2)};
  // Equal up to rounding: a one-row product and a many-row product may sum in another order
  // (BLAS gemv vs gemm); another stream would give a different draw altogether.
  EXPECT_NEAR(policy.Act(states.row(1), one, true)(0, 0), all(1, 0), 1e-12 * std::abs(all(1, 0)));
  std::vector<Rng> none;
  EXPECT_EQ(policy.Act(states, none, false), policy.Mean(states));
  EXPECT_THROW(policy.Act(states, none, true), std::invalid_argument);
  std::vector<Rng> wide{Rng(1), Rng(2), Rng(3)};
  const Eigen::MatrixXd clipped = policy.ActClipped(states * 10, wide, true);
  EXPECT_LE(clipped.cwiseAbs().maxCoeff(), 0.5);
}

// The fitted mean of sin(x) passes the limit 0.5: bounded, the policy draws around the
// clipped mean with the same predictive variance, so about half of the draws stay inside.
TEST(RffPolicyTest, BoundedMeanIsClippedBeforeTheDraw) {
  const RffPolicy free = MakePolicy(false), bounded = MakePolicy(true);
  EXPECT_FALSE(free.bound_mean());
  EXPECT_TRUE(bounded.bound_mean());
  const Eigen::MatrixXd state = Eigen::MatrixXd::Constant(1, 2, 1.5);  // fitted mean 0.6
  const double unbounded = free.Mean(state)(0, 0);
  ASSERT_GT(unbounded, 0.55);
  EXPECT_EQ(bounded.Mean(state)(0, 0), 0.5);
  EXPECT_EQ(bounded.Variance(state)[0], free.Variance(state)[0]);
  Eigen::MatrixXd mean, std;
  ASSERT_TRUE(bounded.Distribution(state, &mean, &std));
  EXPECT_EQ(mean(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(std(0, 0), std::sqrt(free.Variance(state)[0]));
  std::vector<Rng> none;
  EXPECT_EQ(bounded.Act(state, none, false)(0, 0), 0.5);
  // The same stream gives draws shifted by exactly the clipped amount.
  std::vector<Rng> a{Rng(11)}, b{Rng(11)};
  const int draws = 4000;
  int inside = 0;
  for (int k = 0; k < draws; ++k) {
    const double x = bounded.Act(state, a, true)(0, 0), y = free.Act(state, b, true)(0, 0);
    EXPECT_NEAR(x - y, 0.5 - unbounded, 1e-12);
    inside += x < 0.5;
  }
  EXPECT_NEAR(static_cast<double>(inside) / draws, 0.5, 4.0 * 0.5 / std::sqrt(draws));
  // Inside the limit nothing changes.
  const Eigen::MatrixXd low = Eigen::MatrixXd::Constant(1, 2, 0.1);
  EXPECT_EQ(bounded.Mean(low), free.Mean(low));
}

TEST(RffPolicyTest, InitialPolicyIsWideZeroMeanGaussian) {
  const GaussianInitialPolicy policy(Eigen::VectorXd::Constant(1, 30.0), 1.0);
  EXPECT_EQ(policy.Act(Eigen::MatrixXd::Zero(4, 3), {}, false), Eigen::MatrixXd::Zero(4, 1));
  std::vector<Rng> rngs{Rng(9)};
  const int draws = 20000;
  double sum = 0.0, sum_sq = 0.0, clipped_max = 0.0;
  for (int k = 0; k < draws; ++k) {
    const double a = policy.Act(Eigen::MatrixXd::Zero(1, 3), rngs, true)(0, 0);
    sum += a;
    sum_sq += a * a;
    clipped_max =
        std::max(clipped_max, std::abs(ClipActions(Eigen::MatrixXd::Constant(1, 1, a),
                                                   Eigen::VectorXd::Constant(1, 30.0))(0, 0)));
  }
  EXPECT_NEAR(sum / draws, 0.0, 4.0 * 30.0 / std::sqrt(draws));
  EXPECT_NEAR(std::sqrt(sum_sq / draws), 30.0, 30.0 * 4.0 / std::sqrt(2.0 * draws));
  EXPECT_LE(clipped_max, 30.0);
}

TEST(RffPolicyTest, FitRecoversSmoothMeanAndNoiseLevel) {
  Rng rng(17);
  const int rollouts = 10, steps = 30, n = rollouts * steps;
  Eigen::MatrixXd x(n, 1), a(n, 1);
  std::vector<int> ids;
  for (int i = 0; i < n; ++i) {
    x(i, 0) = UniformReal(rng, -3.0, 3.0);
    a(i, 0) = 2.0 * std::sin(x(i, 0)) + Normal(rng, 0.0, 0.2);
    ids.push_back(i / steps);
  }
  const Rollouts split = SplitRollouts(ids);
  const Eigen::VectorXd base = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 1);
  for (PolicyFitMethod method : {PolicyFitMethod::kHeldOut, PolicyFitMethod::kEvidence}) {
    RffPolicyOptions options;
    options.method = method;
    const RffPolicyFit fit = FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), split, base,
                                          Eigen::VectorXd::Constant(1, 5.0), options, 3);
    EXPECT_NEAR(fit.hyper.noise_std, 0.2, 0.05);
    const Eigen::MatrixXd grid = Eigen::VectorXd::LinSpaced(13, -2.5, 2.5);
    const Eigen::MatrixXd mean = fit.policy->Mean(grid);
    for (int i = 0; i < 13; ++i) EXPECT_NEAR(mean(i, 0), 2.0 * std::sin(grid(i, 0)), 0.15);
  }
}

TEST(RffPolicyTest, FitHonoursTheMeanRange) {
  const int n = 40;
  Eigen::MatrixXd x = Eigen::VectorXd::LinSpaced(n, -1, 1), a = 3.0 * x;
  std::vector<int> ids;
  for (int i = 0; i < n; ++i) ids.push_back(i / 10);
  RffPolicyOptions options;
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 2.0);
  const RffPolicyFit free = FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids),
                                         Eigen::VectorXd::Ones(1), limit, options, 1);
  options.mean_range = PolicyMeanRange::kBounded;
  const RffPolicyFit bounded = FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids),
                                            Eigen::VectorXd::Ones(1), limit, options, 1);
  const Eigen::MatrixXd edge = Eigen::MatrixXd::Constant(1, 1, 0.95);
  EXPECT_GT(free.policy->Mean(edge)(0, 0), 2.5);
  EXPECT_EQ(bounded.policy->Mean(edge)(0, 0), 2.0);
  EXPECT_EQ(bounded.hyper.noise_std, free.hyper.noise_std);  // the fit itself is unchanged
}

// The policy fit of a pendulum window after an update: weights favouring the samples near
// upright, as the dual's would.
struct PendulumFit {
  SampleBatch batch;
  Eigen::VectorXd weights, base;

  explicit PendulumFit(int first) : batch(testing::PendulumBatch(5, first, 16, 30)) {
    const Eigen::VectorXd score = batch.rewards / 20.0;
    weights = (score.array() - score.maxCoeff()).exp().matrix();
    weights *= static_cast<double>(weights.size()) / weights.sum();
    base = MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1);
  }
  RffPolicyFit Run(const RffPolicyOptions& options) const {
    return FitRffPolicy(batch.x, batch.sampled_actions, weights, SplitRollouts(batch.rollout_id),
                        base, Eigen::VectorXd::Constant(1, 30.0), options, 9);
  }
};

// As the CV's warm start (embedding_cv_test.cc): an objective at least the cold search's and
// the same policy, in fewer evaluations, from the cold optimum and from the previous window's.
TEST(RffPolicyTest, WarmStartFitsTheColdPolicyWithFewerEvaluations) {
  const PendulumFit now(4), before(0);
  RffPolicyOptions cold_options;
  cold_options.feature_count = 100;
  const RffPolicyFit cold = now.Run(cold_options);
  const RffPolicyFit previous = before.Run(cold_options);
  ASSERT_EQ(cold.hyper.theta.size(), 3);
  EXPECT_EQ(cold.hyper.theta[0], std::log(cold.hyper.length_multiplier));
  EXPECT_EQ(cold.hyper.theta[2], std::log(cold.hyper.noise_std));
  EXPECT_GT((previous.hyper.theta - cold.hyper.theta).lpNorm<Eigen::Infinity>(), 0.02);
  for (const Eigen::VectorXd& start : {cold.hyper.theta, previous.hyper.theta}) {
    RffPolicyOptions options = cold_options;
    options.start = start;
    options.initial_step = 0.2;
    options.max_evaluations = 45;
    const RffPolicyFit warm = now.Run(options);
    // Maximised: the held-out log density, at least the cold one's to the relative tolerance.
    EXPECT_GE(warm.hyper.objective,
              cold.hyper.objective - cold_options.value_tolerance * std::abs(cold.hyper.objective))
        << start.transpose();
    // Not the cold theta itself: the held-out density is flat in log sigma_p here (the warm
    // searches end 1.0-1.2 from the cold optimum in it, with a higher objective than the cold
    // search stopped at), so the policies are compared where they act, on the window's states.
    const Eigen::MatrixXd gap = warm.policy->Mean(now.batch.x) - cold.policy->Mean(now.batch.x);
    EXPECT_LE(std::sqrt(gap.squaredNorm() / static_cast<double>(gap.size())),
              0.25 * cold.hyper.noise_std);
    EXPECT_NEAR(warm.hyper.theta[2], cold.hyper.theta[2], 0.1);  // log sigma_n
    EXPECT_LT(warm.hyper.evaluations, cold.hyper.evaluations);
    EXPECT_LE(warm.hyper.evaluations, 45);
  }
}

TEST(RffPolicyTest, NoiseFloorHolds) {
  const int n = 40;
  Eigen::MatrixXd x = Eigen::VectorXd::LinSpaced(n, -1, 1), a = 0.5 * x;
  std::vector<int> ids;
  for (int i = 0; i < n; ++i) ids.push_back(i / 10);
  RffPolicyOptions options;
  options.noise_floor_fraction = 0.01;
  const RffPolicyFit fit =
      FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids), Eigen::VectorXd::Ones(1),
                   Eigen::VectorXd::Constant(1, 2.0), options, 1);
  EXPECT_GE(fit.hyper.noise_std, 0.02);
}

// Censored draws leave the likelihood flat beyond the limit, so the free search may widen the
// prior over mean functions far past the actions; with a cap the predictive std away from the
// data is at most that of the prior the cap allows.
TEST(RffPolicyTest, PriorStdCapBoundsThePolicyAwayFromItsData) {
  Rng rng(5);
  const int rollouts = 8, steps = 25, n = rollouts * steps;
  const double limit = 2.0;
  Eigen::MatrixXd x(n, 1), a(n, 1);
  std::vector<int> ids;
  for (int i = 0; i < n; ++i) {
    x(i, 0) = UniformReal(rng, -1.0, 1.0);
    a(i, 0) = std::clamp(6.0 * x(i, 0) + Normal(rng, 0.0, 0.5), -limit, limit);
    ids.push_back(i / steps);
  }
  const Eigen::VectorXd limits = Eigen::VectorXd::Constant(1, limit);
  const CensoredSides sides = CensoredSidesOf(a, limits);
  const Eigen::VectorXd base = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 1);
  RffPolicyOptions options;
  const RffPolicyFit free = FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids), base,
                                         limits, options, 2, &sides);
  options.prior_std_max = limit;
  const RffPolicyFit capped = FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids), base,
                                           limits, options, 2, &sides);
  EXPECT_GT(free.hyper.prior_std, 2.0 * limit);  // the cap binds on this window
  EXPECT_LE(capped.hyper.prior_std, limit);
  const Eigen::MatrixXd far = Eigen::MatrixXd::Constant(1, 1, 40.0);
  const double bound = std::hypot(limit, capped.hyper.noise_std);
  EXPECT_LE(std::sqrt(capped.policy->Variance(far)[0]), 1.01 * bound);
  EXPECT_GT(std::sqrt(free.policy->Variance(far)[0]), 2.0 * bound);
  // Where the data are, both fits follow them: inside the limits the means agree with the
  // uncensored line 6x to within the noise.
  const Eigen::MatrixXd inside = Eigen::MatrixXd::Constant(1, 1, 0.1);
  EXPECT_NEAR(capped.policy->Mean(inside)(0, 0), 0.6, 0.5);
  EXPECT_NEAR(free.policy->Mean(inside)(0, 0), 0.6, 0.5);
  options.prior_std_max = 0.0;
  EXPECT_THROW(FitRffPolicy(x, a, Eigen::VectorXd::Ones(n), SplitRollouts(ids), base, limits,
                            options, 2, &sides),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime::learn
