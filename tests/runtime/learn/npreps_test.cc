#include "runtime/learn/npreps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runtime/core/errors.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/gp_policy.h"
#include "tests/runtime/learn/reference_dual.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

using testing::LinearBatch;

const Eigen::VectorXd kLimit = Eigen::VectorXd::Constant(1, 2.0);

NpRepsConfig SmallConfig() {
  NpRepsConfig config;
  config.cv_evaluations = 60;
  config.rff_features = 60;
  return config;
}

TEST(NpRepsTest, UpdateMeetsKlBoundAndReportsEveryStage) {
  const SampleBatch batch = LinearBatch(1, 8, 20);
  const UpdateResult result = NpRepsUpdate(SmallConfig(), batch, kLimit, 42);
  const UpdateReport& r = result.report;
  ASSERT_NE(result.policy, nullptr);
  EXPECT_EQ(r.n, 160);
  EXPECT_EQ(r.m, 168);
  EXPECT_TRUE(r.solver_status == "Solve_Succeeded" ||
              r.solver_status == "Solved_To_Acceptable_Level")
      << r.solver_status;
  EXPECT_GT(r.solver_iterations, 0);
  EXPECT_LE(r.kl, 1.1 * 0.5);
  EXPECT_GE(r.kl, 0.9 * 0.5);
  EXPECT_GT(r.eta, 0.0);
  EXPECT_GT(r.ess, 1.0);
  EXPECT_LT(r.ess, 160.0);
  EXPECT_NEAR(r.weights.mean(), 1.0, 1e-12);
  EXPECT_EQ(r.state_kernel_lengths.size(), 2);
  EXPECT_GE(r.lambda, 1e-6);
  EXPECT_LE(r.lambda, 10.0);
  EXPECT_GT(r.cv_evaluations, 0);
  EXPECT_GE(r.policy.noise_std, 1e-3 * 2.0);
  EXPECT_GE(r.seconds.kernels, 0.0);
  EXPECT_EQ(result.policy->action_size(), 1);
}

TEST(NpRepsTest, BellmanCvStateKernelIsAMultipleOfTheMedianRuleAndTheDualUsesIt) {
  const SampleBatch batch = testing::PendulumBatch(5, 0, 8, 30);
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 30.0);
  NpRepsConfig config = SmallConfig();
  const UpdateReport median = NpRepsUpdate(config, batch, limit, 4).report;
  config.state_kernel = StateKernelRule::kBellmanCv;
  const UpdateReport cv = NpRepsUpdate(config, batch, limit, 4).report;
  EXPECT_EQ(median.state_kernel_multiplier, 1.0);
  EXPECT_EQ(median.state_kernel_errors.size(), 0);
  ASSERT_EQ(cv.state_kernel_errors.size(), 7);
  Eigen::Index best = 0;
  const double least = cv.state_kernel_errors.minCoeff(&best);
  EXPECT_TRUE(std::isfinite(least));
  EXPECT_EQ(cv.state_kernel_multiplier, StateKernelCvOptions{}.multipliers[best]);
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_EQ(cv.state_kernel_lengths[k],
              cv.state_kernel_multiplier * median.state_kernel_lengths[k]);
  }
  // The k_sa search does not depend on the rule (it scores in the median rule's k_s).
  EXPECT_EQ(cv.lambda, median.lambda);
  // The dual the update solved is the one at the chosen k_s.
  const testing::ReferenceSolution reference =
      testing::SolveReference(testing::KernelDualOf(batch, cv));
  EXPECT_NEAR(cv.dual_value, reference.value, 1e-6 * std::abs(reference.value));
}

TEST(NpRepsTest, IpoptAgreesWithReferenceOnKernelDual) {
  const SampleBatch batch = LinearBatch(2, 6, 15);
  const UpdateReport r = NpRepsUpdate(SmallConfig(), batch, kLimit, 7).report;
  const DualProblem problem = testing::KernelDualOf(batch, r);
  const testing::ReferenceSolution reference = testing::SolveReference(problem);
  EXPECT_NEAR(r.dual_value, reference.value, 1e-6 * std::abs(reference.value));
}

