#include "runtime/run/policy_diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/learn/rff_policy.h"

namespace srl::runtime {
namespace {

TEST(PolicyDiagnosticsTest, StdLimitHitsAndKlOfAKnownPolicy) {
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 30.0);
  const learn::GaussianInitialPolicy policy(limit, 0.5);  // N(0, 15^2) everywhere
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 3);
  Eigen::MatrixXd sampled(4, 1);
  sampled << -31.0, 30.0, 29.9, 0.0;
  // The previous policy was N(15, 15^2): KL = 1/2 at every state.
  const learn::PolicyAnchor previous{x, Eigen::MatrixXd::Constant(4, 1, 15.0),
                                     Eigen::MatrixXd::Constant(4, 1, 15.0)};
  const PolicyDiagnostics d = DiagnosePolicy(policy, x, sampled, limit, previous);
  EXPECT_EQ(d.std_mean, 15.0);
  EXPECT_EQ(d.std_min, 15.0);
  EXPECT_EQ(d.std_max, 15.0);
  EXPECT_EQ(d.at_limit, 0.5);  // -31 and 30 are at or past the limit
  EXPECT_DOUBLE_EQ(d.kl_from_previous, 0.5);
  // Without the previous policy's distribution the KL is unknown, not 0.
  const PolicyDiagnostics unknown =
      DiagnosePolicy(policy, x, sampled, limit, learn::PolicyAnchor{});
  EXPECT_TRUE(std::isnan(unknown.kl_from_previous));
}

}  // namespace
}  // namespace srl::runtime
