// `srl simulate`: runs the pendulum and its camera under a simple policy and writes the
// trajectory as CSV and the camera's frames as PNG files (drawn by
// runtime/report/simulation_pictures.h), to look at the world directly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/core/component.h"
#include "runtime/run/rollout.h"
#include "runtime/sense/camera_config.h"
#include "runtime/world/pendulum_config.h"

namespace srl::runtime {

enum class SimulatePolicy {
  kZero,      // no torque
  kConstant,  // amplitude_nm
  kRandom,    // uniform in [-amplitude_nm, amplitude_nm], independent per step
  kSine,      // amplitude_nm sin(2 pi frequency_hz t), t since the roll-out started
};
std::string_view ToString(SimulatePolicy policy);
/// "zero", "constant", "random", "sine".
std::optional<SimulatePolicy> ParseSimulatePolicy(std::string_view text);

struct SimulateOptions {
  SimulatePolicy policy = SimulatePolicy::kRandom;
  int steps = 200;             // control steps in all, across resets
  double amplitude_nm = 30.0;  // commanded torque scale; the pendulum clips to max_torque
  double frequency_hz = 0.5;
  uint64_t seed = 0;
  std::string output_dir = "simulate";
  int upscale = 10;        // nearest-neighbour factor of frames/frame-NNNN.png
  int sheet_upscale = 4;   // of the contact sheets
  int sheet_columns = 20;  // frames per row of the contact sheets
};

struct SimulateSummary {
  std::vector<std::string> files;  // every file written, in order
  int steps = 0;
  int rollouts = 0;
  int resets = 0;                 // roll-outs ended by the reset coin
  double reward_per_step = 0.0;   // pooled over all steps
  double difference_range = 0.0;  // |difference| mapped to black/white in the sheet
};

/// `steps` control steps of `world` seen by `sensor` under `policy`: roll-outs 0, 1, ... (the
/// streams of RolloutStreams for `seed`), one after another, each cut at the steps still to
/// go and at `max_steps`; `time_feature` appends the time since the roll-out started to the
/// features (open-loop policies).
std::vector<Rollout> RunSimulationRollouts(const Environment& world, const Sensor& sensor,
                                           const Policy& policy, uint64_t seed, long steps,
                                           int max_steps, bool time_feature);
/// Steps, roll-outs, resets and reward per step of `rollouts` (files left empty).
SimulateSummary SummarizeRollouts(const std::vector<Rollout>& rollouts);

/// Runs `steps` control steps of the pendulum seen by its camera. When the reset coin ends a
/// roll-out a new one starts (roll-out indices 0, 1, ... with the streams of RolloutStreams);
/// the last one is cut at the remaining steps. Writes into options.output_dir:
///   trajectory.csv     step,time_s,rollout,theta,thetadot,action,applied_torque,reward,
///                      end_reason: one row per step with the state at its start, the clipped
///                      commanded action and the torque the plant was integrated with (the
///                      clipped action plus the control noise, held over the step);
///   frames/frame-NNNN.png  the image part of the observation at the start of each step,
///                      upscaled; frames-native/frame-NNNN.png the same at sensor resolution;
///   contact_sheet.png  all those frames in a grid;
///   difference_sheet.png  their difference images, 0 at mid-grey (only with `difference`).
/// @throws std::invalid_argument for invalid configurations or options, std::runtime_error
///         when a file cannot be written, NumericalError from the pendulum.
SimulateSummary Simulate(const PendulumConfig& world, const CameraConfig& camera,
                         const SimulateOptions& options);

}  // namespace srl::runtime