TEST(NpRepsTest, SameSeedGivesBitIdenticalResult) {
  const SampleBatch batch = LinearBatch(3, 6, 15);
  const UpdateResult a = NpRepsUpdate(SmallConfig(), batch, kLimit, 5);
  const UpdateResult b = NpRepsUpdate(SmallConfig(), batch, kLimit, 5);
  EXPECT_EQ(a.report.eta, b.report.eta);
  EXPECT_EQ(a.report.kl, b.report.kl);
  EXPECT_EQ(a.report.dual_value, b.report.dual_value);
  EXPECT_EQ(a.report.lambda, b.report.lambda);
  EXPECT_EQ(a.report.solver_iterations, b.report.solver_iterations);
  EXPECT_TRUE(a.report.weights == b.report.weights);
  EXPECT_TRUE(a.report.embedding_state_lengths == b.report.embedding_state_lengths);
  EXPECT_EQ(a.report.policy.noise_std, b.report.policy.noise_std);
  const auto& rff_a = dynamic_cast<const RffPolicy&>(*a.policy);
  const auto& rff_b = dynamic_cast<const RffPolicy&>(*b.policy);
  EXPECT_TRUE(rff_a.fit().mean == rff_b.fit().mean);
  EXPECT_TRUE(rff_a.fit().covariance == rff_b.fit().covariance);
  EXPECT_TRUE(a.policy->Mean(batch.x) == b.policy->Mean(batch.x));
  const UpdateResult c = NpRepsUpdate(SmallConfig(), batch, kLimit, 6);
  EXPECT_FALSE(a.policy->Mean(batch.x) == c.policy->Mean(batch.x));
}

// cv_search: the default is Nelder-Mead (what every recorded run did); quasi_newton is the
// option, reaching at least the same CV error with fewer evaluations.
TEST(NpRepsTest, CvSearchDefaultsToNelderMead) {
  const SampleBatch batch = LinearBatch(1, 8, 20);
  NpRepsConfig config = SmallConfig();
  const UpdateReport by_default = NpRepsUpdate(config, batch, kLimit, 42).report;
  config.cv_search = CvSearch::kNelderMead;
  const UpdateReport simplex = NpRepsUpdate(config, batch, kLimit, 42).report;
  EXPECT_EQ(by_default.cv_evaluations, simplex.cv_evaluations);
  EXPECT_EQ(by_default.cv_error, simplex.cv_error);
  EXPECT_TRUE(by_default.optimum.cv_theta == simplex.optimum.cv_theta);
  EXPECT_TRUE(by_default.weights == simplex.weights);
  config.cv_search = CvSearch::kQuasiNewton;
  const UpdateReport bfgs = NpRepsUpdate(config, batch, kLimit, 42).report;
  EXPECT_LT(bfgs.cv_evaluations, simplex.cv_evaluations);
  EXPECT_LE(bfgs.cv_error, simplex.cv_error * (1.0 + 1e-6));
}

// warm_start = on changes nothing without a previous optimum (the first update of a run);
// with one, both searches start from it; warm_start = off ignores it.
TEST(NpRepsTest, WarmStartUsesThePreviousOptimaOnlyWhenOn) {
  const SampleBatch first = LinearBatch(3, 6, 15), second = LinearBatch(4, 6, 15);
  NpRepsConfig on = SmallConfig(), off = SmallConfig();
  on.warm_start = WarmStart::kOn;
  off.warm_start = WarmStart::kOff;
  const UpdateReport cold = NpRepsUpdate(off, first, kLimit, 5).report;
  const UpdateReport fresh = NpRepsUpdate(on, first, kLimit, 5).report;
  EXPECT_EQ(fresh.lambda, cold.lambda);
  EXPECT_EQ(fresh.cv_evaluations, cold.cv_evaluations);
  EXPECT_EQ(fresh.policy.evaluations, cold.policy.evaluations);
  EXPECT_TRUE(fresh.weights == cold.weights);
  EXPECT_TRUE(fresh.optimum.cv_theta == cold.optimum.cv_theta);
  EXPECT_TRUE(fresh.optimum.policy_theta == cold.optimum.policy_theta);
  ASSERT_EQ(cold.optimum.cv_theta.size(), 3);  // one state multiplier, the action's, lambda
  EXPECT_NEAR(cold.optimum.cv_theta[2], std::log(cold.lambda), 1e-12);
  EXPECT_EQ(cold.optimum.policy_theta.size(), 3);

  const UpdateReport next_cold = NpRepsUpdate(off, second, kLimit, 5).report;
  const UpdateReport ignored = NpRepsUpdate(off, second, kLimit, 5, cold.optimum).report;
  EXPECT_EQ(ignored.lambda, next_cold.lambda);
  EXPECT_EQ(ignored.cv_evaluations, next_cold.cv_evaluations);
  EXPECT_TRUE(ignored.weights == next_cold.weights);
  const UpdateReport warm = NpRepsUpdate(on, second, kLimit, 5, cold.optimum).report;
  EXPECT_LE(warm.cv_evaluations, 45);
  EXPECT_LE(warm.policy.evaluations, 45);
  EXPECT_NE(warm.lambda, next_cold.lambda);
  // A previous optimum of another search (another feature layout) is not used.
  SearchOptimum other = cold.optimum;
  other.cv_theta = Eigen::VectorXd::Zero(5);
  other.policy_theta = Eigen::VectorXd();
  const UpdateReport mismatched = NpRepsUpdate(on, second, kLimit, 5, other).report;
  EXPECT_EQ(mismatched.lambda, next_cold.lambda);
  EXPECT_EQ(mismatched.policy.evaluations, next_cold.policy.evaluations);
}

