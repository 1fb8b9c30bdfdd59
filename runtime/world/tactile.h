// The simulated tactile task (the paper, III-A, Fig. 3): a fingertip on a position-controlled
// end-effector rests on a pole that tilts in roll and pitch; simulated with Bullet.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/core/component.h"
#include "runtime/world/tactile_config.h"
#include "runtime/world/tactile_state.h"

namespace srl::runtime {

/// State (tactile_state.h): alpha, beta, their rates, fingertip position and velocity, the
/// desired (x, y), the time since the roll-out started, and the contact samples of the last
/// control window (samples_per_window x [force on the fingertip, contact point]).
/// Action: increments of the desired (x, y) in metres, clipped to +-max_increment per axis and
/// held for the control window (the desired position is kept within workspace_radius).
/// Each Step builds a fresh Bullet world from the state, so the same state and action give
/// bit-identical results in any order, on any object, in any number of roll-outs.
class TactilePlatform : public Environment {
 public:
  /// @throws std::invalid_argument if config.Validate() reports problems.
  explicit TactilePlatform(const TactileConfig& config);

  static constexpr int kActionSize = 2;  // increments of the desired (x, y)

  std::string_view kind() const override { return "tactile"; }
  int state_size() const override;
  int action_size() const override { return kActionSize; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd action_limit() const override;
  double dt_s() const override { return config_.control_window_s; }
  double reset_probability() const override { return config_.reset_probability; }
  /// Tilt initial_tilt in a uniformly random direction phi (one uniform drawn):
  /// (alpha, beta) = initial_tilt (cos phi, sin phi), at rest. The fingertip rests on the
  /// plate centre with the servo target that holds the pole there; one control window with
  /// the pole held fixed settles the finger and provides the first contact samples.
  /// @throws NumericalError as Step.
  Eigen::VectorXd SampleInitialState(Rng& rng) const override;
  /// sqrt(alpha^2 + beta^2): the pole's distance from the centre in the measure of the
  /// reward (the paper's "within 1 degree").
  double GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  /// Draws nothing from `noise` (the servo is noise-free). The reward is that of the state at
  /// the start of the step.
  /// @throws std::invalid_argument for wrong sizes; NumericalError ("world.tactile") for a
  ///         non-finite state or action or a diverging simulation.
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                  const Eigen::Ref<const Eigen::VectorXd>& action, Rng& noise) const override;

  /// r = 60 (exp(-(alpha^2 + beta^2) / 60) - 1) with the angles in degrees.
  double Reward(const Eigen::Ref<const Eigen::VectorXd>& state) const;
  /// The state at rest at (alpha, beta) with the finger holding the pole there (settled).
  /// @throws NumericalError as Step.
  Eigen::VectorXd RestingState(double alpha_rad, double beta_rad) const;
  int max_steps() const { return config_.max_steps; }
  const TactileConfig& config() const { return config_; }

 private:
  TactileConfig config_;
};

/// The reward of the paper, III-A for angles in radians: 60 (exp(-(a^2 + b^2) / 60) - 1), a and b
/// in degrees.
double TactileReward(double alpha_rad, double beta_rad);

}  // namespace srl::runtime
