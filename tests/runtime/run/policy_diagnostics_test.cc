#include "runtime/run/policy_diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/learn/rff_policy.h"

namespace srl::runtime {
namespace {

Eigen::MatrixXd Column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

TEST(PolicyDiagnosticsTest, GaussianKlMatchesClosedForms) {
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

TEST(PolicyDiagnosticsTest, StdLimitHitsAndKlOfAKnownPolicy) {
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 30.0);
  const learn::GaussianInitialPolicy policy(limit, 0.5);  // N(0, 15^2) everywhere
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 3);
  const Eigen::MatrixXd sampled = Column({-31.0, 30.0, 29.9, 0.0});
  // The previous policy was N(15, 15^2): KL = 1/2 at every state.
  const Eigen::MatrixXd previous_mean = Eigen::MatrixXd::Constant(4, 1, 15.0);
  const Eigen::MatrixXd previous_std = Eigen::MatrixXd::Constant(4, 1, 15.0);
  const PolicyDiagnostics d =
      DiagnosePolicy(policy, x, sampled, limit, x, previous_mean, previous_std);
  EXPECT_EQ(d.std_mean, 15.0);
  EXPECT_EQ(d.std_min, 15.0);
  EXPECT_EQ(d.std_max, 15.0);
  EXPECT_EQ(d.at_limit, 0.5);  // -31 and 30 are at or past the limit
  EXPECT_DOUBLE_EQ(d.kl_from_previous, 0.5);
  // Without the previous policy's distribution the KL is unknown, not 0.
  const PolicyDiagnostics unknown = DiagnosePolicy(policy, x, sampled, limit,
                                                   Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 1),
                                                   Eigen::MatrixXd(0, 1));
  EXPECT_TRUE(std::isnan(unknown.kl_from_previous));
}

}  // namespace
}  // namespace srl::runtime
