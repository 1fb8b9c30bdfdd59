// The interfaces between run-time stages. Components hold only configuration: every
// stepping method is const and takes its randomness explicitly. Batches are matrices
// with one sample per row.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/core/random.h"

namespace srl::runtime {

/// Why a roll-out ended after a step (Gymnasium's terminated / truncated).
enum class EndReason { kNone, kReset, kStepLimit };
std::string_view ToString(EndReason reason);

struct StepResult {
  Eigen::VectorXd next_state;
  /// Commanded action after clipping to the limit: what rewards and learning use.
  Eigen::VectorXd clipped_action;
  /// What the plant received: clipped action plus control noise.
  Eigen::VectorXd executed_action;
  /// Reward for (state, clipped_action), computed from the true state.
  double reward = 0.0;
};

/// Dynamics and reward; knows nothing of sensors.
class Environment {
 public:
  virtual ~Environment() = default;
  virtual std::string_view kind() const = 0;
  virtual int state_size() const = 0;
  virtual int action_size() const = 0;
  /// Names of the state components, in order (CSV headers, records).
  virtual std::vector<std::string> state_names() const = 0;
  /// Commanded actions are clipped to [-action_limit, action_limit] per dimension.
  virtual Eigen::VectorXd action_limit() const = 0;
  /// Length of one control step.
  virtual double dt_s() const = 0;
  /// Probability that a roll-out ends after any step (the reset MDP's 1 - gamma).
  virtual double reset_probability() const = 0;
  virtual Eigen::VectorXd SampleInitialState(Rng& rng) const = 0;
  /// How far `state` is from the task's goal, in radians (0 at the goal): what the
  /// final-policy record reports. Never given to a policy.
  virtual double GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const = 0;
  /// Advances `state` by one control step under the commanded `action`; `noise` drives the
  /// control noise. Does not modify *this.
  /// @throws NumericalError when the integrator fails (message names step input and state).
  virtual StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const Eigen::Ref<const Eigen::VectorXd>& action, Rng& noise) const = 0;
};

/// World state (and the state one step before) -> observation vector.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual std::string_view kind() const = 0;
  virtual int observation_size() const = 0;
  /// `before` is the state one control step earlier; at the start of a roll-out it equals `now`.
  virtual Eigen::VectorXd Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                                  const Eigen::Ref<const Eigen::VectorXd>& before,
                                  Rng& noise) const = 0;
};

/// Features -> actions, for a batch of roll-outs stepped in lockstep.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual int action_size() const = 0;
  /// One action row per feature row. Row i draws its exploration noise from rngs[i] only.
  /// With explore = false the policy returns its mean action and draws nothing.
  virtual Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                              bool explore) const = 0;
  /// For a policy that draws each action dimension from an independent Gaussian: its mean and
  /// std at every feature row (rows x action_size), before any clipping. Draws nothing.
  /// Returns false, writing nothing, for any other policy.
  virtual bool Distribution(const Eigen::MatrixXd& /*features*/, Eigen::MatrixXd* /*mean*/,
                            Eigen::MatrixXd* /*std*/) const {
    return false;
  }
};

}  // namespace srl::runtime
