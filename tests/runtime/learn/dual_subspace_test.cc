// The dual in a subspace of alpha (runtime/learn/dual_subspace.h): the basis against a dense
// SVD, the restricted solve against the solve in all m variables, the gap bound, the basis
// extension, and the slack KL bound at eta's lower bound.
#include "runtime/learn/dual_subspace.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "runtime/learn/dual.h"
#include "runtime/learn/npreps.h"
#include "tests/runtime/learn/reference_dual.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

Eigen::MatrixXd RandomMatrix(uint64_t seed, int rows, int cols) {
  Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = Normal(rng, 0.0, 1.0);
  return m;
}

// A kernel dual of a real update: n = 300 transitions, m = 310 representers.
const DualProblem& KernelDual() {
  static const DualProblem problem = [] {
    const SampleBatch batch = testing::LinearBatch(5, 10, 30);
    NpRepsConfig config;
    config.cv_evaluations = 60;
    config.rff_features = 60;
    const UpdateReport report =
        NpRepsUpdate(config, batch, Eigen::VectorXd::Constant(1, 2.0), 3).report;
    return testing::KernelDualOf(batch, report);
  }();
  return problem;
}

TEST(RowSpaceBasisTest, OrthonormalAndMatchesDenseSvd) {
  const Eigen::MatrixXd& d = KernelDual().bellman;
  const internal::RowSpaceBasis basis = internal::ComputeRowSpaceBasis(d, 1e-6, 32, 0);
  const Eigen::Index r = basis.v.cols();
  ASSERT_GT(r, 1);
  ASSERT_LT(r, d.cols());
  EXPECT_LT((basis.v.transpose() * basis.v - Eigen::MatrixXd::Identity(r, r)).norm(), 1e-10);
  EXPECT_LT((d * basis.v - basis.dv).norm(), 1e-10 * d.norm());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(d);
  const Eigen::VectorXd& exact = svd.singularValues();
  // The kept spectrum is the leading one, and nothing above the cut was dropped.
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(r, 20); ++k) {
    EXPECT_NEAR(basis.singular_values[k], exact[k], 1e-8 * exact[0]) << "k = " << k;
  }
  EXPECT_LE(exact[r + 2], 2e-6 * exact[0]);
  EXPECT_GE(exact[std::max<Eigen::Index>(r - 3, 0)], 0.5e-6 * exact[0]);
}

TEST(RowSpaceBasisTest, FindsTheRankOfALowRankMatrix) {
  const Eigen::MatrixXd d = RandomMatrix(1, 200, 12) * RandomMatrix(2, 12, 230);
  const internal::RowSpaceBasis basis = internal::ComputeRowSpaceBasis(d, 1e-9, 8, 0);
  EXPECT_EQ(basis.v.cols(), 12);
  // D lies in the span: D (I - V V^T) = 0.
  EXPECT_LT((d - d * basis.v * basis.v.transpose()).norm(), 1e-9 * d.norm());
}

TEST(RowSpaceBasisTest, ExtensionAddsOnlyNewDirections) {
  const Eigen::MatrixXd d = RandomMatrix(3, 40, 50);
  internal::RowSpaceBasis basis = internal::ComputeRowSpaceBasis(d, 0.5, 4, 0);
  const Eigen::Index r = basis.v.cols();
  EXPECT_FALSE(internal::ExtendRowSpaceBasis(d, basis.v.col(0), basis));
  const Eigen::VectorXd fresh = RandomMatrix(4, 50, 1);
  ASSERT_TRUE(internal::ExtendRowSpaceBasis(d, fresh, basis));
  EXPECT_EQ(basis.v.cols(), r + 1);
  EXPECT_LT((basis.v.transpose() * basis.v - Eigen::MatrixXd::Identity(r + 1, r + 1)).norm(),
            1e-12);
  EXPECT_LT((d * basis.v.col(r) - basis.dv.col(r)).norm(), 1e-12 * d.norm());
}

