// The encoders on pendulum camera images: reconstruction against the mean image, PCA against an
// SVD, dynamics against copying x_t, the ELBO over training, determinism, weight files and
// NaN detection. Networks are kept small or trained for few epochs to stay fast (sizes below).
#include "runtime/encode/encoder.h"

#include "runtime/encode/encoder_keys.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "runtime/core/atomic_file.h"
#include "runtime/core/errors.h"
#include "runtime/encode/nn_serialize.h"
#include "runtime/encode/schedule.h"
#include "tests/runtime/encode/gradient_check.h"
#include "tests/runtime/encode/pendulum_data.h"

namespace srl::runtime::encode {
namespace {

using testing::MeanImageError;
using testing::MeanSquaredError;
using testing::PendulumTransitions;

// 600 training and 300 held-out transitions, shared by the tests of this file.
class EncoderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    train_ = new TransitionData(PendulumTransitions(30, 20, 1));
    test_ = new TransitionData(PendulumTransitions(15, 20, 2));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
  }
  static EncoderConfig Config(EncoderKind kind, int epochs) {
    EncoderConfig config;
    config.kind = kind;
    config.training.epochs = epochs;
    config.training.batch_size = 50;
    return config;
  }
  static std::unique_ptr<Encoder> Trained(const EncoderConfig& config, uint64_t seed,
                                          TrainSummary* summary = nullptr) {
    Rng init = MakeStream(seed, "init");
    Rng rng = MakeStream(seed, "train");
    auto encoder = MakeEncoder(config, init);
    const TrainSummary result = encoder->Train(*train_, config.training, rng);
    if (summary != nullptr) *summary = result;
    return encoder;
  }
  static double HeldOutError(const Encoder& encoder) {
    return MeanSquaredError(encoder.Reconstruct(test_->obs), test_->obs);
  }
  static double MeanError() { return MeanImageError(train_->obs, test_->obs); }

  static TransitionData* train_;
  static TransitionData* test_;
};

TransitionData* EncoderTest::train_ = nullptr;
TransitionData* EncoderTest::test_ = nullptr;

TEST_F(EncoderTest, RawFeaturesAreTheObservations) {
  auto raw = Trained(Config(EncoderKind::kRaw, 0), 1);
  EXPECT_EQ(raw->feature_size(), 800);
  EXPECT_EQ(raw->Encode(test_->obs), test_->obs);
}

TEST_F(EncoderTest, PcaMatchesSvdReference) {
  EncoderConfig config = Config(EncoderKind::kPca, 0);
  config.components = 5;
  auto pca = Trained(config, 1);
  const Eigen::RowVectorXd mean = train_->obs.colwise().mean();
  const Eigen::MatrixXd centred = train_->obs.rowwise() - mean;
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::MatrixXd reference = centred * svd.matrixV().leftCols(5);
  const Eigen::MatrixXd features = pca->Encode(train_->obs);
  for (int k = 0; k < 5; ++k) {
    // Same component up to sign; the sign convention makes the largest basis entry positive.
    const double sign = features.col(k).dot(reference.col(k)) < 0.0 ? -1.0 : 1.0;
    EXPECT_LT((features.col(k) - sign * reference.col(k)).norm(), 1e-8 * reference.col(k).norm())
        << "component " << k;
  }
  // In-sample error = the discarded singular values' energy.
  const Eigen::VectorXd s = svd.singularValues();
  const double discarded = s.tail(s.size() - 5).squaredNorm() / centred.size();
  EXPECT_NEAR(MeanSquaredError(pca->Reconstruct(train_->obs), train_->obs), discarded,
              1e-9 * discarded);
  EXPECT_LT(HeldOutError(*pca), 0.5 * MeanError());
}

TEST_F(EncoderTest, DaeReconstructionBeatsTheMeanImage) {
  // The paper's 800-120-50-10-50-120-800, 30 epochs at learning rate 0.01.
  EncoderConfig config = Config(EncoderKind::kDae, 30);
  config.latent = 10;
  config.training.learning_rate = 0.01;
  TrainSummary summary;
  auto dae = Trained(config, 3, &summary);
  EXPECT_EQ(dae->feature_size(), 10);
  EXPECT_LT(HeldOutError(*dae), 0.3 * MeanError());
  EXPECT_LT(summary.reconstruction_error, 0.3 * MeanError());
}

