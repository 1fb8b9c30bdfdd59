#include "runtime/run/rollout.h"

#include <cmath>
#include <memory>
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
  std::vector<double> states, observations, actions, sampled_actions, executed_actions, rewards;
  std::vector<double> policy_mean, policy_std;
};

void Append(std::vector<double>& rows, const Eigen::VectorXd& row) {
  rows.insert(rows.end(), row.data(), row.data() + row.size());
}

Eigen::MatrixXd ToMatrix(const std::vector<double>& rows, Eigen::Index cols) {
  const Eigen::Index count = cols == 0 ? 0 : static_cast<Eigen::Index>(rows.size()) / cols;
  return Eigen::Map<const RowMajorMatrix>(rows.data(), count, cols);
}

struct Sizes {
  int state = 0;
  int observation = 0;
  int action = 0;
};

Rollout Finish(const ActiveRollout& active, uint64_t index, EndReason reason, const Sizes& sizes) {
  Rollout rollout;
  rollout.index = index;
  rollout.states = ToMatrix(active.states, sizes.state);
  rollout.observations = ToMatrix(active.observations, sizes.observation);
  rollout.actions = ToMatrix(active.actions, sizes.action);
  rollout.sampled_actions = ToMatrix(active.sampled_actions, sizes.action);
  if (!active.policy_mean.empty()) {
    rollout.policy_mean = ToMatrix(active.policy_mean, sizes.action);
    rollout.policy_std = ToMatrix(active.policy_std, sizes.action);
  }
  rollout.executed_actions = ToMatrix(active.executed_actions, sizes.action);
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

// One step of one roll-out: act, observe, record, then toss its reset coin.
EndReason StepOne(const Environment& env, const Sensor& sensor,
                  const Eigen::Ref<const Eigen::VectorXd>& action, int step,
                  const RolloutOptions& options, ActiveRollout& a) {
  const StepResult result = env.Step(a.state, action, a.streams.control_noise);
  a.observation = sensor.Observe(result.next_state, a.state, a.streams.sensor_noise);
  a.state = result.next_state;
  Append(a.states, a.state);
  Append(a.observations, a.observation);
  Append(a.actions, result.clipped_action);
  Append(a.sampled_actions, action);
  Append(a.executed_actions, result.executed_action);
  a.rewards.push_back(result.reward);
  // The coin is tossed after every step, also the last one allowed, so its stream does not
  // depend on max_steps.
  if (Bernoulli(a.streams.reset_coin, env.reset_probability())) return EndReason::kReset;
  if (step + 1 >= options.max_steps) return EndReason::kStepLimit;
  return EndReason::kNone;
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
  const Sizes sizes{env.state_size(), sensor.observation_size(), env.action_size()};

  // Heap-allocated so that dropping a finished roll-out moves a pointer, not five engines.
  std::vector<std::unique_ptr<ActiveRollout>> active;
  std::vector<Rng> policy_rngs;  // row i of the batch draws from policy_rngs[i]
  for (int i = 0; i < options.count; ++i) {
    auto a = std::make_unique<ActiveRollout>();
    a->slot = static_cast<size_t>(i);
    a->streams = RolloutStreams::For(options.seed, options.first_index + a->slot);
    a->state = env.SampleInitialState(a->streams.initial_state);
    a->observation = sensor.Observe(a->state, a->state, a->streams.sensor_noise);
    Append(a->states, a->state);
    Append(a->observations, a->observation);
    policy_rngs.push_back(a->streams.policy_noise);
    active.push_back(std::move(a));
  }

  std::vector<Rollout> done(active.size());
  std::vector<bool> finished;
  Eigen::MatrixXd batch;
  for (int step = 0; !active.empty(); ++step) {
    const Eigen::Index n = static_cast<Eigen::Index>(active.size());
    batch.resize(n, sizes.observation);
    for (Eigen::Index i = 0; i < n; ++i) batch.row(i) = active[i]->observation.transpose();
    Eigen::MatrixXd features = featurize(batch);
    CheckRows(features, n, -1, "featurizer");
    if (options.append_time_feature) {
      features.conservativeResize(Eigen::NoChange, features.cols() + 1);
      features.col(features.cols() - 1).setConstant(step * env.dt_s());
    }
    const Eigen::MatrixXd actions = policy.Act(features, policy_rngs, options.explore);
    CheckRows(actions, n, sizes.action, "policy");
    Eigen::MatrixXd mean, spread;
    const bool described =
        options.record_distribution && policy.Distribution(features, &mean, &spread);
    if (described) {
      CheckRows(mean, n, sizes.action, "policy distribution");
      CheckRows(spread, n, sizes.action, "policy distribution");
    }

    finished.assign(active.size(), false);
    for (size_t i = 0; i < active.size(); ++i) {
      ActiveRollout& a = *active[i];
      if (described) {
        Append(a.policy_mean, mean.row(i).transpose());
        Append(a.policy_std, spread.row(i).transpose());
      }
      const EndReason reason = StepOne(env, sensor, actions.row(i).transpose(), step, options, a);
      if (reason == EndReason::kNone) continue;
      done[a.slot] = Finish(a, options.first_index + a.slot, reason, sizes);
      finished[i] = true;
    }
    // Drop finished roll-outs by moving the last row into their place (from the back, so
    // the row moved in is always unfinished). The order is deterministic.
    for (size_t i = active.size(); i-- > 0;) {
      if (!finished[i]) continue;
      active[i] = std::move(active.back());
      policy_rngs[i] = policy_rngs.back();
      active.pop_back();
      policy_rngs.pop_back();
    }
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