// Average reward per step of `policy` on the linear system, common random numbers per seed.
double AverageReward(const Policy& policy, const testing::LinearSystem& system, uint64_t seed) {
  Rng rng(seed);
  double total = 0.0;
  int steps = 0;
  for (int r = 0; r < 100; ++r) {
    Eigen::Vector2d s;
    s[0] = Normal(rng, 0.0, 0.5);
    s[1] = Normal(rng, 0.0, 0.5);
    std::vector<Rng> policy_noise{Rng(DeriveSeed(seed, static_cast<uint64_t>(r)))};
    for (int t = 0; t < 25; ++t, ++steps) {
      const double a = std::clamp(policy.Act(s.transpose(), policy_noise, true)(0, 0), -2.0, 2.0);
      total += -s.squaredNorm() - 0.01 * a * a;
      Eigen::Vector2d next = system.Mean(s, a);
      next[0] += Normal(rng, 0.0, system.noise_std);
      next[1] += Normal(rng, 0.0, system.noise_std);
      s = next;
    }
  }
  return total / steps;
}

TEST(NpRepsTest, OneUpdateImprovesOnTheExplorationPolicy) {
  const testing::LinearSystem system;
  const SampleBatch batch = LinearBatch(9, 12, 25, system);
  const UpdateResult result = NpRepsUpdate(SmallConfig(), batch, kLimit, 3);
  // The data were collected with N(0, 1) actions clipped to +-2.
  const GaussianInitialPolicy exploration(kLimit, 0.5);
  const double before = AverageReward(exploration, system, 11);
  const double after = AverageReward(*result.policy, system, 11);
  EXPECT_GT(after, before + 0.1) << "before " << before << ", after " << after;
  // Negative feedback on the velocity-like second state component.
  const Eigen::MatrixXd probe = (Eigen::MatrixXd(2, 2) << 0, 0.8, 0, -0.8).finished();
  const Eigen::MatrixXd mean = result.policy->Mean(probe);
  EXPECT_LT(mean(0, 0), mean(1, 0));
}

