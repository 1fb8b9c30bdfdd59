#include "runtime/learn/embedding.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "runtime/core/errors.h"
#include "runtime/learn/embedding_cv.h"
#include "runtime/learn/kernels.h"
#include "tests/runtime/learn/synthetic_data.h"

namespace srl::runtime::learn {
namespace {

using testing::LinearBatch;
using testing::LinearSystem;

EmbeddingParameters MedianParameters(const SampleBatch& batch, double lambda) {
  return {MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1),
          MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, 1), lambda};
}

TEST(EmbeddingTest, MatrixMatchesDefinition) {
  const SampleBatch batch = LinearBatch(1, 4, 10);
  const EmbeddingParameters params = MedianParameters(batch, 0.05);
  const TransitionEmbedding embedding(batch.x, batch.actions, params);
  const Eigen::MatrixXd k = StateActionKernel(batch.x, batch.actions, batch.x, batch.actions,
                                              params.state_lengths, params.action_lengths);
  const Eigen::MatrixXd regularised = k + 0.05 * Eigen::MatrixXd::Identity(40, 40);
  const Eigen::MatrixXd expected = k * regularised.inverse();
  const Eigen::MatrixXd b = embedding.Matrix();
  EXPECT_LT((b - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((b - b.transpose()).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(EmbeddingTest, RepresentersAreStatesThenLastNextStates) {
  const SampleBatch batch = LinearBatch(2, 3, 5);
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  ASSERT_EQ(rollouts.count(), 3);
  const Eigen::MatrixXd all =
      RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
  ASSERT_EQ(all.rows(), 18);
  EXPECT_EQ(all.topRows(15), batch.x);
  EXPECT_EQ(all.row(15), batch.x_next.row(4));
  EXPECT_EQ(all.row(17), batch.x_next.row(14));
  EXPECT_EQ(RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kStates).rows(), 15);
}

TEST(EmbeddingTest, SplitRolloutsRejectsInterleavedIds) {
  EXPECT_THROW(SplitRollouts({0, 0, 1, 0}), std::invalid_argument);
  EXPECT_EQ(SplitRollouts({5, 5, 2, 7}).begin, (std::vector<int>{0, 2, 3, 4}));
}

TEST(EmbeddingTest, BellmanMatrixMatchesDefinition) {
  const SampleBatch batch = LinearBatch(3, 4, 6);
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  const Eigen::MatrixXd reps =
      RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
  const Eigen::Vector2d ks(0.4, 0.6);
  const BellmanBlocks blocks = ComputeBellmanBlocks(batch.x, batch.x_next, rollouts, reps, ks);
  Eigen::VectorXd k0 = Eigen::VectorXd::Zero(reps.rows());
  for (int r = 0; r < 4; ++r) {
    k0 += GaussianKernel(batch.x.row(6 * r), reps, ks).transpose() / 4.0;
  }
  EXPECT_LT((blocks.k0 - k0).cwiseAbs().maxCoeff(), 1e-14);
  const TransitionEmbedding embedding(batch.x, batch.actions, MedianParameters(batch, 0.1));
  const Eigen::MatrixXd d = BellmanErrorMatrix(embedding, blocks, 0.9);
  const Eigen::MatrixXd expected = 0.9 * embedding.Matrix() * blocks.knext +
                                   0.1 * Eigen::VectorXd::Ones(24) * k0.transpose() - blocks.kcur;
  EXPECT_LT((d - expected).cwiseAbs().maxCoeff(), 1e-10);
}

// E[k(c, s')] for s' ~ N(mean, sigma^2 I) and the squared-exponential kernel with lengths l.
double ExpectedKernel(const Eigen::Vector2d& mean, double sigma, const Eigen::Vector2d& c,
                      const Eigen::Vector2d& l) {
  double out = 1.0;
  for (int d = 0; d < 2; ++d) {
    const double v = l[d] * l[d] + sigma * sigma;
    out *= std::sqrt(l[d] * l[d] / v) * std::exp(-0.5 * std::pow(mean[d] - c[d], 2) / v);
  }
  return out;
}

TEST(EmbeddingTest, ReproducesLinearGaussianTransition) {
  LinearSystem system;
  system.noise_std = 0.2;
  const SampleBatch batch = LinearBatch(4, 30, 20, system);
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  const Eigen::MatrixXd reps =
      RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
  const Eigen::VectorXd ks = MedianRuleGroupLengths(batch.x, FeatureLayout{}, 1.0, 1);
  const BellmanBlocks blocks = ComputeBellmanBlocks(batch.x, batch.x_next, rollouts, reps, ks);
  const EmbeddingCvResult cv = CrossValidateEmbedding(
      batch.x, batch.actions, batch.x_next, rollouts, {0, 0}, ks,
      MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, 1), reps, ks, {}, 9);
  const TransitionEmbedding embedding(batch.x, batch.actions, cv.parameters);
  const Eigen::MatrixXd predicted = embedding.Apply(blocks.knext);
  Eigen::MatrixXd truth(predicted.rows(), predicted.cols());
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    const Eigen::Vector2d mean = system.Mean(batch.x.row(i).transpose(), batch.actions(i, 0));
    for (Eigen::Index j = 0; j < truth.cols(); ++j) {
      truth(i, j) = ExpectedKernel(mean, system.noise_std, reps.row(j).transpose(), ks);
    }
  }
  const double spread = (truth.array() - truth.mean()).matrix().norm();
  const double embedding_error = (predicted - truth).norm() / spread;
  const double sample_error = (blocks.knext - truth).norm() / spread;
  // The embedding averages out the transition noise that single samples carry.
  EXPECT_LT(embedding_error, 0.25);
  EXPECT_LT(embedding_error, 0.8 * sample_error);
}

TEST(EmbeddingTest, SingularKernelMatrixIsNumericalError) {
  SampleBatch batch = LinearBatch(5, 2, 5);
  batch.x.row(3) = batch.x.row(2);
  batch.actions.row(3) = batch.actions.row(2);
  EmbeddingParameters params = MedianParameters(batch, 0.0);
  try {
    TransitionEmbedding embedding(batch.x, batch.actions, params);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "learn.embedding");
    const std::string message = error.what();
    EXPECT_NE(message.find("lambda = 0"), std::string::npos) << message;
    EXPECT_NE(message.find("n = 10"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace srl::runtime::learn
