#include "runtime/run/run_setup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lang/frontend.h"
#include "runtime/learn/kernels.h"

namespace srl::runtime {
namespace {

RunSetup SetupOf(std::vector<std::string> overrides) {
  lang::SourceSet sources;
  lang::DiagnosticSink sink;
  auto experiment =
      lang::LoadExperiment("experiments/tiny/pendulum_state.srl", overrides, sources, sink);
  EXPECT_TRUE(experiment) << lang::RenderAll(sink);
  return BuildRunSetup(experiment->runs.front());
}

TEST(RunSetupTest, PeriodicAngleKernelSharesOneBandwidthBetweenCosAndSin) {
  EXPECT_FALSE(SetupOf({}).layout.is_blocked());  // separate: one bandwidth per dimension
  const RunSetup periodic = SetupOf({"state.angle_kernel=periodic"});
  ASSERT_EQ(periodic.layout.block_sizes, (std::vector<int>{2, 1}));
  const Eigen::VectorXd lengths =
      learn::ExpandGroupLengths(periodic.layout, 3, Eigen::Vector2d(0.7, 2.5));
  EXPECT_EQ(lengths, Eigen::Vector3d(0.7, 0.7, 2.5));
  // With one bandwidth l on (cos, sin), the Gaussian kernel is the periodic kernel
  // exp(-2 sin^2((theta - theta') / 2) / l^2) in theta, whatever the number of turns.
  Eigen::MatrixXd x(1, 3), y(1, 3);
  const double theta = 0.3, other = -2.9 + 4.0 * std::numbers::pi;
  x << std::cos(theta), std::sin(theta), 1.0;
  y << std::cos(other), std::sin(other), 1.0;
  const double k = learn::GaussianKernel(x, y, lengths)(0, 0);
  const double s = std::sin(0.5 * (theta - other));
  EXPECT_NEAR(k, std::exp(-2.0 * s * s / (0.7 * 0.7)), 1e-12);
}

}  // namespace
}  // namespace srl::runtime
