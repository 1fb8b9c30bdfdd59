// Whole-network losses and gradients in double precision: the DAE with tied weights and
// masking, the VAE with its reparameterised sample, square sigma transfer and analytic KL,
// each with and without the linear latent transition.
#include <gtest/gtest.h>

#include "runtime/encode/nn_adam.h"
#include "runtime/encode/nn_dae.h"
#include "runtime/encode/nn_vae.h"
#include "tests/runtime/encode/gradient_check.h"

namespace srl::runtime::encode {
namespace {

using testing::NormalMatrix;
using testing::NumericalGradient;
using testing::RelativeError;
using MatD = Mat<double>;
using VecD = Eigen::VectorXd;

constexpr double kTolerance = 1e-6;
constexpr int kInput = 12;
constexpr int kRows = 6;

Batch<double> MakeBatch(Rng& rng, int latent, int actions, bool mask, bool noise) {
  Batch<double> batch;
  batch.input = (NormalMatrix(rng, kRows, kInput).array() * 0.3 + 0.5).matrix();
  batch.target = (NormalMatrix(rng, kRows, kInput).array() * 0.3 + 0.5).matrix();
  if (actions > 0) batch.actions = NormalMatrix(rng, kRows, actions);
  batch.weights = (NormalMatrix(rng, kRows, 1).col(0).array().abs() + 0.5).matrix();
  if (mask) {
    batch.mask.resize(kRows, kInput);
    for (Eigen::Index i = 0; i < batch.mask.size(); ++i) {
      batch.mask.data()[i] = Bernoulli(rng, 0.2) ? 0.0 : 1.0;
    }
  }
  if (noise) batch.noise = NormalMatrix(rng, kRows, latent);
  return batch;
}

double GradientError(const NetworkModel<double>& model, const Batch<double>& batch, Rng& rng) {
  VecD params = model.InitialParameters(rng);
  // Non-zero biases so that every term of the gradient is exercised.
  params += 0.1 * NormalMatrix(rng, params.size(), 1).col(0);
  VecD analytic = VecD::Zero(params.size());
  model.Loss(params, batch, &analytic);
  const VecD numerical =
      NumericalGradient([&](const VecD& p) { return model.Loss(p, batch, nullptr); }, params);
  return RelativeError(analytic, numerical);
}

TEST(DaeNetworkTest, TiedGradientMatchesFiniteDifferences) {
  Rng rng = MakeStream(10, "dae");
  const DaeNetwork<double> dae(kInput, {7, 5}, 3, 0);
  EXPECT_LT(GradientError(dae, MakeBatch(rng, 3, 0, true, false), rng), kTolerance);
}

TEST(DaeNetworkTest, DynamicsGradientMatchesFiniteDifferences) {
  Rng rng = MakeStream(11, "dae");
  const DaeNetwork<double> dae(kInput, {7, 5}, 3, 2);
  EXPECT_LT(GradientError(dae, MakeBatch(rng, 3, 2, true, false), rng), kTolerance);
}

TEST(DaeNetworkTest, LossIsWeightedMeanSquaredError) {
  Rng rng = MakeStream(12, "dae");
  const DaeNetwork<double> dae(kInput, {7}, 3, 0);
  const VecD params = dae.InitialParameters(rng);
  Batch<double> batch = MakeBatch(rng, 3, 0, false, false);
  const MatD decoded = dae.Decode(params, batch.input, MatD());
  const VecD per_sample = (decoded - batch.target).rowwise().squaredNorm() / kInput;
  EXPECT_NEAR(dae.Loss(params, batch, nullptr), per_sample.dot(batch.weights) / kRows, 1e-12);
}

TEST(DaeNetworkTest, DecoderSharesTheEncoderWeights) {
  const DaeNetwork<double> dae(800, {120, 50}, 10, 0);
  // Encoder weights and biases plus one bias per decoder layer; no decoder weight matrices.
  const Eigen::Index encoder = 800 * 120 + 120 + 120 * 50 + 50 + 50 * 10 + 10;
  EXPECT_EQ(dae.layout().size(), encoder + 50 + 120 + 800);
}

struct VaeCase {
  const char* name;
  DecoderVariance variance;
  int actions;
  std::vector<int> hidden;
};

class VaeGradientTest : public ::testing::TestWithParam<VaeCase> {};

TEST_P(VaeGradientTest, ElboGradientMatchesFiniteDifferences) {
  const VaeCase& c = GetParam();
  Rng rng = MakeStream(20, c.name);
  const VaeNetwork<double> vae(kInput, c.hidden, 3, c.actions, c.variance, 0.7);
  EXPECT_LT(GradientError(vae, MakeBatch(rng, 3, c.actions, false, true), rng), kTolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, VaeGradientTest,
    ::testing::Values(VaeCase{"head", DecoderVariance::kHead, 0, {8}},
                      VaeCase{"constant", DecoderVariance::kConstant, 0, {8}},
                      VaeCase{"fixed", DecoderVariance::kFixed, 0, {8}},
                      VaeCase{"dynamics", DecoderVariance::kHead, 2, {8}},
                      VaeCase{"constant_dynamics", DecoderVariance::kConstant, 2, {8}},
                      VaeCase{"two_hidden", DecoderVariance::kHead, 0, {9, 6}},
                      VaeCase{"no_hidden", DecoderVariance::kHead, 0, {}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(VaeNetworkTest, KlTermIsTheClosedFormOfTheEncoderGaussian) {
  Rng rng = MakeStream(21, "vae");
  const VaeNetwork<double> vae(kInput, {8}, 3, 0);
  const VecD params = vae.InitialParameters(rng);
  const Batch<double> batch = MakeBatch(rng, 3, 0, false, true);
  const MatD mu = vae.Encode(params, batch.input);
  const MatD sigma = vae.EncodeSigma(params, batch.input);
  // 0.5 sum (mu^2 + sigma^2 - log sigma^2 - 1), weighted mean over rows.
  const VecD kl =
      (0.5 * (mu.array().square() + sigma.array().square() - sigma.array().square().log() - 1.0))
          .matrix()
          .rowwise()
          .sum();
  const auto terms = vae.Elbo(params, batch);
  EXPECT_NEAR(terms.kl, kl.dot(batch.weights) / kRows, 1e-12);
  EXPECT_NEAR(-terms.elbo(), vae.Loss(params, batch, nullptr), 1e-10);
}

TEST(VaeNetworkTest, ReparameterisedSampleIsMeanPlusSigmaTimesNoise) {
  // With an identity-like decoder check z = mu + sigma eps through the reconstruction term:
  // at eps = 0 the loss equals the loss with no noise given.
  Rng rng = MakeStream(22, "vae");
  const VaeNetwork<double> vae(kInput, {8}, 3, 0);
  const VecD params = vae.InitialParameters(rng);
  Batch<double> batch = MakeBatch(rng, 3, 0, false, false);
  const double no_noise = vae.Loss(params, batch, nullptr);
  batch.noise = MatD::Zero(kRows, 3);
  EXPECT_DOUBLE_EQ(vae.Loss(params, batch, nullptr), no_noise);
  batch.noise = MatD::Ones(kRows, 3);
  EXPECT_NE(vae.Loss(params, batch, nullptr), no_noise);
}

TEST(VaeNetworkTest, SigmaHeadUsesTheSquareTransfer) {
  Rng rng = MakeStream(23, "vae");
  const VaeNetwork<double> vae(kInput, {}, 2, 0);
  VecD params = vae.InitialParameters(rng);
  // Layout without hidden layers: mu head (W, b), then sigma head (W, b).
  const Eigen::Index sigma_w = kInput * 2 + 2, sigma_b = sigma_w + kInput * 2;
  params.segment(sigma_w, kInput * 2).setZero();
  params[sigma_b] = -0.6;
  params[sigma_b + 1] = 1.5;
  const MatD sigma = vae.EncodeSigma(params, MatD::Ones(1, kInput));
  EXPECT_NEAR(sigma(0, 0), 0.36, 1e-15);
  EXPECT_NEAR(sigma(0, 1), 2.25, 1e-15);
}

TEST(VaeNetworkTest, FloorsKeepTheElboFiniteWhereSigmasCollapse) {
  Rng rng = MakeStream(24, "vae");
  const VaeNetwork<double> vae(kInput, {}, 2, 0);
  VecD params = vae.InitialParameters(rng);
  // The log-variance head is the last block (W: 2 x kInput, b: kInput): log sigma^2 = -100,
  // and the sigma head's bias 0 with W = 0: encoder sigma = 0.
  const Eigen::Index head = params.size() - (2 * kInput + kInput);
  params.segment(head, 2 * kInput + kInput).setZero();
  params.tail(kInput).setConstant(-100.0);
  const Eigen::Index sigma_w = kInput * 2 + 2, sigma_b = sigma_w + kInput * 2;
  params.segment(sigma_w, kInput * 2 + 2).setZero();
  Batch<double> batch = MakeBatch(rng, 2, 0, false, true);
  VecD gradient = VecD::Zero(params.size());
  const double loss = vae.Loss(params, batch, &gradient);
  ASSERT_TRUE(std::isfinite(loss));
  ASSERT_TRUE(gradient.allFinite());
  // Clamped outputs pass no gradient to the parameters that produced them.
  EXPECT_EQ(gradient.tail(kInput).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(gradient.segment(sigma_b, 2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(vae.EncodeSigma(params, batch.input)(0, 0), kMinEncoderSigma, 1e-18);
}

// A workspace reused across batches (of two sizes, as in training) gives exactly what a fresh
// one gives.
void ExpectWorkspaceReuseIsExact(const NetworkModel<double>& model, bool mask, bool noise) {
  Rng rng = MakeStream(30, "workspace");
  const VecD params = model.InitialParameters(rng);
  const int latent = model.latent_size(), actions = model.action_size();
  const Batch<double> first = MakeBatch(rng, latent, actions, mask, noise);
  Batch<double> shorter = MakeBatch(rng, latent, actions, mask, noise);
  shorter.input.conservativeResize(kRows - 2, Eigen::NoChange);
  shorter.target.conservativeResize(kRows - 2, Eigen::NoChange);
  if (actions > 0) shorter.actions.conservativeResize(kRows - 2, Eigen::NoChange);
  shorter.weights.conservativeResize(kRows - 2);
  if (mask) shorter.mask.conservativeResize(kRows - 2, Eigen::NoChange);
  if (noise) shorter.noise.conservativeResize(kRows - 2, Eigen::NoChange);
  const auto workspace = model.MakeWorkspace();
  const Batch<double>& last = shorter;
  for (const Batch<double>* batch : {&first, &last, &first}) {
    VecD reused = VecD::Zero(params.size()), fresh = VecD::Zero(params.size());
    EXPECT_EQ(model.Loss(params, *batch, &reused, *workspace), model.Loss(params, *batch, &fresh));
    EXPECT_EQ(reused, fresh);
    EXPECT_EQ(model.Loss(params, *batch, nullptr, *workspace), model.Loss(params, *batch, nullptr));
  }
}

TEST(NetworkWorkspaceTest, ReuseGivesTheSameLossAndGradient) {
  ExpectWorkspaceReuseIsExact(DaeNetwork<double>(kInput, {7, 5}, 3, 0), true, false);
  ExpectWorkspaceReuseIsExact(DaeNetwork<double>(kInput, {7}, 3, 2), true, false);
  ExpectWorkspaceReuseIsExact(VaeNetwork<double>(kInput, {8}, 3, 0), false, true);
  ExpectWorkspaceReuseIsExact(VaeNetwork<double>(kInput, {9, 6}, 3, 2), false, true);
  ExpectWorkspaceReuseIsExact(VaeNetwork<double>(kInput, {8}, 3, 0, DecoderVariance::kConstant),
                              false, true);
}

// Adam applied block by block while the backward pass runs, as the trainer does.
class StepAsBlocksFinish final : public GradientSink {
 public:
  StepAsBlocksFinish(Adam<double>& adam, VecD& gradient, VecD& params)
      : adam_(adam), gradient_(gradient), params_(params) {}
  void BlockReady(Eigen::Index offset, Eigen::Index count) override {
    adam_.Update(offset, count, gradient_, params_);
  }

 private:
  Adam<double>& adam_;
  VecD& gradient_;
  VecD& params_;
};

// Three steps through the sink give the parameters of three whole Adam steps: every block is
// reported once, after the pass has stopped reading its weights (a stale or missed weight
// would differ by far more than rounding at this step size).
void ExpectBlockStepsMatchWholeSteps(const NetworkModel<double>& model, bool mask, bool noise) {
  Rng rng = MakeStream(32, "blocks");
  const VecD start = model.InitialParameters(rng);
  std::vector<Batch<double>> batches;
  for (int k = 0; k < 3; ++k) {
    batches.push_back(MakeBatch(rng, model.latent_size(), model.action_size(), mask, noise));
  }
  AdamOptions options;
  options.learning_rate = 0.05;  // large steps, so that a stale weight would show
  VecD whole = start, blocks = start;
  Adam<double> whole_adam(start.size(), options), block_adam(start.size(), options);
  VecD gradient = VecD::Zero(start.size());
  const auto workspace = model.MakeWorkspace();
  for (const Batch<double>& batch : batches) {
    VecD full = VecD::Zero(start.size());
    model.Loss(whole, batch, &full, *workspace);
    EXPECT_TRUE(whole_adam.Step(full, whole));
    block_adam.Begin();
    StepAsBlocksFinish sink(block_adam, gradient, blocks);
    model.Loss(blocks, batch, &gradient, *workspace, &sink);
    EXPECT_TRUE(block_adam.End());
    EXPECT_EQ(gradient, VecD::Zero(start.size()));  // left zeroed for the next step
  }
  // Equal to rounding only: where a block starts or ends off a vector boundary, Eigen updates
  // those entries on its scalar path, which may contract a multiply-add differently.
  EXPECT_LT((blocks - whole).norm(), 1e-13 * whole.norm());
  EXPECT_GT((blocks - start).norm(), 0.01 * start.norm());
}

TEST(GradientSinkTest, AdamAsBlocksFinishEqualsWholeSteps) {
  ExpectBlockStepsMatchWholeSteps(DaeNetwork<double>(kInput, {7, 5}, 3, 0), true, false);
  ExpectBlockStepsMatchWholeSteps(DaeNetwork<double>(kInput, {7}, 3, 2), true, false);
  ExpectBlockStepsMatchWholeSteps(VaeNetwork<double>(kInput, {8}, 3, 0), false, true);
  ExpectBlockStepsMatchWholeSteps(VaeNetwork<double>(kInput, {9, 6}, 3, 2), false, true);
  ExpectBlockStepsMatchWholeSteps(VaeNetwork<double>(kInput, {}, 3, 0), false, true);
  ExpectBlockStepsMatchWholeSteps(VaeNetwork<double>(kInput, {8}, 3, 2, DecoderVariance::kConstant),
                                  false, true);
  ExpectBlockStepsMatchWholeSteps(VaeNetwork<double>(kInput, {8}, 3, 0, DecoderVariance::kFixed),
                                  false, true);
}

TEST(GradientSinkTest, AStepThatMissesParametersIsAnError) {
  Adam<double> adam(10, AdamOptions{});
  VecD params = VecD::Zero(10), gradient = VecD::Ones(10);
  adam.Begin();
  adam.Update(0, 6, gradient, params);
  EXPECT_THROW(adam.End(), std::logic_error);
  EXPECT_THROW(adam.Update(8, 3, gradient, params), std::logic_error);
}

TEST(NetworkWorkspaceTest, AnotherNetworksWorkspaceIsRejected) {
  Rng rng = MakeStream(31, "workspace");
  const DaeNetwork<double> dae(kInput, {7}, 3, 0);
  const VaeNetwork<double> vae(kInput, {8}, 3, 0);
  const Batch<double> batch = MakeBatch(rng, 3, 0, false, true);
  const auto dae_workspace = dae.MakeWorkspace();
  const auto vae_workspace = vae.MakeWorkspace();
  EXPECT_THROW(vae.Loss(vae.InitialParameters(rng), batch, nullptr, *dae_workspace),
               std::invalid_argument);
  EXPECT_THROW(dae.Loss(dae.InitialParameters(rng), batch, nullptr, *vae_workspace),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime::encode