// policy = gp acts with the exact GP at the RFF search's hyper-parameters: it improves on the
// exploration policy as the RFF policy does, and its mean follows the RFF policy's closely.
TEST(NpRepsTest, GpPolicyOptionActsWithTheExactGp) {
  const testing::LinearSystem system;
  const SampleBatch batch = LinearBatch(9, 12, 25, system);
  NpRepsConfig config = SmallConfig();
  const UpdateResult rff = NpRepsUpdate(config, batch, kLimit, 3);
  config.policy = PolicyKind::kGp;
  const UpdateResult gp = NpRepsUpdate(config, batch, kLimit, 3);
  ASSERT_NE(dynamic_cast<const GpPolicy*>(gp.policy.get()), nullptr);
  EXPECT_EQ(gp.report.dual_value, rff.report.dual_value);
  EXPECT_EQ(gp.report.policy.noise_std, rff.report.policy.noise_std);
  const GaussianInitialPolicy exploration(kLimit, 0.5);
  EXPECT_GT(AverageReward(*gp.policy, system, 11), AverageReward(exploration, system, 11) + 0.1);
  const Eigen::MatrixXd gp_mean = gp.policy->Mean(batch.x), rff_mean = rff.policy->Mean(batch.x);
  EXPECT_LT((gp_mean - rff_mean).cwiseAbs().mean(), 0.1 * rff.report.policy.noise_std);
  EXPECT_GE(gp.policy->Variance(batch.x).minCoeff(),
            rff.report.policy.noise_std * rff.report.policy.noise_std * (1 - 1e-9));
  // The RFF update reports its distance from the GP; the GP update has none.
  EXPECT_GT(rff.report.gp_mean_gap, 0.0);
  EXPECT_LT(rff.report.gp_mean_gap, 0.1);
  EXPECT_NEAR(rff.report.gp_std_ratio, 1.0, 0.05);
  EXPECT_EQ(gp.report.gp_mean_gap, 0.0);
  EXPECT_EQ(gp.report.gp_std_ratio, 1.0);
}

// policy_prior = initial reaches the policy search: sigma_p is at most the initial policy's std,
// here set to half the free search's choice so that the cap binds.
TEST(NpRepsTest, PolicyPriorOptionCapsSigmaPAtTheInitialStd) {
  const testing::LinearSystem system;
  const SampleBatch batch = LinearBatch(9, 12, 25, system);
  NpRepsConfig config = SmallConfig();
  const UpdateReport free = NpRepsUpdate(config, batch, kLimit, 3).report;
  const double cap = 0.5 * free.policy.prior_std;
  config.initial_std_fraction = cap / kLimit.maxCoeff();
  EXPECT_EQ(NpRepsUpdate(config, batch, kLimit, 3).report.policy.prior_std,
            free.policy.prior_std);  // the initial std alone changes nothing in an update
  config.policy_prior = PolicyPrior::kInitial;
  const UpdateReport capped = NpRepsUpdate(config, batch, kLimit, 3).report;
  EXPECT_LE(capped.policy.prior_std, cap * (1 + 1e-12));
  EXPECT_GT(capped.policy.prior_std, 0.0);
  EXPECT_EQ(capped.dual_value, free.dual_value);  // only the policy stage sees the option
}

TEST(NpRepsTest, EvidenceOptionReachesThePolicyStage) {
  const SampleBatch batch = LinearBatch(10, 5, 12);
  NpRepsConfig config = SmallConfig();
  config.policy_target = PolicyTarget::kSampled;  // the evidence needs an exact target
  const UpdateReport heldout = NpRepsUpdate(config, batch, kLimit, 2).report;
  config.policy_fit = PolicyFitMethod::kEvidence;
  const UpdateReport evidence = NpRepsUpdate(config, batch, kLimit, 2).report;
  EXPECT_EQ(evidence.lambda, heldout.lambda);  // same CV and dual: the option acts later
  EXPECT_EQ(evidence.dual_value, heldout.dual_value);
  EXPECT_NE(evidence.policy.noise_std, heldout.policy.noise_std);
  EXPECT_GE(evidence.policy.noise_std, 1e-3 * 2.0);
}

