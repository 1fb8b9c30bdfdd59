#include "runtime/run/simulate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/run/rollout.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/image_io.h"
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

std::string FrameName(long step, long steps) {
  const size_t digits = std::max<size_t>(4, std::to_string(steps - 1).size());
  std::string number = std::to_string(step);
  number.insert(0, digits - std::min(digits, number.size()), '0');
  return "frame-" + number + ".png";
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

  std::vector<Image> images, differences;
  PngOptions frame_options;
  frame_options.upscale = options.upscale;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t) {
      const Eigen::VectorXd observation = r.observations.row(t).transpose();
      images.push_back(camera.ImagePart(observation));
      if (camera_config.difference) differences.push_back(camera.DifferencePart(observation));
      const std::string name = FrameName(static_cast<long>(images.size()) - 1, summary.steps);
      const std::string path = (folder / "frames" / name).string();
      WritePng(images.back(), path, frame_options);
      summary.files.push_back(path);
      // The same frame at the sensor's own resolution: what the encoder is given.
      const std::string native = (folder / "frames-native" / name).string();
      WritePng(images.back(), native);
      summary.files.push_back(native);
    }
  }

  ContactSheetOptions sheet;
  sheet.columns = options.sheet_columns;
  sheet.png.upscale = options.sheet_upscale;
  const std::string sheet_path = (folder / "contact_sheet.png").string();
  WriteContactSheet(images, sheet_path, sheet);
  summary.files.push_back(sheet_path);
  if (camera_config.difference) {
    // Differences are small next to the image: map the largest one to black/white.
    double largest = 0.0;
    for (const Image& d : differences) largest = std::max(largest, d.pixels.abs().maxCoeff());
    summary.difference_range = std::max(largest, 1e-12);
    sheet.png.is_signed = true;
    sheet.png.range = summary.difference_range;
    const std::string difference_path = (folder / "difference_sheet.png").string();
    WriteContactSheet(differences, difference_path, sheet);
    summary.files.push_back(difference_path);
  }
  return summary;
}

}  // namespace srl::runtime
