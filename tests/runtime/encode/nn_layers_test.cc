// Gradients of the dense, tied and activation layers against central finite differences, the
// closed-form KL, and Adam's update rule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "runtime/encode/nn_activation.h"
#include "runtime/encode/nn_adam.h"
#include "runtime/encode/nn_dense.h"
#include "runtime/encode/nn_vae.h"
#include "tests/runtime/encode/gradient_check.h"

namespace srl::runtime::encode {
namespace {

using testing::NormalMatrix;
using testing::NumericalGradient;
using testing::RelativeError;
using MatD = Mat<double>;  // one sample per row, as the layers take them
using VecD = Eigen::VectorXd;

constexpr double kTolerance = 1e-6;

// Flattens a matrix (in storage order) and back, for finite differences over inputs.
VecD Flat(const MatD& m) { return Eigen::Map<const VecD>(m.data(), m.size()); }
MatD Unflat(const VecD& v, Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<const MatD>(v.data(), rows, cols);
}

TEST(DenseLayerTest, GradientsMatchFiniteDifferences) {
  Rng rng = MakeStream(1, "dense");
  ParameterLayout layout;
  const DenseBlock block = layout.AddDense(4, 3);
  VecD params = NormalMatrix(rng, layout.size(), 1).col(0);
  const MatD x = NormalMatrix(rng, 5, 4);
  const MatD r = NormalMatrix(rng, 5, 3);  // L = sum(r .* y), so dL/dy = r
  VecD grad = VecD::Zero(layout.size());
  MatD dx;
  DenseBackward<double>(block, params, x, r, grad, &dx);

  auto loss_of_params = [&](const VecD& p) {
    MatD y;
    DenseForward<double>(block, p, x, y);
    return r.cwiseProduct(y).sum();
  };
  auto loss_of_input = [&](const VecD& flat) {
    MatD y;
    DenseForward<double>(block, params, Unflat(flat, 5, 4), y);
    return r.cwiseProduct(y).sum();
  };
  EXPECT_LT(RelativeError(grad, NumericalGradient(loss_of_params, params)), kTolerance);
  EXPECT_LT(RelativeError(Flat(dx), NumericalGradient(loss_of_input, Flat(x))), kTolerance);
}

TEST(DenseLayerTest, TiedLayerUsesTransposeAndAccumulatesIntoSharedWeights) {
  Rng rng = MakeStream(2, "tied");
  ParameterLayout layout;
  const DenseBlock encoder = layout.AddDense(4, 3);
  const TiedBlock decoder = layout.AddTied(encoder);
  EXPECT_EQ(layout.size(), 4 * 3 + 3 + 4);  // W shared: only the decoder's bias is added
  VecD params = NormalMatrix(rng, layout.size(), 1).col(0);
  const MatD x = NormalMatrix(rng, 5, 4);
  const MatD r = NormalMatrix(rng, 5, 4);
  // L = sum(r .* decoder(encoder(x))): W appears twice.
  auto loss = [&](const VecD& p) {
    MatD h, y;
    DenseForward<double>(encoder, p, x, h);
    TiedForward<double>(decoder, p, h, y);
    return r.cwiseProduct(y).sum();
  };
  MatD h, y, dh;
  DenseForward<double>(encoder, params, x, h);
  TiedForward<double>(decoder, params, h, y);
  const Eigen::Map<const WeightMat<double>> w(params.data() + encoder.weight_offset, 4, 3);
  const Eigen::Map<const Eigen::RowVectorXd> b(params.data() + encoder.bias_offset, 3);
  const Eigen::Map<const Eigen::RowVectorXd> c(params.data() + decoder.bias_offset, 4);
  MatD expected = ((x * w).rowwise() + b) * w.transpose();
  expected.rowwise() += c;
  EXPECT_LT((y - expected).norm(), 1e-12);
  VecD grad = VecD::Zero(layout.size());
  TiedBackward<double>(decoder, params, h, r, grad, &dh);
  DenseBackward<double>(encoder, params, x, dh, grad, nullptr);
  EXPECT_LT(RelativeError(grad, NumericalGradient(loss, params)), kTolerance);
}

class ActivationTest : public ::testing::TestWithParam<Activation> {};

TEST_P(ActivationTest, BackwardMatchesFiniteDifferences) {
  Rng rng = MakeStream(3, ToString(GetParam()));
  MatD a = NormalMatrix(rng, 6, 5);
  // Keep ReLU inputs away from the kink, where the derivative is not defined.
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::abs(a.data()[i]) < 1e-3) a.data()[i] = 0.5;
  }
  const MatD r = NormalMatrix(rng, 6, 5);
  auto loss = [&](const VecD& flat) {
    MatD out;
    ApplyActivation<double>(GetParam(), Unflat(flat, 6, 5), out);
    return r.cwiseProduct(out).sum();
  };
  MatD out;
  ApplyActivation<double>(GetParam(), a, out);
  MatD grad = r;
  ActivationBackward<double>(GetParam(), a, out, grad);
  EXPECT_LT(RelativeError(Flat(grad), NumericalGradient(loss, Flat(a))), kTolerance);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ActivationTest,
                         ::testing::Values(Activation::kIdentity, Activation::kRelu,
                                           Activation::kSigmoid, Activation::kSquare),
                         [](const auto& test_info) {
                           return std::string(ToString(test_info.param));
                         });

