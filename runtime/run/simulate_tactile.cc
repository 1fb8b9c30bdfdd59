#include "runtime/run/simulate_tactile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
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

// One view: world (mm) to pixels, looking along the axis that is dropped.
struct View {
  int origin_x = 0;   // pixel column of the pivot
  int origin_y = 0;   // pixel row of the pivot
  double scale = 1.0;  // pixels per mm
  int horizontal = 0;  // world axis drawn to the right: 0 = x (side view), 1 = y (front view)

  cv::Point2d At(const Eigen::Vector3d& p_m) const {
    return {origin_x + scale * 1e3 * p_m[horizontal], origin_y - scale * 1e3 * p_m[2]};
  }
};

cv::Point Px(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
}

void Line(cv::Mat& image, const cv::Point2d& a, const cv::Point2d& b, const cv::Scalar& colour,
          int thickness) {
  cv::line(image, Px(a), Px(b), colour, thickness, cv::LINE_AA, 4);
}

void Disc(cv::Mat& image, const cv::Point2d& centre, double radius_px, const cv::Scalar& colour) {
  cv::circle(image, Px(centre), static_cast<int>(std::lround(radius_px * 16)), colour, cv::FILLED,
             cv::LINE_AA, 4);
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

void DrawView(cv::Mat& image, const View& view, const TactileConfig& c,
              const Eigen::VectorXd& state) {
  const double alpha = state[tactile::kAlpha], beta = state[tactile::kBeta];
  // Pole axis R_x(alpha) R_y(beta) e_z.
  const Eigen::Vector3d axis(std::sin(beta), -std::sin(alpha) * std::cos(beta),
                             std::cos(alpha) * std::cos(beta));
  const Eigen::Vector3d top = c.pole_height_m * axis;
  const cv::Scalar ground(150, 150, 150), pole(40, 90, 200), plate(20, 60, 160),
      finger(60, 160, 60), force_colour(30, 30, 220);
  const Eigen::Vector3d left(-0.03, -0.03, 0.0), right(0.03, 0.03, 0.0);
  Line(image, view.At(left), view.At(right), ground, 2);
  Disc(image, view.At(Eigen::Vector3d::Zero()), 4, ground);
  Line(image, view.At(Eigen::Vector3d::Zero()), view.At(top), pole,
       std::max(2, static_cast<int>(view.scale * 2e3 * c.pole_radius_m)));
  // Top plate: across the axis, in the view's plane.
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
  across[view.horizontal] = 1.0;
  across -= across.dot(axis) * axis;
  across.normalize();
  Line(image, view.At(top - c.top_plate_radius_m * across),
       view.At(top + c.top_plate_radius_m * across), plate,
       std::max(2, static_cast<int>(view.scale * 1e3 * c.top_plate_thickness_m)));
  // Fingertip capsule, upright, the tip sphere's centre at the state's finger position.
  const Eigen::Vector3d tip = state.segment<3>(tactile::kFingerPosition);
  const double radius = 0.5 * c.fingertip_diameter_m;
  const Eigen::Vector3d upper = tip + Eigen::Vector3d(0, 0, c.fingertip_length_m - 2 * radius);
  Line(image, view.At(tip), view.At(upper), finger,
       std::max(1, static_cast<int>(view.scale * 2e3 * radius)));
  Disc(image, view.At(tip), view.scale * 1e3 * radius, finger);
  Disc(image, view.At(upper), view.scale * 1e3 * radius, finger);
  // Contact force on the fingertip: 20 mm per N from the contact point.
  const auto [force, point] = MeanContact(state, (static_cast<int>(state.size()) -
                                                  tactile::kHeaderSize) / tactile::kSampleSize);
  if (force.norm() > 1e-6) {
    const Eigen::Vector3d from = tip + point;
    cv::arrowedLine(image, Px(view.At(from)), Px(view.At(from + 0.02 * force)), force_colour, 2,
                    cv::LINE_AA, 4, 0.2);
  }
}

cv::Mat DrawFrame(const TactileConfig& c, const Eigen::VectorXd& state, int height_px,
                  double reward) {
  // Each view spans 80 mm across and 150 mm up (-15 .. 135 mm).
  const double scale = height_px / 150.0;
  const int width = static_cast<int>(std::lround(80.0 * scale));
  constexpr int kHeader = 52;  // two lines of text
  cv::Mat image(height_px + kHeader, 2 * width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int v = 0; v < 2; ++v) {
    View view;
    view.horizontal = v;
    view.scale = scale;
    view.origin_x = v * width + width / 2;
    view.origin_y = kHeader + static_cast<int>(std::lround(135.0 * scale));
    DrawView(image, view, c, state);
    cv::putText(image, v == 0 ? "side (x-z)" : "front (y-z)", {v * width + 8, kHeader + 16},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  }
  cv::line(image, {width, kHeader}, {width, image.rows}, cv::Scalar(210, 210, 210), 1);
  char text[2][96];
  std::snprintf(text[0], sizeof text[0], "t %.3f s   reward %.2f", state[tactile::kTime], reward);
  std::snprintf(text[1], sizeof text[1], "roll %+.2f deg   pitch %+.2f deg",
                state[tactile::kAlpha] * kRadToDeg, state[tactile::kBeta] * kRadToDeg);
  for (int line = 0; line < 2; ++line) {
    cv::putText(image, text[line], {8, 20 + 22 * line}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return image;
}

void WriteImage(const cv::Mat& image, const std::string& path) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error("cannot encode " + path);
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

// Readings over time: electrode rows, sample columns; roll-out boundaries as white lines.
cv::Mat DrawReadings(const std::vector<Rollout>& rollouts, int electrodes, int samples) {
  long columns = 0;
  for (const Rollout& r : rollouts) columns += static_cast<long>(r.steps()) * samples;
  cv::Mat grey(electrodes, static_cast<int>(columns), CV_8UC1);
  double low = 1e300, high = -1e300;
  for (const Rollout& r : rollouts) {
    low = std::min(low, r.observations.topRows(r.steps()).minCoeff());
    high = std::max(high, r.observations.topRows(r.steps()).maxCoeff());
  }
  const double span = std::max(high - low, 1e-12);
  std::vector<int> boundaries;
  int column = 0;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t) {
      for (int k = 0; k < samples; ++k, ++column) {
        for (int e = 0; e < electrodes; ++e) {
          const double v = (r.observations(t, k * electrodes + e) - low) / span;
          grey.at<unsigned char>(e, column) = static_cast<unsigned char>(std::lround(255 * v));
        }
      }
    }
    boundaries.push_back(column);
  }
  cv::Mat colour, large;
  cv::applyColorMap(grey, colour, cv::COLORMAP_VIRIDIS);
  const int row_px = 10, column_px = 2;
  cv::resize(colour, large, {}, column_px, row_px, cv::INTER_NEAREST);
  for (size_t b = 0; b + 1 < boundaries.size(); ++b) {
    cv::line(large, {boundaries[b] * column_px, 0}, {boundaries[b] * column_px, large.rows - 1},
             cv::Scalar(255, 255, 255), 1);
  }
  return large;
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
  long step = 0;
  for (const Rollout& r : rollouts) {
    for (int t = 0; t < r.steps(); ++t, ++step) {
      const std::string path = (folder / "frames" / FrameName(step, summary.steps)).string();
      WriteImage(DrawFrame(config, r.states.row(t).transpose(), options.frame_height_px,
                           r.rewards[t]),
                 path);
      summary.files.push_back(path);
    }
  }
  const std::string readings = (folder / "electrodes.png").string();
  WriteImage(DrawReadings(rollouts, sensor_config.electrodes, sensor_config.samples), readings);
  summary.files.push_back(readings);
  return summary;
}

}  // namespace srl::runtime
