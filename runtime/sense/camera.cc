#include "runtime/sense/camera.h"

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "runtime/core/config_problems.h"

namespace srl::runtime {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

void ThrowIfInvalid(const CameraConfig& config) {
  const std::vector<std::string> problems = config.Validate();
  if (problems.empty()) return;
  std::string message = "camera configuration:";
  for (const std::string& problem : problems) message += " " + problem + ";";
  throw std::invalid_argument(message);
}

// Fixed-point bits of OpenCV's sub-pixel drawing coordinates.
constexpr int kDrawShift = 8;

// OpenCV puts integer coordinates at pixel centres; ours put them at pixel corners.
cv::Point ToDrawPoint(double x, double y) {
  constexpr double kScale = 1 << kDrawShift;
  return {static_cast<int>(std::lround((x - 0.5) * kScale)),
          static_cast<int>(std::lround((y - 0.5) * kScale))};
}

}  // namespace

std::vector<std::string> CameraConfig::Validate() const {
  ConfigProblems found;
  found.Check(resolution_rows >= 1 && resolution_rows <= 4096, "resolution_rows", resolution_rows,
              "must be in [1, 4096]");
  found.Check(resolution_cols >= 1 && resolution_cols <= 4096, "resolution_cols", resolution_cols,
              "must be in [1, 4096]");
  found.Check(std::isfinite(blur_fraction) && blur_fraction > 0.0, "blur_fraction", blur_fraction,
              "must be > 0");
  found.Check(std::isfinite(pixel_noise_fraction) && pixel_noise_fraction >= 0.0,
              "pixel_noise_fraction", pixel_noise_fraction, "must be >= 0");
  found.Check(std::isfinite(rod_length_fraction) && rod_length_fraction > 0.0,
              "rod_length_fraction", rod_length_fraction, "must be > 0");
  found.Check(supersample >= 1 && supersample <= 64, "supersample", supersample,
              "must be in [1, 64]");
  return found.messages();
}

double PendulumImageScale(const CameraConfig& config) {
  const double ratio = config.rod_length_fraction / config.blur_fraction;  // L / sigma
  return 2.0 * NormalCdf(0.5 * ratio) - 1.0;
}

Image RenderPendulumAnalytic(const CameraConfig& config, double theta) {
  ThrowIfInvalid(config);
  const int rows = config.resolution_rows;
  const int cols = config.resolution_cols;
  const double sigma = config.blur_fraction * cols;
  const double length = config.rod_length_fraction * cols;
  const double inv_sigma = 1.0 / sigma;
  const double inv_scale = 1.0 / PendulumImageScale(config);
  const double along_x = std::sin(theta);
  const double along_y = std::cos(theta);
  Image image;
  image.pixels.resize(rows, cols);
  for (int r = 0; r < rows; ++r) {
    // Pixel centre relative to the pivot, y pointing up.
    const double y = 0.5 * rows - (r + 0.5);
    for (int c = 0; c < cols; ++c) {
      const double x = (c + 0.5) - 0.5 * cols;
      const double u = x * along_x + y * along_y;
      const double v = x * along_y - y * along_x;
      const double across = std::exp(-0.5 * v * v * inv_sigma * inv_sigma);
      const double span = NormalCdf((length - u) * inv_sigma) - NormalCdf(-u * inv_sigma);
      image.pixels(r, c) = across * span * inv_scale;
    }
  }
  return image;
}