TEST(ActivationTest, ValuesAreTheDocumentedFunctions) {
  MatD a(1, 3);
  a << -2.0, 0.5, 3.0;
  MatD out;
  ApplyActivation<double>(Activation::kSigmoid, a, out);
  EXPECT_NEAR(out(0, 0), 1.0 / (1.0 + std::exp(2.0)), 1e-15);
  ApplyActivation<double>(Activation::kRelu, a, out);
  EXPECT_EQ(out(0, 0), 0.0);
  EXPECT_EQ(out(0, 2), 3.0);
  ApplyActivation<double>(Activation::kSquare, a, out);
  EXPECT_EQ(out(0, 0), 4.0);
}

TEST(KlTest, ClosedFormMatchesNumericalIntegration) {
  // KL(N(mu, s^2) || N(0, 1)) = integral q log(q / p) dz, by the trapezoid rule per dimension.
  MatD mu(1, 3), sigma(1, 3);
  mu << 0.3, -1.5, 2.0;
  sigma << 0.2, 1.7, 1.0;
  double numerical = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = mu(0, k) - 12 * sigma(0, k), hi = mu(0, k) + 12 * sigma(0, k);
    const int steps = 200000;
    const double dz = (hi - lo) / steps;
    for (int i = 0; i <= steps; ++i) {
      const double z = lo + i * dz;
      const double u = (z - mu(0, k)) / sigma(0, k);
      const double log_q = -0.5 * u * u - std::log(sigma(0, k) * std::sqrt(2 * std::numbers::pi));
      const double log_p = -0.5 * z * z - std::log(std::sqrt(2 * std::numbers::pi));
      numerical += (i == 0 || i == steps ? 0.5 : 1.0) * dz * std::exp(log_q) * (log_q - log_p);
    }
  }
  EXPECT_NEAR(KlToStandardNormal<double>(mu, sigma)[0], numerical, 1e-8);
  EXPECT_NEAR(KlToStandardNormal<double>(MatD::Zero(1, 4), MatD::Ones(1, 4))[0], 0.0, 1e-15);
}

TEST(AdamTest, FirstStepMovesEachParameterByTheLearningRate) {
  AdamOptions options;
  options.learning_rate = 0.01;
  options.epsilon = 0.0;
  Adam<double> adam(3, options);
  VecD params = VecD::Zero(3);
  VecD gradient(3);
  gradient << 2.0, -0.5, 1e-3;
  adam.Step(gradient, params);
  // m_hat = g, v_hat = g^2 after one step: the update is -lr sign(g).
  EXPECT_NEAR(params[0], -0.01, 1e-15);
  EXPECT_NEAR(params[1], 0.01, 1e-15);
  EXPECT_NEAR(params[2], -0.01, 1e-15);
}

TEST(AdamTest, MinimisesAQuadratic) {
  AdamOptions options;
  options.learning_rate = 0.05;
  Adam<double> adam(2, options);
  VecD params(2);
  params << 3.0, -2.0;
  VecD target(2);
  target << 1.0, 0.5;
  for (int step = 0; step < 2000; ++step) {
    const VecD gradient = 2.0 * (params - target).cwiseProduct(VecD::LinSpaced(2, 1.0, 10.0));
    adam.Step(gradient, params);
  }
  EXPECT_LT((params - target).norm(), 1e-3);
}

TEST(AdamTest, ReportsAGradientThatIsNotFinite) {
  // Long enough for several of Step's blocks, with the bad entry in a later one.
  const Eigen::Index n = 5000;
  Adam<float> adam(n, AdamOptions{});
  Vec<float> params = Vec<float>::Zero(n);
  Vec<float> gradient = Vec<float>::Constant(n, 0.5f);
  EXPECT_TRUE(adam.Step(gradient, params));
  gradient[4321] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(adam.Step(gradient, params));
  gradient[4321] = std::nanf("");
  EXPECT_FALSE(adam.Step(gradient, params));
}

TEST(LayoutTest, RowsAndColumnsRoundTripExactly) {
  Rng rng = MakeStream(4, "layout");
  const Eigen::MatrixXd x = NormalMatrix(rng, 67, 45);  // not a multiple of the tile
  const Mat<double> rows = ToRows<double>(x);
  EXPECT_EQ(rows, Mat<double>(x));
  EXPECT_EQ(ToColumns(rows), x);
  const Mat<float> single = ToRows<float>(x);
  EXPECT_EQ(single, Mat<float>(x.cast<float>()));
  EXPECT_EQ(ToRows<double>(Eigen::MatrixXd(0, 3)).rows(), 0);
}

}  // namespace
}  // namespace srl::runtime::encode
