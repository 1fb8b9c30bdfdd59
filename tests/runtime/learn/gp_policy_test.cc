#include "runtime/learn/gp_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "runtime/core/random.h"

namespace srl::runtime::learn {
namespace {

// 50 samples of a = 2 sin(x) + noise on [-2, 2], unit weights.
GpPolicy MakePolicy(bool bound_mean) {
  Rng rng(8);
  Eigen::MatrixXd x(50, 1), a(50, 1);
  for (int i = 0; i < 50; ++i) {
    x(i, 0) = UniformReal(rng, -2.0, 2.0);
    a(i, 0) = 2.0 * std::sin(x(i, 0)) + Normal(rng, 0.0, 0.1);
  }
  WeightedGp gp(x, a, Eigen::VectorXd::Ones(50), Eigen::VectorXd::Constant(1, 0.7), 2.0, 0.1);
  return GpPolicy(std::move(gp), 1, 1, Eigen::VectorXd::Constant(1, 1.5), bound_mean);
}

TEST(GpPolicyTest, ActsWithTheGpsPredictiveMoments) {
  const GpPolicy policy = MakePolicy(false);
  const Eigen::MatrixXd state = Eigen::MatrixXd::Constant(1, 1, 0.4);
  const double mean = policy.Mean(state)(0, 0), var = policy.Variance(state)[0];
  EXPECT_NEAR(mean, 2.0 * std::sin(0.4), 0.1);
  EXPECT_GT(var, 0.01 * 0.999);  // at least sigma_n^2
  EXPECT_LT(var, 0.02);          // and little more inside the data
  // Far from the data: the prior, mean 0 and variance sigma_p^2 + sigma_n^2.
  const Eigen::MatrixXd far = Eigen::MatrixXd::Constant(1, 1, 40.0);
  EXPECT_NEAR(policy.Mean(far)(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(policy.Variance(far)[0], 4.0 + 0.01, 1e-9);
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
  Eigen::MatrixXd m, s;
  ASSERT_TRUE(policy.Distribution(state, &m, &s));
  EXPECT_EQ(m(0, 0), mean);
  EXPECT_DOUBLE_EQ(s(0, 0), std::sqrt(var));
  std::vector<Rng> none;
  EXPECT_EQ(policy.Act(state, none, false)(0, 0), mean);
  EXPECT_THROW(policy.Act(state, none, true), std::invalid_argument);
  EXPECT_THROW(policy.Mean(Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
}

TEST(GpPolicyTest, BoundedMeanIsClippedToTheLimit) {
  const GpPolicy free = MakePolicy(false), bounded = MakePolicy(true);
  const Eigen::MatrixXd peak = Eigen::MatrixXd::Constant(1, 1, 1.57);  // 2 sin = 2 > 1.5
  ASSERT_GT(free.Mean(peak)(0, 0), 1.8);
  EXPECT_EQ(bounded.Mean(peak)(0, 0), 1.5);
  EXPECT_EQ(bounded.Variance(peak)[0], free.Variance(peak)[0]);
}

}  // namespace
}  // namespace srl::runtime::learn
