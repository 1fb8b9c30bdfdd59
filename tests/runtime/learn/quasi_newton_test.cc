#include "runtime/learn/quasi_newton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace srl::runtime::learn {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  const double a = x[1] - x[0] * x[0], b = 1.0 - x[0];
  (*g)[0] = -400.0 * a * x[0] - 2.0 * b;
  (*g)[1] = 200.0 * a;
  return 100.0 * a * a + b * b;
}

TEST(QuasiNewtonTest, MinimisesRosenbrock) {
  QuasiNewtonOptions options;
  options.max_evaluations = 500;
  options.gradient_tolerance = 1e-10;
  options.value_tolerance = 0.0;
  const QuasiNewtonResult r =
      MinimiseQuasiNewton(Rosenbrock, Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(-kInf, -kInf),
                          Eigen::Vector2d(kInf, kInf), options);
  EXPECT_EQ(r.stop, QuasiNewtonStop::kGradient);
  EXPECT_NEAR(r.point[0], 1.0, 1e-8);
  EXPECT_NEAR(r.point[1], 1.0, 1e-8);
  EXPECT_LE(r.value, 1e-16);
  EXPECT_LE(r.projected_gradient, 1e-10);
  // BFGS needs a few dozen iterations here; Nelder-Mead several hundred evaluations.
  EXPECT_LE(r.evaluations, 100);
}

// f = (x0 - 2)^2 + 2 (x1 + 1)^2 + x0 x1 has its free minimum at x0 = 20/7; with x0 <= 1 the
// bound is active and x1 minimises 2 (x1 + 1)^2 + x1: x1 = -5/4, where df/dx0 = -13/4 < 0
// pushes against the bound.
double Coupled(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  (*g)[0] = 2.0 * (x[0] - 2.0) + x[1];
  (*g)[1] = 4.0 * (x[1] + 1.0) + x[0];
  return std::pow(x[0] - 2.0, 2) + 2.0 * std::pow(x[1] + 1.0, 2) + x[0] * x[1];
}

// The values resolve x to about sqrt(machine epsilon) where f* is not 0, so a gradient
// tolerance of 1e-7 (x to about 3e-8) is reachable and 1e-12 would not be.
TEST(QuasiNewtonTest, StopsOnAnActiveBound) {
  QuasiNewtonOptions options;
  options.gradient_tolerance = 1e-7;
  options.value_tolerance = 0.0;
  for (const Eigen::Vector2d& start :
       {Eigen::Vector2d(-3.0, 4.0), Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(5.0, 0.0)}) {
    const QuasiNewtonResult r = MinimiseQuasiNewton(Coupled, start, Eigen::Vector2d(-kInf, -kInf),
                                                    Eigen::Vector2d(1.0, kInf), options);
    EXPECT_EQ(r.stop, QuasiNewtonStop::kGradient) << start.transpose();
    EXPECT_EQ(r.point[0], 1.0) << start.transpose();
    EXPECT_NEAR(r.point[1], -1.25, 1e-7) << start.transpose();
    EXPECT_NEAR(r.value, 1.0 + 2.0 / 16.0 - 1.25, 1e-13) << start.transpose();
    EXPECT_LE(r.evaluations, 30) << start.transpose();
  }
}

// In 3-D with both bounds of a box active at the solution: f = sum (x_i - c_i)^2 with
// off-diagonal coupling, whose BFGS directions point out of the box at the bounds.
TEST(QuasiNewtonTest, KeepsIteratesInTheBox) {
  const Eigen::Vector3d centre(3.0, -3.0, 0.2);
  Eigen::Matrix3d a;
  a << 2.0, 0.9, 0.5, 0.9, 1.5, 0.4, 0.5, 0.4, 1.0;
  const Eigen::Vector3d lower(-1.0, -1.0, -1.0), upper(1.0, 1.0, 1.0);
  int outside = 0;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if ((x.array() < lower.array()).any() || (x.array() > upper.array()).any()) ++outside;
    const Eigen::Vector3d r = x - centre;
    *g = 2.0 * a * r;
    return r.dot(a * r);
  };
  QuasiNewtonOptions options;
  options.gradient_tolerance = 1e-7;
  options.value_tolerance = 0.0;
  const QuasiNewtonResult r =
      MinimiseQuasiNewton(f, Eigen::Vector3d(0, 0, 0), lower, upper, options);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(r.stop, QuasiNewtonStop::kGradient);
  // x0 = 1, x1 = -1 at the bounds; x2 minimises the rest: a22 (x2 - c2) + a20 (x0 - c0) +
  // a21 (x1 - c1) = 0.
  EXPECT_EQ(r.point[0], 1.0);
  EXPECT_EQ(r.point[1], -1.0);
  const double x2 =
      centre[2] - (a(2, 0) * (1.0 - centre[0]) + a(2, 1) * (-1.0 - centre[1])) / a(2, 2);
  // The tolerance is relative to f* = 6.76: |df/dx2| = 2 a22 |x2 - x2*| <= 6.8e-7.
  EXPECT_NEAR(r.point[2], x2, 4e-7);
}

TEST(QuasiNewtonTest, CountsEvaluationsAndRespectsTheBudget) {
  int calls = 0;
  auto counted = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    ++calls;
    return Rosenbrock(x, g);
  };
  QuasiNewtonOptions options;
  options.max_evaluations = 9;
  options.gradient_tolerance = 0.0;
  options.value_tolerance = 0.0;
  const QuasiNewtonResult r =
      MinimiseQuasiNewton(counted, Eigen::Vector2d(-1.2, 1.0), Eigen::Vector2d(-kInf, -kInf),
                          Eigen::Vector2d(kInf, kInf), options);
  EXPECT_EQ(r.stop, QuasiNewtonStop::kEvaluations);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LE(r.evaluations, 9);
  EXPECT_LT(r.value, 24.2);  // f(start)
}

// A non-finite value inside the line search is stepped back from; at the start it stops.
TEST(QuasiNewtonTest, StepsBackFromNonFiniteValues) {
  auto walled = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (x[0] > 0.5) return std::numeric_limits<double>::quiet_NaN();
    (*g)[0] = 2.0 * (x[0] - 2.0);
    return std::pow(x[0] - 2.0, 2);
  };
  QuasiNewtonOptions options;
  options.initial_step = 4.0;
  const QuasiNewtonResult r =
      MinimiseQuasiNewton(walled, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, -kInf),
                          Eigen::VectorXd::Constant(1, kInf), options);
  EXPECT_LE(r.point[0], 0.5);
  EXPECT_LT(r.value, 4.0);
  EXPECT_TRUE(std::isfinite(r.value));
  const QuasiNewtonResult bad =
      MinimiseQuasiNewton(walled, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, -kInf),
                          Eigen::VectorXd::Constant(1, kInf), options);
  EXPECT_EQ(bad.stop, QuasiNewtonStop::kNonFiniteStart);
  EXPECT_EQ(bad.evaluations, 1);
}

TEST(QuasiNewtonTest, IsDeterministic) {
  const Eigen::Vector2d start(-1.2, 1.0), lower(-2.0, -kInf), upper(0.9, kInf);
  const QuasiNewtonResult a = MinimiseQuasiNewton(Rosenbrock, start, lower, upper);
  const QuasiNewtonResult b = MinimiseQuasiNewton(Rosenbrock, start, lower, upper);
  EXPECT_TRUE(a.point == b.point);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_NEAR(a.point[0], 0.9, 1e-6);  // the bound is active: the free minimum is at x0 = 1
}

}  // namespace
}  // namespace srl::runtime::learn
