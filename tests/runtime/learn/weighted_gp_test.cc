#include "runtime/learn/weighted_gp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/core/random.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime::learn {
namespace {

struct Data {
  Eigen::MatrixXd x, a, probe;
  Eigen::VectorXd w;
};

// 60 weighted samples of a smooth function on [-1, 1]^2, probes inside and far outside.
Data MakeData() {
  Rng rng(3);
  Data d;
  d.x.resize(60, 2);
  d.a.resize(60, 1);
  d.w.resize(60);
  for (int i = 0; i < 60; ++i) {
    d.x(i, 0) = UniformReal(rng, -1.0, 1.0);
    d.x(i, 1) = UniformReal(rng, -1.0, 1.0);
    d.a(i, 0) = std::sin(2.0 * d.x(i, 0)) + d.x(i, 1) + Normal(rng, 0.0, 0.1);
    d.w[i] = UniformReal(rng, 0.0, 3.0);
  }
  d.w[5] = 0.0;  // a sample that does not count
  d.probe.resize(4, 2);
  d.probe << 0.1, 0.2, -0.5, 0.7, 4.0, 4.0, -6.0, 1.0;
  return d;
}

TEST(WeightedGpTest, AwayFromTheDataItReturnsThePrior) {
  const Data d = MakeData();
  const Eigen::VectorXd lengths = Eigen::Vector2d(0.5, 0.5);
  const WeightedGp gp(d.x, d.a, d.w, lengths, 1.5, 0.2);
  const Eigen::VectorXd var = gp.Variance(d.probe);
  EXPECT_NEAR(var[2], 1.5 * 1.5 + 0.2 * 0.2, 1e-9);
  EXPECT_NEAR(gp.Mean(d.probe)(3, 0), 0.0, 1e-9);
  EXPECT_LT(var[0], 0.2);  // near the data
}

TEST(WeightedGpTest, RandomFourierFeaturesConvergeToTheGp) {
  const Data d = MakeData();
  const Eigen::VectorXd lengths = Eigen::Vector2d(0.5, 0.5);
  const double prior_std = 1.5, noise_std = 0.2;
  const WeightedGp gp(d.x, d.a, d.w, lengths, prior_std, noise_std);
  const Eigen::VectorXd exact_var = gp.Variance(d.probe);
  const Eigen::MatrixXd exact_mean = gp.Mean(d.probe);
  double previous_error = INFINITY;
  for (int features : {100, 3000}) {
    const RandomFourierFeatures rff(2, features, 17);
    const BayesianLinearFit fit =
        FitTemperedRegression(rff.Map(d.x, lengths), d.a, d.w, prior_std, noise_std);
    const Eigen::MatrixXd phi = rff.Map(d.probe, lengths);
    const Eigen::VectorXd var = PredictiveVariance(fit, phi);
    const double error = ((var - exact_var).array() / exact_var.array()).abs().maxCoeff();
    EXPECT_LT(error, previous_error) << features << " features";
    previous_error = error;
    if (features == 3000) {
      EXPECT_LT(error, 0.1);
      EXPECT_LT((PredictiveMean(fit, phi) - exact_mean).cwiseAbs().maxCoeff(), 0.1);
    }
  }
}

}  // namespace
}  // namespace srl::runtime::learn