Image RenderPendulum(const CameraConfig& config, double theta) {
  ThrowIfInvalid(config);
  const int factor = config.supersample;
  const int rows = config.resolution_rows * factor;
  const int cols = config.resolution_cols * factor;
  const double sigma = config.blur_fraction * cols;
  const double length = config.rod_length_fraction * cols;
  const double width = factor;  // one output pixel, so the rod's width barely adds blur

  // A thin rectangle from the pivot along (sin, -cos) in row-down coordinates, no end caps.
  const double cx = 0.5 * cols;
  const double cy = 0.5 * rows;
  const double dx = std::sin(theta);
  const double dy = -std::cos(theta);
  const double nx = -dy * 0.5 * width;
  const double ny = dx * 0.5 * width;
  const cv::Point corners[4] = {
      ToDrawPoint(cx + nx, cy + ny), ToDrawPoint(cx + length * dx + nx, cy + length * dy + ny),
      ToDrawPoint(cx + length * dx - nx, cy + length * dy - ny), ToDrawPoint(cx - nx, cy - ny)};
  cv::Mat canvas = cv::Mat::zeros(rows, cols, CV_8U);
  cv::fillConvexPoly(canvas, corners, 4, cv::Scalar(255), cv::LINE_AA, kDrawShift);

  // Ink of one unit per pixel of rod length, whatever the anti-aliasing added at this angle.
  const double ink = cv::sum(canvas)[0];
  Image image;
  image.pixels = ImageArray::Zero(config.resolution_rows, config.resolution_cols);
  if (ink <= 0.0) return image;
  cv::Mat density;
  canvas.convertTo(density, CV_32F, length / ink);
  cv::GaussianBlur(density, density, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
  cv::Mat small;
  cv::resize(density, small, cv::Size(config.resolution_cols, config.resolution_rows), 0, 0,
             cv::INTER_AREA);
  // A unit-density line blurred by a normalised Gaussian peaks at scale / (sqrt(2 pi) sigma).
  const double to_unit = std::sqrt(2.0 * std::numbers::pi) * sigma / PendulumImageScale(config);
  for (int r = 0; r < small.rows; ++r) {
    const float* row = small.ptr<float>(r);
    for (int c = 0; c < small.cols; ++c) image.pixels(r, c) = row[c] * to_unit;
  }
  return image;
}

Camera::Camera(const CameraConfig& config) : config_(config) { ThrowIfInvalid(config_); }

int Camera::observation_size() const {
  const int pixels = config_.resolution_rows * config_.resolution_cols;
  return config_.difference ? 2 * pixels : pixels;
}

Image Camera::Render(double theta) const {
  return config_.renderer == CameraRenderer::kOpenCv ? RenderPendulum(config_, theta)
                                                     : RenderPendulumAnalytic(config_, theta);
}

Eigen::VectorXd Camera::NoisyImage(double theta, Rng& noise) const {
  Eigen::VectorXd pixels = Render(theta).Flatten();
  if (config_.pixel_noise_fraction > 0.0) {
    // The maximum intensity is 1 by construction of the normalisation.
    for (Eigen::Index i = 0; i < pixels.size(); ++i) {
      pixels[i] += Normal(noise, 0.0, config_.pixel_noise_fraction);
    }
  }
  return pixels;
}

Eigen::VectorXd Camera::Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                                const Eigen::Ref<const Eigen::VectorXd>& before, Rng& noise) const {
  if (now.size() < 1 || before.size() < 1) {
    throw std::invalid_argument("camera: state must hold the pendulum angle at index 0");
  }
  const Eigen::Index pixels = config_.resolution_rows * config_.resolution_cols;
  Eigen::VectorXd observation(observation_size());
  observation.head(pixels) = NoisyImage(now[0], noise);
  if (config_.difference) {
    observation.tail(pixels) = observation.head(pixels) - NoisyImage(before[0], noise);
  }
  return observation;
}

Image Camera::ImagePart(const Eigen::Ref<const Eigen::VectorXd>& observation) const {
  if (observation.size() != observation_size()) {
    throw std::invalid_argument("camera: observation has " + std::to_string(observation.size()) +
                                " values, expected " + std::to_string(observation_size()));
  }
  Image image;
  image.pixels = Eigen::Map<const ImageArray>(observation.data(), config_.resolution_rows,
                                              config_.resolution_cols);
  return image;
}

Image Camera::DifferencePart(const Eigen::Ref<const Eigen::VectorXd>& observation) const {
  if (!config_.difference) throw std::logic_error("camera: configured without difference image");
  const Eigen::Index pixels = config_.resolution_rows * config_.resolution_cols;
  Image image = ImagePart(observation);
  image.pixels = Eigen::Map<const ImageArray>(observation.data() + pixels, config_.resolution_rows,
                                              config_.resolution_cols);
  return image;
}

std::optional<CameraRenderer> ParseCameraRenderer(std::string_view text) {
  if (text == "analytic") return CameraRenderer::kAnalytic;
  if (text == "opencv") return CameraRenderer::kOpenCv;
  return std::nullopt;
}

}  // namespace srl::runtime
