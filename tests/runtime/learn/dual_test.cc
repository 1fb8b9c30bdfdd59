#include "runtime/learn/dual.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runtime/core/errors.h"
#include "tests/runtime/learn/reference_dual.h"

namespace srl::runtime::learn {
namespace {

using testing::RandomDual;
using testing::ReferenceSolution;
using testing::SolveReference;

Eigen::VectorXd Point(const DualProblem& problem, uint64_t seed, double eta) {
  Rng rng(seed);
  Eigen::VectorXd z(1 + problem.bellman.cols());
  z[0] = eta;
  for (Eigen::Index j = 1; j < z.size(); ++j) z[j] = Normal(rng, 0.0, 0.5);
  return z;
}

TEST(DualTest, GradientMatchesCentralDifferences) {
  const DualProblem problem = RandomDual(1, 30, 8);
  const Eigen::VectorXd z = Point(problem, 2, 0.8);
  const DualEvaluation at = EvaluateDual(problem, z[0], z.tail(8), false);
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    const double h = 1e-5 * std::max(1.0, std::abs(z[k]));
    Eigen::VectorXd plus = z, minus = z;
    plus[k] += h;
    minus[k] -= h;
    const double fd = (EvaluateDual(problem, plus[0], plus.tail(8), false).value -
                       EvaluateDual(problem, minus[0], minus.tail(8), false).value) /
                      (2 * h);
    EXPECT_LT(std::abs(fd - at.gradient[k]), 1e-5 * std::max(1.0, std::abs(fd))) << "k = " << k;
  }
}

TEST(DualTest, EtaDerivativeIsEpsilonMinusKl) {
  const DualProblem problem = RandomDual(3, 25, 5);
  const Eigen::VectorXd z = Point(problem, 4, 0.6);
  const DualEvaluation at = EvaluateDual(problem, z[0], z.tail(5), false);
  EXPECT_NEAR(at.gradient[0], problem.epsilon - at.kl, 1e-12);
}

TEST(DualTest, HessianMatchesCentralDifferencesOfGradient) {
  const DualProblem problem = RandomDual(5, 30, 8);
  const Eigen::VectorXd z = Point(problem, 6, 0.8);
  const DualEvaluation at = EvaluateDual(problem, z[0], z.tail(8), true);
  const double scale = at.hessian.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    const double h = 1e-5 * std::max(1.0, std::abs(z[k]));
    Eigen::VectorXd plus = z, minus = z;
    plus[k] += h;
    minus[k] -= h;
    const Eigen::VectorXd fd = (EvaluateDual(problem, plus[0], plus.tail(8), false).gradient -
                                EvaluateDual(problem, minus[0], minus.tail(8), false).gradient) /
                               (2 * h);
    EXPECT_LT((fd - at.hessian.col(k)).lpNorm<Eigen::Infinity>(), 1e-5 * scale) << "k = " << k;
  }
  EXPECT_LT((at.hessian - at.hessian.transpose()).norm(), 1e-14 * scale);
}

TEST(DualTest, StableForHugeBellmanErrors) {
  DualProblem problem = RandomDual(7, 20, 4, 1e4);
  const DualEvaluation at = EvaluateDual(problem, 1e-3, Eigen::VectorXd::Zero(4), true);
  EXPECT_TRUE(std::isfinite(at.value));
  EXPECT_TRUE(at.gradient.allFinite());
  EXPECT_TRUE(at.hessian.allFinite());
  EXPECT_NEAR(at.p.sum(), 1.0, 1e-12);
}

TEST(DualTest, BisectionHitsKlBound) {
  const DualProblem problem = RandomDual(8, 50, 3);
  const double eta = SolveEtaForKl(problem.rewards, 0.5, 1e-8, 1e8);
  EXPECT_NEAR(KlFromUniform(SoftmaxWeights(problem.rewards, eta)), 0.5, 1e-9);
  // Equal rewards: KL is 0 for every eta, the minimiser is the lower bound.
  EXPECT_EQ(SolveEtaForKl(Eigen::VectorXd::Constant(10, 3.0), 0.5, 1e-8, 1e8), 1e-8);
}

