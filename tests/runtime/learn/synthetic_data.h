// Test-only synthetic windows: roll-outs of a linear-Gaussian system s' = A s + B a + noise
// with a quadratic reward, in the SampleBatch layout.
#pragma once

#include <Eigen/Core>

#include "runtime/core/random.h"
#include "runtime/learn/npreps.h"

namespace srl::runtime::learn::testing {

struct LinearSystem {
  Eigen::Matrix2d a;
  Eigen::Vector2d b;
  double noise_std = 0.05;

  LinearSystem() {
    a << 0.9, 0.2, -0.2, 0.9;
    b << 0.0, 0.3;
  }
  Eigen::Vector2d Mean(const Eigen::Vector2d& s, double action) const { return a * s + b * action; }
};

/// `rollouts` roll-outs of `steps` steps from s0 ~ N(0, 0.5^2 I), actions ~ N(0, 1) clipped to
/// [-2, 2], reward -||s||^2 - 0.01 a^2.
inline SampleBatch LinearBatch(uint64_t seed, int rollouts, int steps,
                               const LinearSystem& system = {}) {
  Rng rng(seed);
  const int n = rollouts * steps;
  SampleBatch batch;
  batch.x.resize(n, 2);
  batch.x_next.resize(n, 2);
  batch.actions.resize(n, 1);
  batch.rewards.resize(n);
  batch.gamma = 0.95;
  int i = 0;
  for (int r = 0; r < rollouts; ++r) {
    Eigen::Vector2d s;
    s[0] = Normal(rng, 0.0, 0.5);
    s[1] = Normal(rng, 0.0, 0.5);
    for (int t = 0; t < steps; ++t, ++i) {
      const double action = std::clamp(Normal(rng, 0.0, 1.0), -2.0, 2.0);
      Eigen::Vector2d next = system.Mean(s, action);
      next[0] += Normal(rng, 0.0, system.noise_std);
      next[1] += Normal(rng, 0.0, system.noise_std);
      batch.x.row(i) = s.transpose();
      batch.x_next.row(i) = next.transpose();
      batch.actions(i, 0) = action;
      batch.rewards[i] = -s.squaredNorm() - 0.01 * action * action;
      batch.rollout_id.push_back(r);
      s = next;
    }
  }
  return batch;
}

/// The dual that an update of `batch` solved: D from the update's own k_s bandwidths, k_sa
/// bandwidths and lambda, and the batch's rewards.
inline DualProblem KernelDualOf(const SampleBatch& batch, const UpdateReport& report) {
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  const Eigen::MatrixXd reps =
      RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
  const BellmanBlocks blocks = ComputeBellmanBlocks(
      batch.x, batch.x_next, rollouts, reps,
      ExpandGroupLengths(batch.layout, static_cast<int>(batch.x.cols()),
                         report.state_kernel_lengths));
  const TransitionEmbedding embedding(
      batch.x, batch.actions,
      {report.embedding_state_lengths, report.embedding_action_lengths, report.lambda});
  DualProblem problem;
  problem.bellman = BellmanErrorMatrix(embedding, blocks, batch.gamma);
  problem.rewards = batch.rewards;
  return problem;
}

}  // namespace srl::runtime::learn::testing
