#include "runtime/learn/censored_regression.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "runtime/core/random.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime::learn {
namespace {

TEST(CensoredRegressionTest, MillsRatioAndSurvivalMatchKnownValues) {
  EXPECT_NEAR(InverseMillsRatio(0.0), std::sqrt(2.0 / std::numbers::pi), 1e-15);
  // phi(10) / (1 - Phi(10)) = 7.6945986267064e-23 / 7.6198530241605e-24.
  EXPECT_NEAR(InverseMillsRatio(10.0), 10.098093233962, 1e-10);
  EXPECT_NEAR(LogNormalSurvival(0.0), std::log(0.5), 1e-15);
  EXPECT_NEAR(LogNormalSurvival(10.0), std::log(7.6198530241605e-24), 1e-10);
  EXPECT_NEAR(LogNormalSurvival(-10.0), 0.0, 1e-15);
  // Far in the tail, where 1 - Phi underflows: log(1 - Phi(z)) -> -z^2/2 - log(z sqrt(2 pi)).
  const double z = 60.0;
  EXPECT_NEAR(LogNormalSurvival(z), -0.5 * z * z - std::log(z * std::sqrt(2.0 * std::numbers::pi)),
              1e-3);
  EXPECT_TRUE(std::isfinite(InverseMillsRatio(1e3)));
  EXPECT_NEAR(InverseMillsRatio(-40.0), 0.0, 1e-300);
}

// d/dz log(1 - Phi(z)) = -phi(z) / (1 - Phi(z)): the two functions agree with each other by
// central differences, on both sides of the switch to the continued fraction.
TEST(CensoredRegressionTest, SurvivalDerivativeIsMinusTheMillsRatio) {
  for (double z : {-3.0, 0.0, 2.0, 7.9, 7.999, 8.001, 8.1, 20.0}) {
    const double h = 1e-5;
    const double numeric = (LogNormalSurvival(z + h) - LogNormalSurvival(z - h)) / (2 * h);
    EXPECT_NEAR(numeric, -InverseMillsRatio(z), 1e-7 * std::max(1.0, z)) << "z = " << z;
  }
  // d lambda / dz = lambda (lambda - z): the curvature of the censored log-likelihood.
  for (double z : {-6.0, -1.0, 0.0, 1.5, 7.99, 8.01, 15.0}) {
    const double h = 1e-5;
    const double numeric = (InverseMillsRatio(z + h) - InverseMillsRatio(z - h)) / (2 * h);
    EXPECT_NEAR(numeric, CensoredCurvature(z), 1e-6) << "z = " << z;
    EXPECT_GT(CensoredCurvature(z), 0.0);
    EXPECT_LT(CensoredCurvature(z), 1.0);
  }
  EXPECT_NEAR(InverseMillsRatio(8.0 - 1e-12), InverseMillsRatio(8.0 + 1e-12), 1e-10);
  EXPECT_NEAR(LogNormalSurvival(8.0 - 1e-12), LogNormalSurvival(8.0 + 1e-12), 1e-10);
}

// Simpson's rule for E[a | a > c] with a ~ N(m, s^2).
double TruncatedMeanByQuadrature(double m, double s, double c) {
  const int n = 20000;
  const double top = std::max(c, m) + 14 * s, h = (top - c) / n;
  double mass = 0.0, first = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double a = c + i * h, coefficient = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double density = std::exp(-0.5 * (a - m) * (a - m) / (s * s));
    mass += coefficient * density;
    first += coefficient * a * density;
  }
  return first / mass;
}

TEST(CensoredRegressionTest, CompletedTargetsAreTruncatedMeans) {
  Eigen::MatrixXd mean(4, 1), actions(4, 1);
  mean << 35.0, -12.0, 3.0, 80.0;
  actions << 30.0, -30.0, 3.5, 30.0;
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 30.0);
  const CensoredSides sides = CensoredSidesOf(actions, limit);
  EXPECT_EQ(sides(0, 0), 1);
  EXPECT_EQ(sides(1, 0), -1);
  EXPECT_EQ(sides(2, 0), 0);
  const double s = 10.0;
  const Eigen::MatrixXd targets = CompleteCensoredTargets(mean, actions, sides, limit, s);
  EXPECT_NEAR(targets(0, 0), TruncatedMeanByQuadrature(35.0, s, 30.0), 1e-8);
  // The lower side mirrors the upper one: E[a | a < -c] = -E[-a | -a > c].
  EXPECT_NEAR(targets(1, 0), -TruncatedMeanByQuadrature(12.0, s, 30.0), 1e-8);
  EXPECT_EQ(targets(2, 0), 3.5);  // observed exactly
  EXPECT_NEAR(targets(3, 0), TruncatedMeanByQuadrature(80.0, s, 30.0), 1e-8);
  EXPECT_THROW(CensoredSidesOf(actions, Eigen::VectorXd::Constant(2, 30.0)),
               std::invalid_argument);
}

