#include "runtime/run/rollout.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace srl::runtime {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A roll-out being collected: its streams (except the policy's, kept contiguous for
// Policy::Act), its current state and observation, and its rows so far, row-major.
struct ActiveRollout {
  size_t slot = 0;  // position in the output
  RolloutStreams streams;
  Eigen::VectorXd state;
  Eigen::VectorXd observation;
  std::vector<double> states, observations, actions, executed_actions, rewards;
};

void Append(std::vector<double>& rows, const Eigen::VectorXd& row) {
  rows.insert(rows.end(), row.data(), row.data() + row.size());
}

Eigen::MatrixXd ToMatrix(const std::vector<double>& rows, Eigen::Index cols) {
  const Eigen::Index count = cols == 0 ? 0 : static_cast<Eigen::Index>(rows.size()) / cols;
  return Eigen::Map<const RowMajorMatrix>(rows.data(), count, cols);
}

Rollout Finish(ActiveRollout& active, uint64_t index, EndReason reason, int state_size,
               int observation_size, int action_size) {
  Rollout rollout;
  rollout.index = index;
  rollout.states = ToMatrix(active.states, state_size);
  rollout.observations = ToMatrix(active.observations, observation_size);
  rollout.actions = ToMatrix(active.actions, action_size);
  rollout.executed_actions = ToMatrix(active.executed_actions, action_size);
  rollout.rewards = Eigen::Map<const Eigen::VectorXd>(
      active.rewards.data(), static_cast<Eigen::Index>(active.rewards.size()));
  rollout.end_reason = reason;
  return rollout;
}

void CheckRows(const Eigen::MatrixXd& matrix, Eigen::Index rows, Eigen::Index cols,
               const char* what) {
  if (matrix.rows() != rows || (cols >= 0 && matrix.cols() != cols)) {
    throw std::invalid_argument(
        std::string("rollout: ") + what + " returned " + std::to_string(matrix.rows()) + " x " +
        std::to_string(matrix.cols()) + ", expected " + std::to_string(rows) + " rows" +
        (cols >= 0 ? " x " + std::to_string(cols) : std::string()));
  }
}

void CheckSetUp(const Environment& env, const Policy& policy, const RolloutOptions& options) {
  if (policy.action_size() != env.action_size()) {
    throw std::invalid_argument("rollout: policy acts in " + std::to_string(policy.action_size()) +
                                " dimensions, environment " + std::string(env.kind()) +
                                " expects " + std::to_string(env.action_size()));
  }
  if (options.count < 0 || options.max_steps < 1) {
    throw std::invalid_argument("rollout: need count >= 0 and max_steps >= 1");
  }
}

}  // namespace

RolloutStreams RolloutStreams::For(uint64_t seed, uint64_t index) {
  const uint64_t parent = DeriveSeed(seed, index);
  return {MakeStream(parent, "initial_state"), MakeStream(parent, "reset_coin"),
          MakeStream(parent, "control_noise"), MakeStream(parent, "sensor_noise"),
          MakeStream(parent, "policy_noise")};
}

Featurizer IdentityFeaturizer() {
  return [](const Eigen::MatrixXd& observations) { return observations; };
}

