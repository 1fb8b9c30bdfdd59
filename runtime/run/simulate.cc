#include "runtime/run/simulate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/simulation_pictures.h"
#include "runtime/run/rollout.h"
#include "runtime/sense/camera.h"
#include "runtime/world/pendulum.h"

namespace srl::runtime {
namespace {

constexpr SimulatePolicy kPolicies[] = {SimulatePolicy::kZero, SimulatePolicy::kConstant,
                                        SimulatePolicy::kRandom, SimulatePolicy::kSine};

std::unique_ptr<Policy> MakePolicy(const SimulateOptions& options) {
  switch (options.policy) {
    case SimulatePolicy::kZero:
      return std::make_unique<ZeroPolicy>(1);
    case SimulatePolicy::kConstant:
      return std::make_unique<ConstantPolicy>(Eigen::VectorXd::Constant(1, options.amplitude_nm));
    case SimulatePolicy::kRandom:
      return std::make_unique<UniformRandomPolicy>(
          Eigen::VectorXd::Constant(1, std::abs(options.amplitude_nm)));
    case SimulatePolicy::kSine:
      return std::make_unique<SinePolicy>(options.amplitude_nm, options.frequency_hz);
  }
  throw std::logic_error("simulate: unknown policy");
}

void CheckOptions(const SimulateOptions& options) {
  if (options.steps < 1 || options.upscale < 1 || options.sheet_upscale < 1 ||
      options.sheet_columns < 1 || options.output_dir.empty() ||
      !std::isfinite(options.amplitude_nm) || !std::isfinite(options.frequency_hz)) {
    throw std::invalid_argument(
        "simulate: need steps, upscale, sheet_upscale, sheet_columns >= 1, an output folder "
        "and finite amplitude and frequency");
  }
}

// `applied_torque` is what the plant was integrated with over the step (the clipped action
// plus the control noise), so the next row of the same roll-out can be checked against any
// integrator of the documented dynamics.
std::string TrajectoryCsv(const std::vector<Rollout>& rollouts, double dt_s) {
  std::string csv = "step,time_s,rollout,theta,thetadot,action,applied_torque,reward,end_reason\n";
  char line[256];
  long step = 0;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t, ++step) {
      const EndReason reason = t + 1 == r.steps() ? r.end_reason : EndReason::kNone;
      std::snprintf(line, sizeof line, "%ld,%.6f,%llu,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", step,
                    step * dt_s, static_cast<unsigned long long>(r.index), r.states(t, 0),
                    r.states(t, 1), r.actions(t, 0), r.executed_actions(t, 0), r.rewards[t],
                    std::string(ToString(reason)).c_str());
      csv += line;
    }
  }
  return csv;
}


}  // namespace

std::vector<Rollout> RunSimulationRollouts(const Environment& world, const Sensor& sensor,
                                           const Policy& policy, uint64_t seed, long steps,
                                           int max_steps, bool time_feature) {
  std::vector<Rollout> rollouts;
  long remaining = steps;
  for (uint64_t index = 0; remaining > 0; ++index) {
    RolloutOptions rollout_options;
    rollout_options.seed = seed;
    rollout_options.first_index = index;
    rollout_options.count = 1;
    rollout_options.max_steps = static_cast<int>(std::min<long>(max_steps, remaining));
    rollout_options.append_time_feature = time_feature;
    rollouts.push_back(
        CollectRollouts(world, sensor, IdentityFeaturizer(), policy, rollout_options).front());
    remaining -= rollouts.back().steps();
  }
  return rollouts;
}

SimulateSummary SummarizeRollouts(const std::vector<Rollout>& rollouts) {
  SimulateSummary summary;
  summary.rollouts = static_cast<int>(rollouts.size());
  summary.steps = static_cast<int>(TotalSteps(rollouts));
  summary.reward_per_step = RewardPerStep(rollouts);
  for (const Rollout& r : rollouts) summary.resets += r.end_reason == EndReason::kReset;
  return summary;
}

std::string_view ToString(SimulatePolicy policy) {
  switch (policy) {
    case SimulatePolicy::kZero:
      return "zero";
    case SimulatePolicy::kConstant:
      return "constant";
    case SimulatePolicy::kRandom:
      return "random";
    case SimulatePolicy::kSine:
      return "sine";
  }
  return "unknown";
}

std::optional<SimulatePolicy> ParseSimulatePolicy(std::string_view text) {
  for (SimulatePolicy policy : kPolicies) {
    if (text == ToString(policy)) return policy;
  }
  return std::nullopt;
}

SimulateSummary Simulate(const PendulumConfig& world, const CameraConfig& camera_config,
                         const SimulateOptions& options) {
  CheckOptions(options);
  const Pendulum pendulum(world);
  const Camera camera(camera_config);
  const std::unique_ptr<Policy> policy = MakePolicy(options);
  const std::vector<Rollout> rollouts =
      RunSimulationRollouts(pendulum, camera, *policy, options.seed, options.steps,
                            pendulum.max_steps(), options.policy == SimulatePolicy::kSine);
  SimulateSummary summary = SummarizeRollouts(rollouts);

  const std::filesystem::path folder(options.output_dir);
  const std::string csv_path = (folder / "trajectory.csv").string();
  WriteFileAtomically(csv_path, TrajectoryCsv(rollouts, pendulum.dt_s()));
  summary.files.push_back(csv_path);

  // The camera's view at the start of each step; the pictures are drawn by report/.
  std::vector<Image> images, differences;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t) {
      const Eigen::VectorXd observation = r.observations.row(t).transpose();
      images.push_back(camera.ImagePart(observation));
      if (camera_config.difference) differences.push_back(camera.DifferencePart(observation));
    }
  }
  CameraFramesOptions pictures;
  pictures.upscale = options.upscale;
  pictures.sheet_upscale = options.sheet_upscale;
  pictures.sheet_columns = options.sheet_columns;
  const std::vector<std::string> files = WriteCameraFrames(
      images, differences, options.output_dir, pictures, &summary.difference_range);
  summary.files.insert(summary.files.end(), files.begin(), files.end());
  return summary;
}

}  // namespace srl::runtime