TEST_F(EncoderTest, VaeReconstructionBeatsTheMeanImage) {
  // 800-64-5-64-800 (the paper's 512 hidden units cost ~8x more per epoch), 30 epochs.
  EncoderConfig config = Config(EncoderKind::kVae, 30);
  config.hidden = {64};
  TrainSummary summary;
  auto vae = Trained(config, 4, &summary);
  EXPECT_LT(HeldOutError(*vae), 0.3 * MeanError());
}

TEST_F(EncoderTest, VaeElboIncreasesOverTraining) {
  EncoderConfig config = Config(EncoderKind::kVae, 0);
  config.hidden = {64};
  config.training.validation_fraction = 0.0;
  Rng init = MakeStream(5, "init");
  auto vae = MakeEncoder(config, init);
  // -ELBO of the current weights on the held-out images, with the same noise every time.
  auto held_out_negative_elbo = [&] {
    TrainOptions probe = config.training;
    probe.epochs = 0;
    Rng rng = MakeStream(5, "probe");
    TransitionData held_out;
    held_out.obs = test_->obs;
    return vae->Clone()->Train(held_out, probe, rng).validation_loss;
  };
  std::vector<double> elbo = {-held_out_negative_elbo()};
  TrainOptions stage = config.training;
  stage.epochs = 4;
  Rng rng = MakeStream(5, "train");
  for (int k = 0; k < 3; ++k) {
    vae->Train(*train_, stage, rng);
    elbo.push_back(-held_out_negative_elbo());
  }
  for (size_t k = 1; k < elbo.size(); ++k) EXPECT_GT(elbo[k], elbo[k - 1]) << "stage " << k;
}

TEST_F(EncoderTest, DynamicsPredictNextImageBetterThanCopying) {
  const double copy_error = MeanSquaredError(test_->obs, test_->next_obs);
  // 800-120-50-10 with the transition layer, 80 epochs; VAE 800-64-5-64-800, 80 epochs.
  EncoderConfig dae = Config(EncoderKind::kDae, 80);
  dae.latent = 10;
  dae.training.learning_rate = 0.01;
  dae.dynamics = LatentDynamics::kLinear;
  EncoderConfig vae = Config(EncoderKind::kVae, 80);
  vae.hidden = {64};
  vae.dynamics = LatentDynamics::kLinear;
  for (const EncoderConfig& config : {dae, vae}) {
    auto encoder = Trained(config, 6);
    EXPECT_TRUE(encoder->uses_transitions());
    const double error =
        MeanSquaredError(encoder->Predict(test_->obs, test_->actions), test_->next_obs);
    EXPECT_LT(error, 0.9 * copy_error) << ToString(config.kind);
  }
}

TEST_F(EncoderTest, SameSeedGivesBitIdenticalWeights) {
  EncoderConfig config = Config(EncoderKind::kVae, 2);
  config.hidden = {32};
  const auto dir = std::filesystem::path(SRL_BINARY_DIR) / "encode_test_tmp";
  auto a = Trained(config, 7);
  auto b = Trained(config, 7);
  auto c = Trained(config, 8);
  a->Save(dir / "a.weights");
  b->Save(dir / "b.weights");
  c->Save(dir / "c.weights");
  EXPECT_EQ(ReadFile((dir / "a.weights").string()), ReadFile((dir / "b.weights").string()));
  EXPECT_NE(ReadFile((dir / "a.weights").string()), ReadFile((dir / "c.weights").string()));
  EXPECT_EQ(a->Encode(test_->obs), b->Encode(test_->obs));
}

TEST_F(EncoderTest, SavedAndReloadedEncoderGivesIdenticalFeatures) {
  const auto dir = std::filesystem::path(SRL_BINARY_DIR) / "encode_test_tmp";
  EncoderConfig dae = Config(EncoderKind::kDae, 1);
  dae.dynamics = LatentDynamics::kLinear;
  EncoderConfig vae = Config(EncoderKind::kVae, 1);
  vae.hidden = {32};
  vae.decoder_sigma = DecoderSigma::kConstant;
  for (const EncoderConfig& config : {Config(EncoderKind::kPca, 0), dae, vae}) {
    auto trained = Trained(config, 9);
    const auto path = dir / (std::string(ToString(config.kind)) + ".weights");
    trained->Save(path);
    Rng other = MakeStream(10, "init");
    auto reloaded = MakeEncoder(config, other);
    reloaded->Load(path);
    EXPECT_EQ(reloaded->Encode(test_->obs), trained->Encode(test_->obs)) << ToString(config.kind);
    EXPECT_EQ(trained->Clone()->Encode(test_->obs), trained->Encode(test_->obs));
  }
}