TEST(NpRepsTest, PolicyTargetAndWeightScaleActOnThePolicyFitOnly) {
  SampleBatch batch = LinearBatch(12, 6, 15);
  // Draws before clipping: 3 more than what was executed, everywhere.
  batch.sampled_actions = batch.actions.array() + 3.0;
  NpRepsConfig config = SmallConfig();
  config.policy_target = PolicyTarget::kClipped;
  const UpdateResult clipped = NpRepsUpdate(config, batch, kLimit, 5);
  config.policy_target = PolicyTarget::kSampled;
  const UpdateResult sampled = NpRepsUpdate(config, batch, kLimit, 5);
  // The dual sees the clipped actions either way; the policy follows its target.
  EXPECT_EQ(sampled.report.dual_value, clipped.report.dual_value);
  EXPECT_GT(sampled.report.bellman_rank, 0);
  EXPECT_GE(sampled.report.bellman_effective_rank, 1.0);
  EXPECT_LE(sampled.report.bellman_effective_rank, sampled.report.bellman_rank);
  const double shift = (sampled.policy->Mean(batch.x) - clipped.policy->Mean(batch.x)).mean();
  EXPECT_NEAR(shift, 3.0, 0.3);
  // Largest weight 1 instead of mean 1: the same samples count n / max(w) times less, so the
  // posterior is wider.
  config.policy_weights = PolicyWeightScale::kMax;
  const UpdateResult max_one = NpRepsUpdate(config, batch, kLimit, 5);
  EXPECT_EQ(max_one.report.dual_value, sampled.report.dual_value);
  const auto& wide = dynamic_cast<const RffPolicy&>(*max_one.policy);
  const auto& narrow = dynamic_cast<const RffPolicy&>(*sampled.policy);
  const Eigen::VectorXd wide_extra =
      wide.Variance(batch.x).array() - std::pow(wide.fit().noise_std, 2);
  const Eigen::VectorXd narrow_extra =
      narrow.Variance(batch.x).array() - std::pow(narrow.fit().noise_std, 2);
  EXPECT_GT(wide_extra.mean(), narrow_extra.mean());
}

// Executed actions clipped at the limit: the censored fit reads those at the limit as "at or
// beyond", so its mean there lies further out than the fit that takes them as exact.
TEST(NpRepsTest, CensoredTargetReadsLimitActionsAsTailMass) {
  SampleBatch batch = LinearBatch(12, 6, 15);
  // Draws whose mean follows the state and leaves the limits of +-2 on both sides.
  const Eigen::VectorXd centred = batch.x.col(0).array() - batch.x.col(0).mean();
  const double spread = std::sqrt(centred.squaredNorm() / static_cast<double>(centred.size()));
  batch.sampled_actions = 3.0 / spread * centred + 0.5 * batch.actions;
  batch.actions = ClipActions(batch.sampled_actions, kLimit);
  const CensoredSides sides = CensoredSidesOf(batch.actions, kLimit);
  ASSERT_GT((sides != 0).count(), 10);
  NpRepsConfig config = SmallConfig();
  config.policy_target = PolicyTarget::kClipped;
  const UpdateResult clipped = NpRepsUpdate(config, batch, kLimit, 5);
  config.policy_target = PolicyTarget::kCensored;
  const UpdateResult censored = NpRepsUpdate(config, batch, kLimit, 5);
  EXPECT_EQ(censored.report.dual_value, clipped.report.dual_value);
  const Eigen::MatrixXd outward =
      sides.cast<double>().matrix().cwiseProduct(censored.policy->Mean(batch.x) -
                                                 clipped.policy->Mean(batch.x));
  double at_limit = 0.0;
  for (Eigen::Index i = 0; i < outward.rows(); ++i) at_limit += sides(i, 0) != 0 ? outward(i, 0) : 0;
  EXPECT_GT(at_limit / static_cast<double>((sides != 0).count()), 0.5);
  EXPECT_TRUE(std::isfinite(censored.report.gp_mean_gap));
  config.policy_fit = PolicyFitMethod::kEvidence;
  EXPECT_FALSE(config.Validate().empty());
  EXPECT_THROW(NpRepsUpdate(config, batch, kLimit, 5), std::invalid_argument);
}

// policy_step = bounded: the update's policy stays within epsilon of the policy that drew the
// newest roll-outs (here one as wide as the fit, its mean two stds away: KL = 2), the dual is
// untouched, and with the default the anchor is ignored.
TEST(NpRepsTest, BoundedStepKeepsThePolicyWithinEpsilonOfThePrevious) {
  SampleBatch batch = LinearBatch(12, 6, 15);
  NpRepsConfig config = SmallConfig();
  const UpdateResult unanchored = NpRepsUpdate(config, batch, kLimit, 5);
  batch.previous.x = batch.x.bottomRows(30);  // the last two roll-outs
  ASSERT_TRUE(unanchored.policy->Distribution(batch.previous.x, &batch.previous.mean,
                                              &batch.previous.std));
  batch.previous.mean += 2.0 * batch.previous.std;
  const UpdateResult free = NpRepsUpdate(config, batch, kLimit, 5);
  EXPECT_EQ(free.policy->Mean(batch.x), unanchored.policy->Mean(batch.x));
  EXPECT_EQ(free.report.policy_step.multiplier, 0.0);
  const double free_kl = MeanKlFrom(*free.policy, batch.previous);
  ASSERT_GT(free_kl, config.epsilon);
  config.policy_step = PolicyStep::kBounded;
  const UpdateResult bounded = NpRepsUpdate(config, batch, kLimit, 5);
  EXPECT_EQ(bounded.report.dual_value, free.report.dual_value);
  EXPECT_DOUBLE_EQ(bounded.report.policy_step.free_kl, free_kl);
  EXPECT_GT(bounded.report.policy_step.multiplier, 0.0);
  EXPECT_TRUE(bounded.report.policy_step.reached);
  const double kl = MeanKlFrom(*bounded.policy, batch.previous);
  EXPECT_LE(kl, config.epsilon);
  EXPECT_GE(kl, 0.9 * config.epsilon);
  EXPECT_TRUE(std::isfinite(bounded.report.gp_mean_gap));
}

