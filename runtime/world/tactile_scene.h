// The Bullet scene of the tactile task, behind a Bullet-free interface: one control window of
// physics from a plain state, with the contact between fingertip and pole sampled on the way.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "runtime/world/tactile_config.h"
#include "runtime/world/tactile_state.h"

namespace srl::runtime::tactile {

/// The mechanical state the physics continues from (the first 10 state values).
struct SceneState {
  Eigen::Vector2d angles = Eigen::Vector2d::Zero();           // (alpha, beta), rad
  Eigen::Vector2d rates = Eigen::Vector2d::Zero();            // rad/s
  Eigen::Vector3d finger_position = Eigen::Vector3d::Zero();  // tip-sphere centre, m
  Eigen::Vector3d finger_velocity = Eigen::Vector3d::Zero();  // m/s
};

struct WindowResult {
  SceneState end;
  std::vector<ContactSample> samples;  // config.samples_per_window, oldest first
};

/// Simulates one control window: a fresh Bullet world is built from `start`, stepped
/// config.substeps_per_window() times with the end-effector servo pulling toward
/// (target_xy, DriveTargetHeight(config)), and destroyed. Sample k is the mean contact force of
/// the substeps in [k, k + 1) * window / samples, and the force-weighted mean contact point.
/// With `hold_pole` the pole is fixed at its start pose (used to settle the finger at reset).
/// The result depends on nothing but the arguments.
/// @throws NumericalError ("world.tactile") when the simulation produces non-finite values.
WindowResult SimulateWindow(const TactileConfig& config, const SceneState& start,
                            const Eigen::Vector2d& target_xy, bool hold_pole);

/// Height of the servo's z target for the tip-sphere centre: touching the upright pole's top
/// minus preload / normal stiffness, so the servo presses with the preload on the upright pole.
double DriveTargetHeight(const TactileConfig& config);

/// Unit pole axis R_x(alpha) R_y(beta) e_z = (sin b, -sin a cos b, cos a cos b).
Eigen::Vector3d PoleAxis(double alpha, double beta);

/// Tip-sphere centre of a fingertip touching the centre of the top plate of a pole at
/// (alpha, beta): (pole_height + radius) along the pole axis.
Eigen::Vector3d RestingFingerPosition(const TactileConfig& config, double alpha, double beta);

/// Servo target (x, y) under which a finger at `finger_position` holds the pole at rest at
/// (alpha, beta): the torques of spring, gravity and the finger's push about both joint axes
/// cancel (joint friction left out). Contact at the plate centre.
Eigen::Vector2d HoldingTarget(const TactileConfig& config, double alpha, double beta,
                              const Eigen::Vector3d& finger_position);

}  // namespace srl::runtime::tactile
