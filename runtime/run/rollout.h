// Roll-out collection shared by training and evaluation: many roll-outs stepped in lockstep,
// each drawing from its own random streams, plus reward summaries and simple policies.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "runtime/core/component.h"
#include "runtime/core/random.h"

namespace srl::runtime {

/// The independent random streams of one roll-out. Roll-out `index` under `seed` gets the
/// child seed DeriveSeed(seed, index) and from it one named stream per purpose, so adding a
/// purpose or a roll-out never perturbs the others.
struct RolloutStreams {
  Rng initial_state;  // "initial_state"
  Rng reset_coin;     // "reset_coin"
  Rng control_noise;  // "control_noise"
  Rng sensor_noise;   // "sensor_noise"
  Rng policy_noise;   // "policy_noise"

  static RolloutStreams For(uint64_t seed, uint64_t index);
};

/// One roll-out of T steps. Row t of `states`/`observations` is the state/observation before
/// step t; the last row (T) is the state reached by the final step, recorded before the reset.
struct Rollout {
  uint64_t index = 0;                       // roll-out index: which streams it used
  Eigen::MatrixXd states;                   // (T+1) x S, true environment state
  Eigen::MatrixXd observations;             // (T+1) x O
  Eigen::MatrixXd actions;                  // T x A, clipped commanded actions
  Eigen::MatrixXd sampled_actions;          // T x A, the policy's draws before clipping
  /// T x A mean and std of the policy's action distribution at each step (Policy::
  /// Distribution), when RolloutOptions::record_distribution was set and the policy is
  /// Gaussian; 0 x 0 otherwise.
  Eigen::MatrixXd policy_mean;
  Eigen::MatrixXd policy_std;
  Eigen::MatrixXd executed_actions;         // T x A, what the plant received (with control noise)
  Eigen::VectorXd rewards;                  // T, reward of (state t, action t)
  EndReason end_reason = EndReason::kNone;  // kReset (the reset coin) or kStepLimit

  int steps() const { return static_cast<int>(rewards.size()); }
};

/// Observation batch (one row per active roll-out) -> feature batch with the same rows.
using Featurizer = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;
/// Features = observations (the raw representation).
Featurizer IdentityFeaturizer();

struct RolloutOptions {
  uint64_t seed = 0;         // stream seed, e.g. the evaluation seed
  uint64_t first_index = 0;  // roll-outs first_index .. first_index + count - 1
  int count = 1;
  bool explore = true;   // passed to Policy::Act
  int max_steps = 1000;  // truncation (EndReason::kStepLimit)
  /// Append a column with the time since the roll-out started (s) to the features, for
  /// open-loop policies such as SinePolicy.
  bool append_time_feature = false;
  /// Record the policy's action distribution at every step (Rollout::policy_mean/std).
  bool record_distribution = false;
};

/// Collects options.count roll-outs in lockstep: at every step the observations of all active
/// roll-outs are featurized in one call and the policy acts on one feature matrix; finished
/// roll-outs drop out. After each step the roll-out ends with probability
/// env.reset_probability() (its reset coin), else at max_steps. Output is in index order and
/// bit-identical for the same inputs; with row-independent featurizer and policy it equals
/// collecting each roll-out alone.
/// @throws std::invalid_argument for mismatched sizes or options; NumericalError from the
///         environment propagates.
std::vector<Rollout> CollectRollouts(const Environment& env, const Sensor& sensor,
                                     const Featurizer& featurize, const Policy& policy,
                                     const RolloutOptions& options);

/// Pooled average reward per step: sum of all rewards / number of steps (docs/algorithms.md 7).
/// @throws std::invalid_argument when there are no steps.
double RewardPerStep(const std::vector<Rollout>& rollouts);
/// Mean over roll-outs of each roll-out's average reward per step.
/// @throws std::invalid_argument when there are no roll-outs.
double MeanRolloutAverageReward(const std::vector<Rollout>& rollouts);
/// Total number of steps.
long TotalSteps(const std::vector<Rollout>& rollouts);

/// Always zero.
class ZeroPolicy : public Policy {
 public:
  explicit ZeroPolicy(int action_size = 1) : action_size_(action_size) {}
  int action_size() const override { return action_size_; }
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;

 private:
  int action_size_;
};

/// Always `action`.
class ConstantPolicy : public Policy {
 public:
  explicit ConstantPolicy(Eigen::VectorXd action) : action_(std::move(action)) {}
  int action_size() const override { return static_cast<int>(action_.size()); }
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;

 private:
  Eigen::VectorXd action_;
};

/// Independent uniform draws in [-limit, limit] per dimension (one per dimension and row,
/// in order); with explore = false its mean, zero.
class UniformRandomPolicy : public Policy {
 public:
  explicit UniformRandomPolicy(Eigen::VectorXd limit) : limit_(std::move(limit)) {}
  int action_size() const override { return static_cast<int>(limit_.size()); }
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;

 private:
  Eigen::VectorXd limit_;
};

/// Open loop, one dimension: amplitude sin(2 pi frequency_hz t), with t read from the last
/// feature column (RolloutOptions::append_time_feature). Draws nothing.
class SinePolicy : public Policy {
 public:
  SinePolicy(double amplitude, double frequency_hz)
      : amplitude_(amplitude), frequency_hz_(frequency_hz) {}
  int action_size() const override { return 1; }
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;

 private:
  double amplitude_;
  double frequency_hz_;
};

}  // namespace srl::runtime