TEST(NpRepsTest, StatesOnlyRepresenters) {
  NpRepsConfig config = SmallConfig();
  config.representers = RepresenterSet::kStates;
  const UpdateReport r = NpRepsUpdate(config, LinearBatch(4, 5, 12), kLimit, 1).report;
  EXPECT_EQ(r.m, r.n);
  EXPECT_LE(r.kl, 0.55);
}

TEST(NpRepsTest, BlockedFeaturesGetOneBandwidthPerBlock) {
  SampleBatch batch = LinearBatch(5, 5, 12);
  // Two "image" blocks: the state twice over, each block its own bandwidth.
  Eigen::MatrixXd x(batch.x.rows(), 4), x_next(batch.x.rows(), 4);
  x << batch.x, 3.0 * batch.x;
  x_next << batch.x_next, 3.0 * batch.x_next;
  batch.x = x;
  batch.x_next = x_next;
  batch.layout.block_sizes = {2, 2};
  const UpdateReport r = NpRepsUpdate(SmallConfig(), batch, kLimit, 1).report;
  ASSERT_EQ(r.state_kernel_lengths.size(), 2);
  EXPECT_NEAR(r.state_kernel_lengths[1], 3.0 * r.state_kernel_lengths[0],
              1e-9 * r.state_kernel_lengths[1]);
  EXPECT_EQ(r.embedding_state_lengths[0], r.embedding_state_lengths[1]);
  EXPECT_EQ(r.embedding_state_lengths[2], r.embedding_state_lengths[3]);
}

TEST(NpRepsTest, NonFiniteRewardNamesDualStage) {
  SampleBatch batch = LinearBatch(6, 3, 10);
  batch.rewards[4] = std::numeric_limits<double>::infinity();
  try {
    NpRepsUpdate(SmallConfig(), batch, kLimit, 1);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.dual");
    EXPECT_NE(std::string(error.what()).find("reward at transition 4"), std::string::npos);
  }
}

TEST(NpRepsTest, NonFiniteFeatureNamesKernelStage) {
  SampleBatch batch = LinearBatch(7, 3, 10);
  batch.x_next(9, 1) = std::nan("");
  try {
    NpRepsUpdate(SmallConfig(), batch, kLimit, 1);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.kernels");
    EXPECT_NE(std::string(error.what()).find("transition 9"), std::string::npos);
  }
}

TEST(NpRepsTest, InconsistentBatchIsInvalidArgument) {
  SampleBatch batch = LinearBatch(8, 3, 10);
  batch.rollout_id.pop_back();
  EXPECT_THROW(NpRepsUpdate(SmallConfig(), batch, kLimit, 1), std::invalid_argument);
  NpRepsConfig bad = SmallConfig();
  bad.epsilon = -1;
  EXPECT_THROW(NpRepsUpdate(bad, LinearBatch(8, 3, 10), kLimit, 1), std::invalid_argument);
}