// Latent actions 40 sin(x) + noise, executed clipped to +-30 (half the samples beyond a limit).
struct ClippedSine {
  Eigen::MatrixXd phi, latent, clipped, truth;
  Eigen::VectorXd weights, limit = Eigen::VectorXd::Constant(1, 30.0);
  double noise = 5.0;

  ClippedSine() {
    const int n = 400;
    Rng rng(17);
    Eigen::MatrixXd x(n, 1);
    latent.resize(n, 1);
    weights.resize(n);
    truth.resize(n, 1);
    for (int i = 0; i < n; ++i) {
      x(i, 0) = UniformReal(rng, -3.0, 3.0);
      truth(i, 0) = 40.0 * std::sin(x(i, 0));
      latent(i, 0) = truth(i, 0) + Normal(rng, 0.0, noise);
      weights[i] = UniformReal(rng, 0.2, 1.8);
    }
    phi = RandomFourierFeatures(1, 60, 5).Map(x, Eigen::VectorXd::Constant(1, 0.8));
    clipped = ClipActions(latent, limit);
  }
  // The censored fit's objective: weighted Tobit log-likelihood plus the Gaussian prior.
  double LogPosterior(const Eigen::MatrixXd& beta, double prior_std) const {
    const CensoredSides sides = CensoredSidesOf(clipped, limit);
    const Eigen::MatrixXd mean = phi * beta;
    double total = -0.5 * beta.squaredNorm() / (prior_std * prior_std);
    for (Eigen::Index i = 0; i < phi.rows(); ++i) {
      total += weights[i] * CensoredLogLikelihood(clipped(i, 0), sides(i, 0), limit[0],
                                                  mean(i, 0), noise * noise);
    }
    return total;
  }
};

