#include "runtime/world/tactile.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "runtime/core/errors.h"
#include "runtime/world/tactile_scene.h"

namespace srl::runtime {
namespace {

constexpr const char* kStage = "world.tactile";

tactile::SceneState ReadScene(const Eigen::Ref<const Eigen::VectorXd>& state) {
  tactile::SceneState scene;
  scene.angles = {state[tactile::kAlpha], state[tactile::kBeta]};
  scene.rates = {state[tactile::kAlphaRate], state[tactile::kBetaRate]};
  scene.finger_position = state.segment<3>(tactile::kFingerPosition);
  scene.finger_velocity = state.segment<3>(tactile::kFingerVelocity);
  return scene;
}

Eigen::VectorXd MakeState(const tactile::WindowResult& window, const Eigen::Vector2d& target,
                          double time_s) {
  const int samples = static_cast<int>(window.samples.size());
  Eigen::VectorXd state(tactile::StateSize(samples));
  state[tactile::kAlpha] = window.end.angles.x();
  state[tactile::kBeta] = window.end.angles.y();
  state[tactile::kAlphaRate] = window.end.rates.x();
  state[tactile::kBetaRate] = window.end.rates.y();
  state.segment<3>(tactile::kFingerPosition) = window.end.finger_position;
  state.segment<3>(tactile::kFingerVelocity) = window.end.finger_velocity;
  state.segment<2>(tactile::kTarget) = target;
  state[tactile::kTime] = time_s;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Index at =
        tactile::kHeaderSize + static_cast<Eigen::Index>(tactile::kSampleSize) * k;
    state.segment<3>(at + tactile::kSampleForce) = window.samples[k].force_n;
    state.segment<3>(at + tactile::kSamplePoint) = window.samples[k].point_m;
  }
  return state;
}

std::string Describe(const Eigen::Ref<const Eigen::VectorXd>& state,
                     const Eigen::Ref<const Eigen::VectorXd>& action) {
  std::ostringstream text;
  text.precision(17);
  text << "action (" << action.transpose() << ") m at (alpha, beta) = (" << state[tactile::kAlpha]
       << ", " << state[tactile::kBeta] << ") rad";
  return text.str();
}

}  // namespace

double TactileReward(double alpha_rad, double beta_rad) {
  const double alpha_deg = alpha_rad * 180.0 / std::numbers::pi;
  const double beta_deg = beta_rad * 180.0 / std::numbers::pi;
  return 60.0 * (std::exp(-(alpha_deg * alpha_deg + beta_deg * beta_deg) / 60.0) - 1.0);
}

TactilePlatform::TactilePlatform(const TactileConfig& config) : config_(config) {
  const std::vector<std::string> problems = config_.Validate();
  if (!problems.empty()) {
    std::string message = "tactile configuration:";
    for (const std::string& problem : problems) message += " " + problem + ";";
    throw std::invalid_argument(message);
  }
}

int TactilePlatform::state_size() const { return config_.state_size(); }

std::vector<std::string> TactilePlatform::state_names() const {
  std::vector<std::string> names = {"alpha",    "beta",     "alpha_rate", "beta_rate", "finger_x",
                                    "finger_y", "finger_z", "finger_vx",  "finger_vy", "finger_vz",
                                    "target_x", "target_y", "time"};
  const char* quantities[tactile::kSampleSize] = {"force_x", "force_y", "force_z",
                                                  "point_x", "point_y", "point_z"};
  for (int k = 0; k < config_.samples_per_window; ++k) {
    for (const char* quantity : quantities) {
      names.push_back("contact" + std::to_string(k) + "_" + quantity);
    }
  }
  return names;
}

Eigen::VectorXd TactilePlatform::action_limit() const {
  return Eigen::VectorXd::Constant(2, config_.max_increment_m);
}

double TactilePlatform::Reward(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  return TactileReward(state[tactile::kAlpha], state[tactile::kBeta]);
}

Eigen::VectorXd TactilePlatform::RestingState(double alpha_rad, double beta_rad) const {
  tactile::SceneState start;
  start.angles = {alpha_rad, beta_rad};
  start.finger_position = tactile::RestingFingerPosition(config_, alpha_rad, beta_rad);
  const Eigen::Vector2d target =
      tactile::HoldingTarget(config_, alpha_rad, beta_rad, start.finger_position);
  const tactile::WindowResult settle =
      tactile::SimulateWindow(config_, start, target, /*hold_pole=*/true);
  return MakeState(settle, target, 0.0);
}

Eigen::VectorXd TactilePlatform::SampleInitialState(Rng& rng) const {
  const double phi = UniformReal(rng, -std::numbers::pi, std::numbers::pi);
  return RestingState(config_.initial_tilt_rad * std::cos(phi),
                      config_.initial_tilt_rad * std::sin(phi));
}

double TactilePlatform::GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  if (state.size() != state_size()) {
    throw std::invalid_argument("tactile: GoalDistance needs a state of " +
                                std::to_string(state_size()) + " values, got " +
                                std::to_string(state.size()));
  }
  return std::hypot(state[tactile::kAlpha], state[tactile::kBeta]);
}

StepResult TactilePlatform::Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                                 const Eigen::Ref<const Eigen::VectorXd>& action,
                                 Rng& /*noise*/) const {
  if (state.size() != state_size() || action.size() != 2) {
    throw std::invalid_argument("tactile: Step needs a state of " + std::to_string(state_size()) +
                                " and an action of 2 values, got " + std::to_string(state.size()) +
                                " and " + std::to_string(action.size()));
  }
  if (!action.allFinite() || !state.allFinite()) {
    throw NumericalError(kStage, "non-finite input: " + Describe(state, action));
  }
  const Eigen::Vector2d clipped =
      action.cwiseMax(-config_.max_increment_m).cwiseMin(config_.max_increment_m);
  // The desired position stays within the workspace disc, so the finger cannot be driven off
  // the top plate (it slips on it first).
  Eigen::Vector2d target = state.segment<2>(tactile::kTarget) + clipped;
  if (target.norm() > config_.workspace_radius_m) {
    target *= config_.workspace_radius_m / target.norm();
  }
  const tactile::WindowResult window =
      tactile::SimulateWindow(config_, ReadScene(state), target, /*hold_pole=*/false);
  StepResult result;
  result.reward = Reward(state);
  result.next_state = MakeState(window, target, state[tactile::kTime] + config_.control_window_s);
  result.clipped_action = clipped;
  result.executed_action = clipped;
  return result;
}

}  // namespace srl::runtime