TEST(DualTest, IpoptAgreesWithReferenceSolver) {
  for (uint64_t seed = 10; seed < 16; ++seed) {
    const DualProblem problem = RandomDual(seed, 60, 12, 1.0 + static_cast<double>(seed - 10));
    const DualSolution ipopt = SolveDual(problem);
    const testing::ReferenceSolution reference = SolveReference(problem);
    EXPECT_NEAR(ipopt.dual_value, reference.value, 1e-6 * std::abs(reference.value))
        << "seed " << seed;
    EXPECT_LT(ipopt.max_stationarity_violation, 1e-3) << "seed " << seed;
    EXPECT_NEAR(ipopt.eta, reference.eta, 1e-3 * reference.eta) << "seed " << seed;
  }
}

TEST(DualTest, SolutionMeetsKlBoundAndFeatureMatching) {
  const DualProblem problem = RandomDual(20, 80, 10, 5.0);
  const DualSolution s = SolveDual(problem);
  EXPECT_EQ(ToString(s.status), "Solve_Succeeded");
  EXPECT_EQ(s.status.fallback, DualFallback::kNotUsed);
  EXPECT_GT(s.solver_iterations, 0);
  EXPECT_LE(s.kl, 1.1 * problem.epsilon);
  EXPECT_NEAR(s.kl, problem.epsilon, 1e-3 * problem.epsilon);
  const Eigen::VectorXd dbar = problem.bellman.transpose() * s.p;
  EXPECT_LT(dbar.lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LT(s.max_feature_violation, 1e-3);
  EXPECT_NEAR(s.weights.mean(), 1.0, 1e-12);
  EXPECT_NEAR(s.ess, 1.0 / s.p.squaredNorm(), 1e-9);
  EXPECT_GT(s.ess, 1.0);
  EXPECT_LT(s.ess, 80.0);
}

TEST(DualTest, LimitedMemoryReachesSameValue) {
  const DualProblem problem = RandomDual(21, 80, 10, 2.0);
  const DualSolution exact = SolveDual(problem);
  DualSolverOptions options;
  options.hessian = HessianMode::kLimitedMemory;
  const DualSolution lbfgs = SolveDual(problem, options);
  EXPECT_NEAR(lbfgs.dual_value, exact.dual_value, 1e-6 * std::abs(exact.dual_value));
  EXPECT_LT(lbfgs.max_stationarity_violation, 1e-3);
}

TEST(DualTest, RewardScaleOnlyScalesEtaAndAlpha) {
  const DualProblem problem = RandomDual(22, 60, 6, 1.0);
  DualProblem big = problem;
  big.rewards *= 1000.0;
  big.ridge = problem.ridge / 1000.0;  // rho ||alpha||^2 scales like the rewards
  const DualSolution a = SolveDual(problem), b = SolveDual(big);
  EXPECT_NEAR(b.eta, 1000.0 * a.eta, 1e-4 * b.eta);
  EXPECT_LT((a.p - b.p).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_NEAR(b.dual_value, 1000.0 * a.dual_value, 1e-6 * std::abs(b.dual_value));
}

TEST(DualTest, IpoptFailureIsNumericalErrorWithStatus) {
  const DualProblem problem = RandomDual(23, 60, 10, 3.0);
  DualSolverOptions options;
  options.max_iterations = 1;
  options.fallback_iterations = 0;
  try {
    SolveDual(problem, options);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.dual");
    EXPECT_NE(std::string(error.what()).find("Maximum_Iterations_Exceeded"), std::string::npos)
        << error.what();
  }
}

TEST(DualTest, FallbackFinishesWhatIpoptStopped) {
  const DualProblem problem = RandomDual(23, 60, 10, 3.0);
  DualSolverOptions options;
  options.max_iterations = 1;
  const DualSolution s = SolveDual(problem, options);
  EXPECT_EQ(s.status.ipopt, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(s.status.fallback, DualFallback::kConverged);
  EXPECT_EQ(ToString(s.status), "Maximum_Iterations_Exceeded+newton_converged");
  EXPECT_LT(s.max_stationarity_violation, 1e-3);
  const ReferenceSolution reference = SolveReference(problem);
  EXPECT_NEAR(s.dual_value, reference.value, 1e-6 * std::abs(reference.value));
}

TEST(DualTest, FallbackThatDoesNotConvergeIsNumericalError) {
  const DualProblem problem = RandomDual(23, 60, 10, 3.0);
  DualSolverOptions options;
  options.max_iterations = 1;
  options.fallback_iterations = 1;
  try {
    SolveDual(problem, options);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.dual");
    const std::string what = error.what();
    EXPECT_EQ(what.rfind("learn.dual: Ipopt returned Maximum_Iterations_Exceeded after ", 0), 0u) << what;
    EXPECT_NE(what.find("the solution fails the acceptance test"), std::string::npos) << what;
  }
}

// A converged solve whose result fails the acceptance test is a failed dual like any other:
// it is raised, not returned (here the test asks for exact stationarity).
TEST(DualTest, ConvergedSolveThatFailsTheAcceptanceTestIsNumericalError) {
  const DualProblem problem = RandomDual(20, 80, 10, 5.0);
  DualSolverOptions options;
  options.feature_tolerance = 0.0;
  try {
    SolveDual(problem, options);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.dual");
    const std::string what = error.what();
    EXPECT_EQ(what.rfind("learn.dual: Ipopt returned Solve_Succeeded after ", 0), 0u) << what;
    EXPECT_NE(what.find("the solution fails the acceptance test"), std::string::npos) << what;
  }
}

TEST(DualTest, StatusTextNamesIpoptThenTheFallbackThenTheSlackBound) {
  DualStatus status;
  status.ipopt = "Solve_Succeeded";
  EXPECT_EQ(ToString(status), "Solve_Succeeded");
  status.kl_slack = true;
  EXPECT_EQ(ToString(status), "Solve_Succeeded+kl_slack");
  status.ipopt = "Maximum_Iterations_Exceeded";
  status.fallback = DualFallback::kConverged;
  EXPECT_EQ(ToString(status), "Maximum_Iterations_Exceeded+newton_converged+kl_slack");
  status.kl_slack = false;
  status.fallback = DualFallback::kStalled;
  EXPECT_EQ(ToString(status), "Maximum_Iterations_Exceeded+newton_stalled");
  status.fallback = DualFallback::kStopped;
  EXPECT_EQ(ToString(status), "Maximum_Iterations_Exceeded+newton_stopped");
}

// Rows d_i that all lean one way: 0 is outside their convex hull, g falls without bound along
// -e_0 but for the ridge, and the optimum lies far out (docs/algorithms.md 2.9). Newton's
// steps overshoot by orders of magnitude there.
DualProblem OneSidedDual(uint64_t seed, int n, int m) {
  DualProblem problem = RandomDual(seed, n, m, 1.0);
  problem.bellman.col(0).array() = problem.bellman.col(0).array().abs() + 0.05;
  return problem;
}

TEST(DualTest, OneSidedFeaturesReachTheRidgedOptimum) {
  const DualProblem problem = OneSidedDual(31, 200, 20);
  const DualSolution s = SolveDual(problem);
  const ReferenceSolution reference = SolveReference(problem);
  EXPECT_NEAR(s.dual_value, reference.value, 1e-6 * std::abs(reference.value));
  EXPECT_LT(s.max_stationarity_violation, 1e-3);
  // At the optimum D^T p = -rho alpha: the features match only up to the ridge's pull.
  EXPECT_GT(s.max_feature_violation, s.max_stationarity_violation);
  EXPECT_GT(s.alpha.lpNorm<Eigen::Infinity>(), 1e3);
}

TEST(DualTest, DampedNewtonAloneAgreesWithIpopt) {
  for (uint64_t seed : {41u, 42u, 43u}) {
    const DualProblem problem = RandomDual(seed, 80, 12, 2.0);
    const DualSolution ipopt = SolveDual(problem);
    DualSolverOptions options;
    options.max_iterations = 0;  // Ipopt returns its start point: the fall-back does the work
    const DualSolution newton = SolveDual(problem, options);
    EXPECT_NE(newton.status.fallback, DualFallback::kNotUsed) << "seed " << seed;
    EXPECT_NEAR(newton.dual_value, ipopt.dual_value, 1e-6 * std::abs(ipopt.dual_value))
        << "seed " << seed;
    EXPECT_NEAR(newton.eta, ipopt.eta, 1e-4 * ipopt.eta) << "seed " << seed;
  }
}

TEST(DualTest, NonFiniteRewardIsNumericalError) {
  DualProblem problem = RandomDual(24, 20, 4);
  problem.rewards[7] = std::nan("");
  try {
    SolveDual(problem);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.dual");
    EXPECT_NE(std::string(error.what()).find("transition 7"), std::string::npos);
  }
}

TEST(DualTest, DeterministicSolution) {
  const DualProblem problem = RandomDual(25, 50, 8, 2.0);
  const DualSolution a = SolveDual(problem), b = SolveDual(problem);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_TRUE(a.alpha == b.alpha);
  EXPECT_TRUE(a.p == b.p);
}

}  // namespace
}  // namespace srl::runtime::learn
