// The simulated pendulum of the visual swing-up task: an underpowered rod driven at its pivot,
// integrated by SUNDIALS CVODE with the torque held over each control step.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/core/component.h"
#include "runtime/world/pendulum_config.h"

namespace srl::runtime {

/// State (theta, thetadot): theta = 0 upright, pi hanging, positive torque accelerates theta
/// positively. Equation of motion (docs/algorithms.md 8, with g l m as printed):
///   thetaddot = (g l m sin(theta) + a_exec - k thetadot) / (m l^2 / 3).
/// The returned theta is continuous (never wrapped), so trajectories have no jumps; only the
/// reward wraps it.
class Pendulum : public Environment {
 public:
  /// @throws std::invalid_argument if config.Validate() reports problems.
  explicit Pendulum(const PendulumConfig& config);

  static constexpr int kStateSize = 2;   // (theta, thetadot)
  static constexpr int kActionSize = 1;  // torque

  std::string_view kind() const override { return "pendulum"; }
  int state_size() const override { return kStateSize; }
  int action_size() const override { return kActionSize; }
  std::vector<std::string> state_names() const override { return {"theta", "thetadot"}; }
  Eigen::VectorXd action_limit() const override;
  double dt_s() const override { return config_.dt_s; }
  double reset_probability() const override { return config_.reset_probability; }
  /// Draws the angle per config.start (uniform: one uniform, otherwise one normal).
  Eigen::VectorXd SampleInitialState(Rng& rng) const override;
  /// |theta| from upright, wrapped to [0, pi].
  double GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const override;
  /// a_exec = clip(a) + N(0, control_noise^2): exactly one normal drawn from `noise` per step,
  /// held over dt. The reward is that of the state at the start and the clipped action.
  /// @throws NumericalError ("world.pendulum") for a non-finite state or action or when
  ///         CVODE fails; std::invalid_argument for wrong vector sizes.
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                  const Eigen::Ref<const Eigen::VectorXd>& action, Rng& noise) const override;

  /// r = -angle_weight wrap(theta)^2 - velocity_weight thetadot^2 - action_weight a^2.
  double Reward(const Eigen::Ref<const Eigen::VectorXd>& state, double clipped_action) const;
  /// State after `duration_s` under the constant executed torque, by CVODE (no noise drawn).
  /// @throws NumericalError as Step; std::invalid_argument for a negative duration.
  Eigen::Vector2d Integrate(const Eigen::Ref<const Eigen::VectorXd>& state, double torque_nm,
                            double duration_s) const;
  /// Time derivative of the state under a constant torque.
  Eigen::Vector2d Derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                             double torque_nm) const;
  /// Mechanical energy (m l^2 / 6) thetadot^2 + g l m cos(theta): constant without friction
  /// and torque, since the gravity torque g l m sin(theta) is -dV/dtheta.
  double Energy(const Eigen::Ref<const Eigen::VectorXd>& state) const;
  int max_steps() const { return config_.max_steps; }
  const PendulumConfig& config() const { return config_; }

 private:
  PendulumConfig config_;
};

}  // namespace srl::runtime
