#include "runtime/run/simulate_tactile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/simulation_pictures.h"
#include "runtime/run/rollout.h"
#include "runtime/world/tactile.h"

namespace srl::runtime {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Open loop: the target moves on a circle of radius amplitude (x = A sin, y = A cos), as
// increments; t is read from the last feature column.
class CirclePolicy : public Policy {
 public:
  CirclePolicy(double amplitude_m, double frequency_hz, double dt_s)
      : amplitude_m_(amplitude_m), frequency_hz_(frequency_hz), dt_s_(dt_s) {}
  int action_size() const override { return 2; }
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng>, bool) const override {
    Eigen::MatrixXd out(features.rows(), 2);
    const double w = 2.0 * M_PI * frequency_hz_;
    for (Eigen::Index i = 0; i < features.rows(); ++i) {
      const double t = features(i, features.cols() - 1);
      // The increment that moves a point on the circle from t to t + dt.
      out(i, 0) = amplitude_m_ * (std::sin(w * (t + dt_s_)) - std::sin(w * t));
      out(i, 1) = amplitude_m_ * (std::cos(w * (t + dt_s_)) - std::cos(w * t));
    }
    return out;
  }

 private:
  double amplitude_m_, frequency_hz_, dt_s_;
};

std::unique_ptr<Policy> MakeTactilePolicy(const TactileSimulateOptions& options,
                                          const TactilePlatform& world) {
  const double scale = options.amplitude * world.config().max_increment_m;
  switch (options.policy) {
    case SimulatePolicy::kZero:
      return std::make_unique<ConstantPolicy>(Eigen::VectorXd::Zero(2));
    case SimulatePolicy::kConstant:
      return std::make_unique<ConstantPolicy>(Eigen::Vector2d(scale, 0.0));
    case SimulatePolicy::kRandom:
      return std::make_unique<UniformRandomPolicy>(Eigen::VectorXd::Constant(2, scale));
    case SimulatePolicy::kSine:
      // A circle of radius 10 increments: wide enough to tilt the pole visibly.
      return std::make_unique<CirclePolicy>(10.0 * scale, options.frequency_hz, world.dt_s());
  }
  throw std::logic_error("simulate: unknown policy");
}

// The mean contact force (N) on the fingertip over the last window, and the mean contact
// point (m, from the tip-sphere centre) of the samples that touched.
std::pair<Eigen::Vector3d, Eigen::Vector3d> MeanContact(const Eigen::VectorXd& state,
                                                        int samples) {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), point = Eigen::Vector3d::Zero();
  int touching = 0;
  for (int k = 0; k < samples; ++k) {
    const int base = tactile::kHeaderSize + tactile::kSampleSize * k;
    force += state.segment<3>(base + tactile::kSampleForce) / samples;
    const Eigen::Vector3d p = state.segment<3>(base + tactile::kSamplePoint);
    if (p.squaredNorm() > 0.0) point += p, ++touching;
  }
  if (touching > 0) point /= touching;
  return {force, point};
}

// The scene in `state` (the world state at the start of a step), as report/ draws it.
TactileSceneMoment SceneMoment(const Eigen::VectorXd& state, double reward) {
  TactileSceneMoment moment;
  moment.time_s = state[tactile::kTime];
  moment.alpha_rad = state[tactile::kAlpha];
  moment.beta_rad = state[tactile::kBeta];
  moment.fingertip_m = state.segment<3>(tactile::kFingerPosition);
  const auto [force, point] = MeanContact(state, (static_cast<int>(state.size()) -
                                                  tactile::kHeaderSize) / tactile::kSampleSize);
  moment.contact_force_n = force;
  moment.contact_point_m = point;
  moment.reward = reward;
  return moment;
}

TactileSceneGeometry SceneGeometry(const TactileConfig& c) {
  TactileSceneGeometry geometry;
  geometry.pole_height_m = c.pole_height_m;
  geometry.pole_radius_m = c.pole_radius_m;
  geometry.top_plate_radius_m = c.top_plate_radius_m;
  geometry.top_plate_thickness_m = c.top_plate_thickness_m;
  geometry.fingertip_diameter_m = c.fingertip_diameter_m;
  geometry.fingertip_length_m = c.fingertip_length_m;
  return geometry;
}

std::string TrajectoryCsv(const std::vector<Rollout>& rollouts, double dt_s) {
  std::string csv =
      "step,time_s,rollout,alpha_deg,beta_deg,finger_x_mm,finger_y_mm,finger_z_mm,action_x_mm,"
      "action_y_mm,reward,end_reason\n";
  char line[320];
  long step = 0;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t, ++step) {
      const EndReason reason = t + 1 == r.steps() ? r.end_reason : EndReason::kNone;
      const auto& s = r.states;
      const int f = tactile::kFingerPosition;
      std::snprintf(line, sizeof line, "%ld,%.6f,%llu,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.10g,%s\n",
                    step, step * dt_s, static_cast<unsigned long long>(r.index),
                    s(t, tactile::kAlpha) * kRadToDeg, s(t, tactile::kBeta) * kRadToDeg,
                    1e3 * s(t, f), 1e3 * s(t, f + 1), 1e3 * s(t, f + 2), 1e3 * r.actions(t, 0),
                    1e3 * r.actions(t, 1), r.rewards[t], std::string(ToString(reason)).c_str());
      csv += line;
    }
  }
  return csv;
}

}  // namespace

SimulateSummary SimulateTactile(const TactileConfig& world_config,
                                const TactileArrayConfig& sensor_config,
                                const TactileSimulateOptions& options) {
  if (options.steps < 1 || options.frame_height_px < 60 || options.output_dir.empty() ||
      !std::isfinite(options.amplitude) || !std::isfinite(options.frequency_hz)) {
    throw std::invalid_argument(
        "simulate: need steps >= 1, a frame height of at least 60 pixels, an output folder "
        "and finite amplitude and frequency");
  }
  // As in a run: every reading averages a whole group of recorded contact samples.
  const TactileConfig config = world_config.ForSensorSamples(sensor_config.samples);
  const TactilePlatform world(config);
  const TactileArray sensor(sensor_config);
  const std::unique_ptr<Policy> policy = MakeTactilePolicy(options, world);
  const std::vector<Rollout> rollouts =
      RunSimulationRollouts(world, sensor, *policy, options.seed, options.steps,
                            world.max_steps(), options.policy == SimulatePolicy::kSine);
  SimulateSummary summary = SummarizeRollouts(rollouts);
  const std::filesystem::path folder(options.output_dir);
  const std::string csv_path = (folder / "trajectory.csv").string();
  WriteFileAtomically(csv_path, TrajectoryCsv(rollouts, world.dt_s()));
  summary.files.push_back(csv_path);
  const TactileSceneGeometry geometry = SceneGeometry(config);
  std::vector<Eigen::MatrixXd> readings;
  long step = 0;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t, ++step) {
      const std::string path = (folder / "frames" / FrameName(step, summary.steps)).string();
      WriteTactileFrame(geometry, SceneMoment(r.states.row(t).transpose(), r.rewards[t]),
                        options.frame_height_px, path);
      summary.files.push_back(path);
    }
    readings.push_back(r.observations.topRows(r.steps()));
  }
  const std::string readings_path = (folder / "electrodes.png").string();
  WriteElectrodeReadings(readings, sensor_config.electrodes, sensor_config.samples,
                         readings_path);
  summary.files.push_back(readings_path);
  return summary;
}

}  // namespace srl::runtime
