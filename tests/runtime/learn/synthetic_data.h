// Test-only synthetic windows in the SampleBatch layout: roll-outs of a linear-Gaussian system
// s' = A s + B a + noise with a quadratic reward, and of the swinging pendulum.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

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

/// Roll-outs first .. first + count - 1 of the pendulum of docs/algorithms.md 8 (m = 10 kg,
/// l = 0.5 m, 0.05 s steps) from hanging, under N(0, 30^2) torques clipped to +-30 Nm, with the
/// true-state features (cos theta, sin theta, thetadot). Roll-out r draws from its own stream,
/// so windows with shared roll-outs share their samples, as consecutive windows of a run do.
inline SampleBatch PendulumBatch(uint64_t seed, int first, int count, int steps) {
  const double dt = 0.05, limit = 30.0;
  auto derivative = [](const Eigen::Vector2d& s, double torque) {
    const double g = 9.81, l = 0.5, m = 10.0, k = 0.25;
    return Eigen::Vector2d(s[1], (g * l * m * std::sin(s[0]) + torque - k * s[1]) /
                                     (m * l * l / 3.0));
  };
  auto features = [](const Eigen::Vector2d& s) {
    return Eigen::RowVector3d(std::cos(s[0]), std::sin(s[0]), s[1]);
  };
  const int n = count * steps;
  SampleBatch batch;
  batch.x.resize(n, 3);
  batch.x_next.resize(n, 3);
  batch.actions.resize(n, 1);
  batch.sampled_actions.resize(n, 1);
  batch.rewards.resize(n);
  batch.gamma = 0.98;
  int i = 0;
  for (int r = 0; r < count; ++r) {
    Rng rng(DeriveSeed(seed, static_cast<uint64_t>(first + r)));
    Eigen::Vector2d s(std::numbers::pi + Normal(rng, 0.0, 0.1), 0.0);
    for (int t = 0; t < steps; ++t, ++i) {
      const double sampled = Normal(rng, 0.0, limit);
      const double torque = std::clamp(sampled, -limit, limit);
      Eigen::Vector2d next = s;
      const double h = dt / 5.0;  // RK4 in 5 sub-steps
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector2d k1 = derivative(next, torque);
        const Eigen::Vector2d k2 = derivative(next + 0.5 * h * k1, torque);
        const Eigen::Vector2d k3 = derivative(next + 0.5 * h * k2, torque);
        const Eigen::Vector2d k4 = derivative(next + h * k3, torque);
        next += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      const double up = std::remainder(s[0], 2.0 * std::numbers::pi);  // 0 = upright
      batch.x.row(i) = features(s);
      batch.x_next.row(i) = features(next);
      batch.actions(i, 0) = torque;
      batch.sampled_actions(i, 0) = sampled;
      batch.rewards[i] = -10.0 * up * up - 0.1 * s[1] * s[1] - 1e-3 * torque * torque;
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
  problem.epsilon = NpRepsConfig{}.epsilon;
  problem.ridge = NpRepsConfig{}.ridge;
  return problem;
}

}  // namespace srl::runtime::learn::testing