TEST_F(EncoderTest, CorruptOrMismatchedWeightFileIsAClearError) {
  const auto dir = std::filesystem::path(SRL_BINARY_DIR) / "encode_test_tmp";
  EncoderConfig config = Config(EncoderKind::kVae, 0);
  config.hidden = {16};
  auto vae = Trained(config, 11);
  const auto path = dir / "corrupt.weights";
  vae->Save(path);
  const std::string good = ReadFile(path.string());
  auto expect_error = [&](const std::string& bytes, const std::string& fragment) {
    WriteFileAtomically(path.string(), bytes);
    try {
      vae->Load(path);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const WeightFileError& error) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    }
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  expect_error(flipped, "checksum mismatch");
  expect_error(good.substr(0, good.size() - 7), "truncated");
  expect_error(good.substr(0, 10), "not an srl weight file");
  expect_error("hello", "not an srl weight file");
  EncoderConfig wider = config;
  wider.hidden = {17};
  Rng init = MakeStream(12, "init");
  MakeEncoder(wider, init)->Save(path);
  expect_error(ReadFile(path.string()), "other sizes");
  MakeEncoder(Config(EncoderKind::kPca, 0), init)->Save(path);
  expect_error(ReadFile(path.string()), "holds a 'pca' encoder");
  std::filesystem::remove(path);
  EXPECT_THROW(vae->Load(path), WeightFileError);
  // The encoder is unchanged by the failed loads.
  EXPECT_EQ(vae->Encode(test_->obs), Trained(config, 11)->Encode(test_->obs));
}

TEST_F(EncoderTest, EarlyStoppingKeepsTheBestEpoch) {
  // 60 images, 20 % held out, a network that overfits them quickly.
  TransitionData small;
  small.obs = train_->obs.topRows(60);
  EncoderConfig config = Config(EncoderKind::kVae, 300);
  config.hidden = {64};
  config.training.batch_size = 16;
  config.training.validation_fraction = 0.2;
  config.training.patience = 3;
  config.training.learning_rate = 0.01;
  Rng init = MakeStream(18, "init");
  Rng rng = MakeStream(18, "train");
  auto vae = MakeEncoder(config, init);
  const TrainSummary summary = vae->Train(small, config.training, rng);
  ASSERT_TRUE(summary.stopped_early);
  EXPECT_EQ(summary.epochs_run, summary.best_epoch + 3);
  EXPECT_LT(summary.epochs_run, 300);
  // The kept weights are the best epoch's: retraining them for 0 epochs on the same split and
  // noise (same seed) scores them exactly.
  TrainOptions probe = config.training;
  probe.epochs = 0;
  Rng same = MakeStream(18, "train");
  EXPECT_EQ(vae->Clone()->Train(small, probe, same).validation_loss, summary.validation_loss);
}

TEST_F(EncoderTest, TrainWarmStartsFromTheCurrentWeights) {
  EncoderConfig config = Config(EncoderKind::kDae, 0);
  config.hidden = {32};
  Rng init = MakeStream(19, "init");
  Rng rng = MakeStream(19, "train");
  auto dae = MakeEncoder(config, init);
  const Eigen::MatrixXd before = dae->Encode(test_->obs);
  dae->Train(*train_, config.training, rng);
  EXPECT_EQ(dae->Encode(test_->obs), before);  // 0 epochs: unchanged
  // Score on the held-out images with a fixed stream: 0 epochs, no split.
  auto score = [&] {
    TrainOptions probe = config.training;
    probe.validation_fraction = 0.0;
    TransitionData held_out;
    held_out.obs = test_->obs;
    Rng fixed = MakeStream(19, "probe");
    return dae->Clone()->Train(held_out, probe, fixed).validation_loss;
  };
  TrainOptions few = config.training;
  few.epochs = 3;
  few.learning_rate = 0.01;
  dae->Train(*train_, few, rng);
  const double first = score();
  dae->Train(*train_, few, rng);
  EXPECT_LT(score(), first);
}

