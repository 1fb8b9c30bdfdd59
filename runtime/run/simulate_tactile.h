// `srl simulate` for the tactile task: the platform, pole and fingertip under a simple policy,
// drawn from the side and from the front, and the electrode readings over time as a picture
// (drawn by runtime/report/simulation_pictures.h).
#pragma once

#include <cstdint>
#include <string>

#include "runtime/run/simulate.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/tactile_config.h"

namespace srl::runtime {

struct TactileSimulateOptions {
  /// kZero, kConstant (+x), kRandom (uniform per axis); kSine moves the target on a circle
  /// (x = A sin, y = A cos of 2 pi frequency t).
  SimulatePolicy policy = SimulatePolicy::kRandom;
  int steps = 100;
  /// Action scale as a fraction of the world's max_increment (actions are clipped to it).
  double amplitude = 1.0;
  double frequency_hz = 0.5;
  uint64_t seed = 0;
  std::string output_dir = "simulate";
  int frame_height_px = 360;  // each view; frames are two views side by side
};

/// Runs `steps` control steps of the platform felt by its electrode array, starting a new
/// roll-out after each reset, and writes into options.output_dir:
///   trajectory.csv  step,time_s,rollout,alpha_deg,beta_deg,finger_x_mm,finger_y_mm,
///                   finger_z_mm,action_x_mm,action_y_mm,reward,end_reason (state at the start
///                   of the step, clipped action);
///   frames/frame-NNNN.png  the scene at the start of each step: side view (x-z, roll of the
///                   pole seen as its x lean) and front view (y-z), pole, top plate, fingertip
///                   capsule, and the mean contact force of the last window as an arrow;
///   electrodes.png  the readings over time: one row per electrode, one column per sample
///                   (12 per step), colour from low to high, white lines between roll-outs.
/// @throws std::invalid_argument for invalid options, std::runtime_error when a file cannot be
///         written, NumericalError from the world.
SimulateSummary SimulateTactile(const TactileConfig& world, const TactileArrayConfig& sensor,
                                const TactileSimulateOptions& options);

}  // namespace srl::runtime