TEST(NpRepsTest, ConfigValidatesAndNamesParse) {
  NpRepsConfig config;
  EXPECT_TRUE(config.Validate().empty());
  config.lambda_max = 1e-9;
  config.rff_features = 0;
  const std::vector<std::string> problems = config.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "rff_features = 0: must be >= 1");
  EXPECT_NE(problems[1].find("lambda_max"), std::string::npos);
  EXPECT_EQ(ParseHessianMode(ToString(HessianMode::kLimitedMemory)), HessianMode::kLimitedMemory);
  EXPECT_EQ(ParseRepresenterSet("states"), RepresenterSet::kStates);
  EXPECT_EQ(ParsePolicyFitMethod("evidence"), PolicyFitMethod::kEvidence);
  EXPECT_EQ(ParsePolicyFitMethod("ml"), std::nullopt);
  std::vector<std::string> keys;
  config.Visit([&](const lang::KeyDecl& key, auto&) { keys.push_back(key.name()); });
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "epsilon",        "initial_rollouts", "rollouts",      "keep",
                      "representers",   "state_bandwidth",  "state_kernel",  "cv_representers",
                      "cv_evaluations", "cv_search",        "lambda_min",    "lambda_max",
                      "ridge",          "hessian",          "rff_features",  "policy_fit",
                      "initial_std",    "noise_floor",      "policy_target", "policy_weights",
                      "policy_mean",    "policy_prior",     "policy",        "policy_step",
                      "warm_start"}));
  EXPECT_EQ(ParsePolicyTarget(ToString(PolicyTarget::kSampled)), PolicyTarget::kSampled);
  EXPECT_EQ(ParsePolicyWeightScale(ToString(PolicyWeightScale::kMax)), PolicyWeightScale::kMax);
  EXPECT_EQ(ParsePolicyTarget("unclipped"), std::nullopt);
  EXPECT_EQ(ParsePolicyTarget("censored"), PolicyTarget::kCensored);
  EXPECT_EQ(ParsePolicyMeanRange(ToString(PolicyMeanRange::kBounded)), PolicyMeanRange::kBounded);
  EXPECT_EQ(ParsePolicyMeanRange(ToString(PolicyMeanRange::kFree)), PolicyMeanRange::kFree);
  EXPECT_EQ(ParsePolicyMeanRange("clipped"), std::nullopt);
  EXPECT_EQ(ParsePolicyKind(ToString(PolicyKind::kGp)), PolicyKind::kGp);
  EXPECT_EQ(ParsePolicyKind(ToString(PolicyKind::kRff)), PolicyKind::kRff);
  EXPECT_EQ(ParsePolicyKind("exact"), std::nullopt);
  EXPECT_EQ(ParsePolicyPrior(ToString(PolicyPrior::kInitial)), PolicyPrior::kInitial);
  EXPECT_EQ(ParsePolicyPrior(ToString(PolicyPrior::kFree)), PolicyPrior::kFree);
  EXPECT_EQ(ParsePolicyPrior("capped"), std::nullopt);
  EXPECT_EQ(ParsePolicyStep(ToString(PolicyStep::kBounded)), PolicyStep::kBounded);
  EXPECT_EQ(ParsePolicyStep(ToString(PolicyStep::kFree)), PolicyStep::kFree);
  EXPECT_EQ(ParsePolicyStep("kl"), std::nullopt);
  EXPECT_EQ(NpRepsConfig{}.policy_step, PolicyStep::kFree);
  EXPECT_EQ(ParseWarmStart(ToString(WarmStart::kOn)), WarmStart::kOn);
  EXPECT_EQ(ParseWarmStart(ToString(WarmStart::kOff)), WarmStart::kOff);
  EXPECT_EQ(ParseWarmStart("true"), std::nullopt);
  EXPECT_EQ(NpRepsConfig{}.warm_start, WarmStart::kOn);
  EXPECT_EQ(ParseCvSearch(ToString(CvSearch::kQuasiNewton)), CvSearch::kQuasiNewton);
  EXPECT_EQ(ParseCvSearch("nelder_mead"), CvSearch::kNelderMead);
  EXPECT_EQ(ParseCvSearch("bfgs"), std::nullopt);
  EXPECT_EQ(ParseStateKernelRule(ToString(StateKernelRule::kBellmanCv)),
            StateKernelRule::kBellmanCv);
  EXPECT_EQ(ParseStateKernelRule("median"), StateKernelRule::kMedian);
  EXPECT_EQ(ParseStateKernelRule("msbe"), std::nullopt);
  EXPECT_EQ(NpRepsConfig{}.state_kernel, StateKernelRule::kMedian);
}

}  // namespace
}  // namespace srl::runtime::learn