// The censored fit is the MAP of the censored regression: the log posterior's gradient, by
// central differences, vanishes there, and the posterior is higher than at the fit that treats
// the clipped actions as exact.
TEST(CensoredRegressionTest, FitIsTheMapOfTheCensoredRegression) {
  const ClippedSine data;
  RffPolicyOptions options;
  options.censored_tolerance = 1e-12;
  const CensoredSides sides = CensoredSidesOf(data.clipped, data.limit);
  const double sp = 20.0;
  const BayesianLinearFit censored = FitTemperedRegression(
      data.phi, data.clipped, data.weights, sp, data.noise, &sides, data.limit, options);
  const BayesianLinearFit exact =
      FitTemperedRegression(data.phi, data.clipped, data.weights, sp, data.noise);
  EXPECT_GT(censored.censored_iterations, 1);
  EXPECT_LT(censored.censored_iterations, options.censored_iterations);
  EXPECT_EQ(exact.censored_iterations, 0);
  EXPECT_GT(data.LogPosterior(censored.mean, sp), data.LogPosterior(exact.mean, sp) + 1.0);
  double largest = 0.0, scale = 0.0;
  for (Eigen::Index k = 0; k < censored.mean.rows(); ++k) {
    const double h = 1e-4;
    Eigen::MatrixXd up = censored.mean, down = censored.mean;
    up(k, 0) += h;
    down(k, 0) -= h;
    largest = std::max(largest, std::abs(data.LogPosterior(up, sp) -
                                         data.LogPosterior(down, sp)) / (2 * h));
    up = exact.mean;
    down = exact.mean;
    up(k, 0) += h;
    down(k, 0) -= h;
    scale = std::max(scale, std::abs(data.LogPosterior(up, sp) -
                                     data.LogPosterior(down, sp)) / (2 * h));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(largest, 1e-5 * scale);
  // The completed targets are the E-step at the MAP: the MAP is their ordinary fit.
  const BayesianLinearFit refit =
      FitTemperedRegression(data.phi, censored.targets, data.weights, sp, data.noise);
  EXPECT_LT((data.phi * (refit.mean - censored.mean)).lpNorm<Eigen::Infinity>(), 1e-8);
  // Censored targets were completed beyond the limit; observed ones kept.
  for (Eigen::Index i = 0; i < data.clipped.rows(); ++i) {
    if (sides(i, 0) == 0) {
      EXPECT_EQ(censored.targets(i, 0), data.clipped(i, 0));
    } else {
      EXPECT_GT(sides(i, 0) * censored.targets(i, 0), 30.0);
    }
  }
}

// Where the latent mean lies beyond the limit, the censored fit follows it nearly as well as a
// fit to the latent draws the world never executed, and the fit to the clipped actions does not.
TEST(CensoredRegressionTest, CensoredFitRecoversTheLatentMeanBeyondTheLimit) {
  const ClippedSine data;
  const RffPolicyOptions options;
  const CensoredSides sides = CensoredSidesOf(data.clipped, data.limit);
  const double sp = 20.0;
  const Eigen::MatrixXd censored =
      data.phi * FitTemperedRegression(data.phi, data.clipped, data.weights, sp, data.noise,
                                       &sides, data.limit, options)
                     .mean;
  const Eigen::MatrixXd latent =
      data.phi * FitTemperedRegression(data.phi, data.latent, data.weights, sp, data.noise).mean;
  const Eigen::MatrixXd clipped =
      data.phi * FitTemperedRegression(data.phi, data.clipped, data.weights, sp, data.noise).mean;
  double censored_error = 0.0, latent_error = 0.0, clipped_error = 0.0;
  int beyond = 0;
  for (Eigen::Index i = 0; i < data.truth.rows(); ++i) {
    if (std::abs(data.truth(i, 0)) < 35.0) continue;
    ++beyond;
    censored_error += std::pow(censored(i, 0) - data.truth(i, 0), 2);
    latent_error += std::pow(latent(i, 0) - data.truth(i, 0), 2);
    clipped_error += std::pow(clipped(i, 0) - data.truth(i, 0), 2);
  }
  ASSERT_GT(beyond, 50);
  censored_error = std::sqrt(censored_error / beyond);
  latent_error = std::sqrt(latent_error / beyond);
  clipped_error = std::sqrt(clipped_error / beyond);
  EXPECT_LT(censored_error, 2.0 * latent_error + 0.5);
  EXPECT_GT(clipped_error, 5.0);
  EXPECT_LT(censored_error, 0.3 * clipped_error);
}

// The held-out objective scores a censored test action by its tail mass: with it the search
// recovers the noise of the draws the world clipped, where scoring the clipped actions as exact
// observations finds them far less noisy than they were (half of them sit at the limit):
// 4.86 against 3.45 for draws of noise 5.
TEST(CensoredRegressionTest, HeldOutSearchRecoversTheNoiseOfClippedDraws) {
  const int n = 300, per_rollout = 10;
  Rng rng(23);
  Eigen::MatrixXd x(n, 1), latent(n, 1);
  std::vector<int> rollout_id(n);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = UniformReal(rng, -3.0, 3.0);
    latent(i, 0) = 40.0 * std::sin(x(i, 0)) + Normal(rng, 0.0, 5.0);
    rollout_id[i] = i / per_rollout;
  }
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 30.0);
  const Eigen::MatrixXd clipped = ClipActions(latent, limit);
  const CensoredSides sides = CensoredSidesOf(clipped, limit);
  ASSERT_GT((sides != 0).count(), n / 3);
  const Eigen::VectorXd weights = Eigen::VectorXd::Ones(n);
  const Rollouts rollouts = SplitRollouts(rollout_id);
  const Eigen::VectorXd lengths = Eigen::VectorXd::Constant(1, 1.0);
  RffPolicyOptions options;
  options.feature_count = 100;
  const RffPolicyFit censored =
      FitRffPolicy(x, clipped, weights, rollouts, lengths, limit, options, 5, &sides);
  const RffPolicyFit exact = FitRffPolicy(x, clipped, weights, rollouts, lengths, limit, options, 5);
  EXPECT_NEAR(censored.hyper.noise_std, 5.0, 1.0);
  EXPECT_LT(exact.hyper.noise_std, 0.8 * censored.hyper.noise_std);
}

}  // namespace
}  // namespace srl::runtime::learn
