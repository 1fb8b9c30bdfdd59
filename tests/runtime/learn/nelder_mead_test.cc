#include "runtime/learn/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace srl::runtime::learn {
namespace {

TEST(NelderMeadTest, MinimisesRosenbrock) {
  auto rosenbrock = [](const Eigen::VectorXd& x) {
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  NelderMeadOptions options;
  options.max_evaluations = 2000;
  options.value_tolerance = 1e-14;
  options.point_tolerance = 1e-8;
  const NelderMeadResult r = MinimiseNelderMead(rosenbrock, Eigen::Vector2d(-1.2, 1.0), options);
  EXPECT_NEAR(r.point[0], 1.0, 1e-4);
  EXPECT_NEAR(r.point[1], 1.0, 1e-4);
  EXPECT_LE(r.evaluations, 2000);
}

TEST(NelderMeadTest, RespectsEvaluationBudget) {
  int calls = 0;
  auto bowl = [&](const Eigen::VectorXd& x) {
    ++calls;
    return x.squaredNorm();
  };
  NelderMeadOptions options;
  options.max_evaluations = 37;
  options.value_tolerance = 0.0;
  options.point_tolerance = 0.0;
  const NelderMeadResult r = MinimiseNelderMead(bowl, Eigen::Vector3d(1, 2, 3), options);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_LE(r.evaluations, 37);
  EXPECT_LT(r.value, 14.0);
}

TEST(NelderMeadTest, TreatsNonFiniteAsInfinity) {
  auto guarded = [](const Eigen::VectorXd& x) {
    return x[0] < 0 ? std::numeric_limits<double>::quiet_NaN() : (x[0] - 1) * (x[0] - 1);
  };
  const NelderMeadResult r = MinimiseNelderMead(guarded, Eigen::VectorXd::Constant(1, 0.2));
  EXPECT_NEAR(r.point[0], 1.0, 1e-2);
}

}  // namespace
}  // namespace srl::runtime::learn