TEST_F(EncoderTest, TrainFromScratchStartsAgainFromTheInitialWeights) {
  for (EncoderKind kind : {EncoderKind::kDae, EncoderKind::kVae}) {
    EncoderConfig config = Config(kind, 2);
    config.hidden = {16};
    config.training.from_scratch = true;
    Rng init = MakeStream(20, "init");
    auto retrained = MakeEncoder(config, init);
    Rng first = MakeStream(20, "first");
    retrained->Train(*train_, config.training, first);
    // Trained again with a stream: the same as a new encoder trained once with it.
    Rng again = MakeStream(20, "again");
    retrained->Train(*train_, config.training, again);
    Rng same_init = MakeStream(20, "init");
    auto fresh = MakeEncoder(config, same_init);
    Rng same = MakeStream(20, "again");
    fresh->Train(*train_, config.training, same);
    EXPECT_EQ(retrained->Encode(test_->obs), fresh->Encode(test_->obs)) << ToString(kind);
    // The default continues from the trained weights instead.
    config.training.from_scratch = false;
    Rng warm = MakeStream(20, "again");
    fresh->Train(*train_, config.training, warm);
    EXPECT_NE(retrained->Encode(test_->obs), fresh->Encode(test_->obs)) << ToString(kind);
  }
}

TEST_F(EncoderTest, NanDuringTrainingIsReportedWithTheEpoch) {
  TransitionData bad = *train_;
  bad.obs(17, 3) = std::nan("");
  for (EncoderKind kind : {EncoderKind::kDae, EncoderKind::kVae}) {
    EncoderConfig config = Config(kind, 3);
    config.hidden = {16};
    Rng init = MakeStream(13, "init");
    Rng rng = MakeStream(13, "train");
    auto encoder = MakeEncoder(config, init);
    try {
      encoder->Train(bad, config.training, rng);
      ADD_FAILURE() << "no error for " << ToString(kind);
    } catch (const NumericalError& error) {
      EXPECT_EQ(error.stage(), "encode." + std::string(ToString(kind)));
      EXPECT_NE(std::string(error.what()).find("at epoch 1"), std::string::npos) << error.what();
    }
  }
}

TEST_F(EncoderTest, DivergenceIsReportedAsNumericalError) {
  // A learning rate of 1e4 sends the VAE's decoder variance through float overflow.
  EncoderConfig config = Config(EncoderKind::kVae, 20);
  config.hidden = {16};
  config.training.learning_rate = 1e4;
  config.training.patience = 0;
  EXPECT_THROW(Trained(config, 14), NumericalError);
}

// Tactile-like windows: 12 steps x 19 electrodes driven by 3 hidden factors through a fixed
// smooth map, plus 1 % noise.
TransitionData TactileWindows(int n, uint64_t seed) {
  Rng rng = MakeStream(seed, "tactile");
  Rng map_rng = MakeStream(99, "tactile-map");
  const Eigen::MatrixXd mixing = testing::NormalMatrix(map_rng, 3, 228);
  TransitionData data;
  data.obs.resize(n, 228);
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVector3d factors(UniformReal(rng, -1, 1), UniformReal(rng, -1, 1),
                                     UniformReal(rng, -1, 1));
    for (int j = 0; j < 228; ++j) {
      data.obs(i, j) = std::tanh(factors.dot(mixing.col(j))) + Normal(rng, 0.0, 0.01);
    }
  }
  return data;
}