TEST(DualSubspaceTest, AgreesWithTheSolveInAllVariables) {
  const DualProblem& problem = KernelDual();
  DualSolverOptions all;
  all.subspace_tolerance = 0.0;
  const DualSolution full = SolveDual(problem, all);
  const DualSolution sub = SolveDual(problem);
  EXPECT_EQ(full.subspace_rank, problem.bellman.cols());
  EXPECT_LT(sub.subspace_rank, problem.bellman.cols());
  EXPECT_LT(sub.max_stationarity_violation, 1e-3) << ToString(sub.status);
  EXPECT_NEAR(sub.dual_value, full.dual_value, 1e-6 * std::abs(full.dual_value));
  // The restriction can only lose, and by no more than its bound (plus solver tolerance).
  EXPECT_GE(sub.dual_value, full.dual_value - 1e-7 * std::abs(full.dual_value));
  EXPECT_LE(sub.dual_value - full.dual_value,
            sub.subspace_gap_bound + 1e-7 * std::abs(full.dual_value));
  EXPECT_NEAR(sub.eta, full.eta, 1e-4 * full.eta);
  EXPECT_NEAR(sub.kl, full.kl, 1e-4);
  const testing::ReferenceSolution reference = testing::SolveReference(problem);
  EXPECT_NEAR(sub.dual_value, reference.value, 1e-6 * std::abs(reference.value));
}

TEST(DualSubspaceTest, CoarseBasisGrowsUntilTheBoundHolds) {
  const DualProblem& problem = KernelDual();
  DualSolverOptions coarse;
  coarse.subspace_tolerance = 1e-2;
  coarse.subspace_width = 8;
  coarse.subspace_extensions = 200;
  const int start_rank = static_cast<int>(
      internal::ComputeRowSpaceBasis(problem.bellman, 1e-2, 8, 0).v.cols());
  const DualSolution s = SolveDual(problem, coarse);
  DualSolverOptions all;
  all.subspace_tolerance = 0.0;
  const DualSolution full = SolveDual(problem, all);
  EXPECT_GT(s.subspace_rank, start_rank);
  EXPECT_NEAR(s.dual_value, full.dual_value, 1e-6 * std::abs(full.dual_value));
  EXPECT_LT(s.max_stationarity_violation, 1e-3) << ToString(s.status);
}

// D with full row rank (n < m): the values can absorb any rewards, so the KL bound cannot
// bind; the optimum is eta's lower bound, a valid answer that is reported, not raised. At the
// lowest bound g is nearly a max; the bound rises by tens until the solve is stationary.
TEST(DualSubspaceTest, SlackKlBoundIsAcceptedAtEtasLowerBound) {
  for (double ridge : {1e-6, 1e-4, 1e-3, 1e-2}) {
    DualProblem problem;
    problem.bellman = 0.3 * RandomMatrix(7, 30, 60);
    problem.rewards = RandomMatrix(8, 30, 1);
    problem.epsilon = 0.5;
    problem.ridge = ridge;
    const DualSolverOptions options;
    const DualSolution s = SolveDual(problem, options);
    const double std_r = std::sqrt((problem.rewards.array() - problem.rewards.mean()).square().sum() /
                                   (problem.rewards.size() - 1));
    EXPECT_TRUE(s.status.kl_slack) << ToString(s.status) << ", ridge " << ridge;
    EXPECT_LT(s.kl, problem.epsilon) << "ridge " << ridge;
    // eta sits at one of the bounds 1e-4, 1e-3, 1e-2 or 1e-1 times std(r).
    const double decade = std::log10(s.eta / (options.eta_min_relative * std_r));
    EXPECT_NEAR(decade, std::round(decade), 1e-6) << "ridge " << ridge;
    EXPECT_LE(s.eta, options.eta_min_relative_max * std_r * (1 + 1e-9)) << "ridge " << ridge;
    EXPECT_NE(ToString(s.status).find("+kl_slack"), std::string::npos) << ToString(s.status);
    EXPECT_LT(s.max_stationarity_violation, 1e-3) << "ridge " << ridge;
    // A larger eta is worse: g increases along eta (dg/deta = epsilon - KL > 0).
    const DualEvaluation here = EvaluateDual(problem, s.eta, s.alpha, false);
    const DualEvaluation above = EvaluateDual(problem, 2.0 * s.eta, s.alpha, false);
    EXPECT_GT(above.value, here.value) << "ridge " << ridge;
  }
}

TEST(DualSubspaceTest, SolveIsDeterministic) {
  const DualProblem& problem = KernelDual();
  const DualSolution a = SolveDual(problem), b = SolveDual(problem);
  EXPECT_EQ(a.dual_value, b.dual_value);
  EXPECT_TRUE(a.alpha == b.alpha);
  EXPECT_TRUE(a.p == b.p);
}

}  // namespace
}  // namespace srl::runtime::learn