std::vector<Rollout> CollectRollouts(const Environment& env, const Sensor& sensor,
                                     const Featurizer& featurize, const Policy& policy,
                                     const RolloutOptions& options) {
  CheckSetUp(env, policy, options);
  const int state_size = env.state_size();
  const int observation_size = sensor.observation_size();
  const int action_size = env.action_size();
  const double reset_probability = env.reset_probability();

  std::vector<ActiveRollout> active(static_cast<size_t>(options.count));
  std::vector<Rng> policy_rngs;
  policy_rngs.reserve(active.size());
  for (size_t i = 0; i < active.size(); ++i) {
    ActiveRollout& a = active[i];
    a.slot = i;
    a.streams = RolloutStreams::For(options.seed, options.first_index + i);
    a.state = env.SampleInitialState(a.streams.initial_state);
    a.observation = sensor.Observe(a.state, a.state, a.streams.sensor_noise);
    Append(a.states, a.state);
    Append(a.observations, a.observation);
    policy_rngs.push_back(a.streams.policy_noise);
  }

  std::vector<Rollout> done(active.size());
  Eigen::MatrixXd batch;
  for (int step = 0; !active.empty(); ++step) {
    const Eigen::Index n = static_cast<Eigen::Index>(active.size());
    batch.resize(n, observation_size);
    for (Eigen::Index i = 0; i < n; ++i) batch.row(i) = active[i].observation.transpose();
    Eigen::MatrixXd features = featurize(batch);
    CheckRows(features, n, -1, "featurizer");
    if (options.append_time_feature) {
      features.conservativeResize(Eigen::NoChange, features.cols() + 1);
      features.col(features.cols() - 1).setConstant(step * env.dt_s());
    }
    const Eigen::MatrixXd actions = policy.Act(features, policy_rngs, options.explore);
    CheckRows(actions, n, action_size, "policy");

    // Step every roll-out, then keep the unfinished ones in order.
    size_t kept = 0;
    for (size_t i = 0; i < active.size(); ++i) {
      ActiveRollout& a = active[i];
      const StepResult result =
          env.Step(a.state, actions.row(i).transpose(), a.streams.control_noise);
      const Eigen::VectorXd next_observation =
          sensor.Observe(result.next_state, a.state, a.streams.sensor_noise);
      a.state = result.next_state;
      a.observation = next_observation;
      Append(a.states, a.state);
      Append(a.observations, a.observation);
      Append(a.actions, result.clipped_action);
      Append(a.executed_actions, result.executed_action);
      a.rewards.push_back(result.reward);
      EndReason reason = EndReason::kNone;
      if (Bernoulli(a.streams.reset_coin, reset_probability)) {
        reason = EndReason::kReset;
      } else if (step + 1 >= options.max_steps) {
        reason = EndReason::kStepLimit;
      }
      if (reason != EndReason::kNone) {
        done[a.slot] = Finish(a, options.first_index + a.slot, reason, state_size, observation_size,
                              action_size);
        continue;
      }
      if (kept != i) {
        active[kept] = std::move(a);
        policy_rngs[kept] = policy_rngs[i];
      }
      ++kept;
    }
    active.resize(kept);
    policy_rngs.resize(kept);
  }
  return done;
}

long TotalSteps(const std::vector<Rollout>& rollouts) {
  long steps = 0;
  for (const Rollout& r : rollouts) steps += r.steps();
  return steps;
}

double RewardPerStep(const std::vector<Rollout>& rollouts) {
  const long steps = TotalSteps(rollouts);
  if (steps == 0) throw std::invalid_argument("RewardPerStep: no steps");
  double total = 0.0;
  for (const Rollout& r : rollouts) total += r.rewards.sum();
  return total / static_cast<double>(steps);
}

double MeanRolloutAverageReward(const std::vector<Rollout>& rollouts) {
  if (rollouts.empty()) throw std::invalid_argument("MeanRolloutAverageReward: no roll-outs");
  double total = 0.0;
  for (const Rollout& r : rollouts) {
    if (r.steps() == 0) throw std::invalid_argument("MeanRolloutAverageReward: empty roll-out");
    total += r.rewards.mean();
  }
  return total / static_cast<double>(rollouts.size());
}

Eigen::MatrixXd ZeroPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> /*rngs*/,
                                bool /*explore*/) const {
  return Eigen::MatrixXd::Zero(features.rows(), action_size_);
}

Eigen::MatrixXd ConstantPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> /*rngs*/,
                                    bool /*explore*/) const {
  return action_.transpose().replicate(features.rows(), 1);
}

Eigen::MatrixXd UniformRandomPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                                         bool explore) const {
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(features.rows(), limit_.size());
  if (!explore) return actions;
  if (static_cast<Eigen::Index>(rngs.size()) != features.rows()) {
    throw std::invalid_argument("UniformRandomPolicy: one random stream per feature row needed");
  }
  for (Eigen::Index i = 0; i < actions.rows(); ++i) {
    for (Eigen::Index k = 0; k < actions.cols(); ++k) {
      actions(i, k) = UniformReal(rngs[i], -limit_[k], limit_[k]);
    }
  }
  return actions;
}

Eigen::MatrixXd SinePolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> /*rngs*/,
                                bool /*explore*/) const {
  if (features.cols() < 1) throw std::invalid_argument("SinePolicy: needs a time feature column");
  const Eigen::VectorXd time_s = features.col(features.cols() - 1);
  Eigen::MatrixXd actions(features.rows(), 1);
  for (Eigen::Index i = 0; i < actions.rows(); ++i) {
    actions(i, 0) = amplitude_ * std::sin(2.0 * std::numbers::pi * frequency_hz_ * time_s[i]);
  }
  return actions;
}

}  // namespace srl::runtime