TEST(TactileEncoderTest, ConstantSigmaVaeWithRecencyWeightsReconstructs) {
  // The tactile network 228-512-3 with one learned decoder sigma, 15 epochs, trained on four
  // iterations of data weighted 3 / 2 / 1 by recency.
  EncoderConfig config;
  config.kind = EncoderKind::kVae;
  config.input_size = 228;
  config.hidden = {512};
  config.latent = 3;
  config.decoder_sigma = DecoderSigma::kConstant;
  config.training.epochs = 15;
  config.training.batch_size = 50;
  const TransitionData all = TactileWindows(600, 1);
  const TransitionData held_out = TactileWindows(200, 2);
  std::vector<int> iteration(600);
  for (int i = 0; i < 600; ++i) iteration[i] = i / 150;
  ScheduleConfig schedule;
  schedule.schedule = RetrainSchedule::kAllData;
  const TransitionData set = BuildTrainingSet(all, SelectTrainingSamples(schedule, iteration, 3));
  EXPECT_EQ(set.weights[599], 3.0);
  Rng init = MakeStream(16, "init");
  Rng rng = MakeStream(16, "train");
  auto vae = MakeEncoder(config, init);
  vae->Train(set, config.training, rng);
  EXPECT_EQ(vae->feature_size(), 3);
  const double error = MeanSquaredError(vae->Reconstruct(held_out.obs), held_out.obs);
  EXPECT_LT(error, 0.2 * MeanImageError(all.obs, held_out.obs));
}

TEST_F(EncoderTest, WeightsAreNormalisedToMeanOne) {
  EncoderConfig config = Config(EncoderKind::kVae, 1);
  config.hidden = {8};
  TransitionData doubled = *train_;
  doubled.weights = Eigen::VectorXd::Constant(train_->obs.rows(), 2.0);
  Rng init_a = MakeStream(17, "init"), init_b = MakeStream(17, "init");
  Rng rng_a = MakeStream(17, "train"), rng_b = MakeStream(17, "train");
  auto a = MakeEncoder(config, init_a);
  auto b = MakeEncoder(config, init_b);
  a->Train(*train_, config.training, rng_a);
  b->Train(doubled, config.training, rng_b);
  EXPECT_EQ(a->Encode(test_->obs), b->Encode(test_->obs));
  doubled.weights[0] = -1.0;
  EXPECT_THROW(b->Train(doubled, config.training, rng_b), std::invalid_argument);
}

TEST(EncoderConfigTest, KeysOfEachKindInOrderAndItsDefaults) {
  std::vector<std::string> keys;
  VaeKeys vae;
  vae.Visit([&](const lang::KeyDecl& key, auto&...) { keys.push_back(key.name()); });
  EXPECT_EQ(keys, (std::vector<std::string>{"hidden", "latent", "dynamics", "decoder_sigma",
                                            "learning_rate", "epochs", "batch_size", "validation",
                                            "patience", "retrain", "window", "retrain_from",
                                            "recency_weights", "shared"}));
  EXPECT_EQ(DaeKeys{}.latent, 10);
  EXPECT_EQ(VaeKeys{}.latent, 5);
  // EncoderConfig, the settings a program may also fill by hand, starts as the paper's VAE.
  EXPECT_EQ(EncoderConfig{}.latent, VaeKeys{}.latent);
  EXPECT_EQ(EncoderConfig{}.training.epochs, TrainingKeys{}.options.epochs);
  EncoderConfig config;
  EXPECT_EQ(config.HiddenSizes(), std::vector<int>{512});
  config.kind = EncoderKind::kDae;
  EXPECT_EQ(config.HiddenSizes(), (std::vector<int>{120, 50}));
  EXPECT_EQ(ParseEncoderKind("dae"), EncoderKind::kDae);
  EXPECT_EQ(ParseDecoderSigma("constant"), DecoderSigma::kConstant);
  EXPECT_EQ(ParseLatentDynamics("cubic"), std::nullopt);
  EXPECT_EQ(ToString(LatentDynamics::kLinear), "linear");
}

TEST_F(EncoderTest, WrongSizesAreRejected) {
  Rng init = MakeStream(15, "init");
  EncoderConfig config = Config(EncoderKind::kVae, 1);
  config.hidden = {8};
  auto vae = MakeEncoder(config, init);
  EXPECT_THROW(vae->Encode(Eigen::MatrixXd::Zero(3, 799)), std::invalid_argument);
  config.dynamics = LatentDynamics::kLinear;
  auto dynamic = MakeEncoder(config, init);
  TransitionData no_actions;
  no_actions.obs = test_->obs;
  EXPECT_THROW(dynamic->Train(no_actions, config.training, init), std::invalid_argument);
  config.latent = 0;
  EXPECT_THROW(MakeEncoder(config, init), std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime::encode
