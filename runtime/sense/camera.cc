#include "runtime/sense/camera.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

// glibc's vector math library (libmvec, x86-64 since glibc 2.35 for erfc) evaluates exp and
// erfc on 4 (AVX2) or 2 (SSE2) doubles at once, within 4 ulp; linked through libm.
#if defined(__x86_64__) && defined(__GLIBC__) && \
    (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35))
#include <immintrin.h>
#define SRL_CAMERA_LIBMVEC 1
extern "C" {
#if defined(__AVX2__)
__m256d _ZGVdN4v_exp(__m256d);
__m256d _ZGVdN4v_erfc(__m256d);
#else
__m128d _ZGVbN2v_exp(__m128d);
__m128d _ZGVbN2v_erfc(__m128d);
#endif
}
#endif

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

// Pixels per batch of the closed-form renderer: a multiple of every vector width.
constexpr int kBatch = 64;
constexpr int kWidth = 4;

// x[i] = exp(x[i]) and erfc(x[i]) for i < count, a multiple of kWidth.
void ExpBatch(double* x, int count) {
#if defined(SRL_CAMERA_LIBMVEC) && defined(__AVX2__)
  for (int i = 0; i < count; i += 4) _mm256_storeu_pd(x + i, _ZGVdN4v_exp(_mm256_loadu_pd(x + i)));
#elif defined(SRL_CAMERA_LIBMVEC)
  for (int i = 0; i < count; i += 2) _mm_storeu_pd(x + i, _ZGVbN2v_exp(_mm_loadu_pd(x + i)));
#else
  for (int i = 0; i < count; ++i) x[i] = std::exp(x[i]);
#endif
}

void ErfcBatch(double* x, int count) {
#if defined(SRL_CAMERA_LIBMVEC) && defined(__AVX2__)
  for (int i = 0; i < count; i += 4) {
    _mm256_storeu_pd(x + i, _ZGVdN4v_erfc(_mm256_loadu_pd(x + i)));
  }
#elif defined(SRL_CAMERA_LIBMVEC)
  for (int i = 0; i < count; i += 2) _mm_storeu_pd(x + i, _ZGVbN2v_erfc(_mm_loadu_pd(x + i)));
#else
  for (int i = 0; i < count; ++i) x[i] = std::erfc(x[i]);
#endif
}

// The closed form of RenderPendulumAnalytic into out[0, rows * cols), row-major. Each row goes
// through in batches of columns so that exp and erfc run on vectors; Phi(x) = erfc(-x / sqrt 2)
// / 2.
void RenderAnalyticInto(const CameraConfig& config, double theta, double* out) {
  const int rows = config.resolution_rows;
  const int cols = config.resolution_cols;
  const double sigma = config.blur_fraction * cols;
  const double length = config.rod_length_fraction * cols;
  const double inv_sigma = 1.0 / sigma;
  const double inv_scale = 1.0 / PendulumImageScale(config);
  const double along_x = std::sin(theta);
  const double along_y = std::cos(theta);
  std::array<double, kBatch> across, far_end, near_end;
  for (int r = 0; r < rows; ++r) {
    // Pixel centres relative to the pivot, y pointing up.
    const double y = 0.5 * rows - (r + 0.5);
    for (int first = 0; first < cols; first += kBatch) {
      const int count = std::min(kBatch, cols - first);
      const int padded = (count + kWidth - 1) / kWidth * kWidth;
      for (int i = 0; i < count; ++i) {
        const double x = (first + i + 0.5) - 0.5 * cols;
        const double u = x * along_x + y * along_y;
        const double v = x * along_y - y * along_x;
        across[i] = -0.5 * v * v * inv_sigma * inv_sigma;
        far_end[i] = -((length - u) * inv_sigma) / std::numbers::sqrt2;
        near_end[i] = -(-u * inv_sigma) / std::numbers::sqrt2;
      }
      for (int i = count; i < padded; ++i) across[i] = far_end[i] = near_end[i] = 0.0;  // unused
      ExpBatch(across.data(), padded);
      ErfcBatch(far_end.data(), padded);
      ErfcBatch(near_end.data(), padded);
      double* row = out + static_cast<long>(r) * cols + first;
      for (int i = 0; i < count; ++i) {
        const double span = 0.5 * far_end[i] - 0.5 * near_end[i];
        row[i] = across[i] * span * inv_scale;
      }
    }
  }
}

// Whether two configurations draw the same picture (noise and difference do not matter).
bool SamePicture(const CameraConfig& a, const CameraConfig& b) {
  return a.resolution_rows == b.resolution_rows && a.resolution_cols == b.resolution_cols &&
         a.blur_fraction == b.blur_fraction && a.rod_length_fraction == b.rod_length_fraction &&
         a.supersample == b.supersample && a.renderer == b.renderer;
}

// Noise-free images recently rendered on this thread, by angle. An observation needs the image
// of the previous state, which the step before rendered as its current image; 100 roll-outs
// collected in lockstep come back to an angle after 100 other images, hence a few hundred
// slots. An image is a pure function of the angle and the picture settings, so a hit is
// bit-identical to rendering again.
class ImageCache {
 public:
  static constexpr int kSlots = 256;
  static constexpr long kMaxPixels = 2048;  // 256 slots of at most 16 KiB

  // The cached pixels of `theta`, or nullptr.
  const double* Find(const CameraConfig& config, double theta) const {
    const Slot& slot = slots_[Index(theta)];
    if (!slot.used || slot.theta_bits != std::bit_cast<uint64_t>(theta) ||
        !SamePicture(slot.config, config)) {
      return nullptr;
    }
    return slot.pixels.data();
  }
  void Store(const CameraConfig& config, double theta, const double* pixels, long count) {
    Slot& slot = slots_[Index(theta)];
    slot.used = true;
    slot.theta_bits = std::bit_cast<uint64_t>(theta);
    slot.config = config;
    slot.pixels.assign(pixels, pixels + count);
  }

 private:
  struct Slot {
    bool used = false;
    uint64_t theta_bits = 0;
    CameraConfig config;
    std::vector<double> pixels;
  };
  static int Index(double theta) {
    uint64_t h = std::bit_cast<uint64_t>(theta);  // splitmix64's finaliser
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<int>((h ^ (h >> 31)) % kSlots);
  }
  std::array<Slot, kSlots> slots_;
};

}  // namespace

std::vector<std::string> CameraConfig::Validate() const { return CheckFields(*this); }

double PendulumImageScale(const CameraConfig& config) {
  const double ratio = config.rod_length_fraction / config.blur_fraction;  // L / sigma
  return 2.0 * NormalCdf(0.5 * ratio) - 1.0;
}

Image RenderPendulumAnalytic(const CameraConfig& config, double theta) {
  ThrowIfInvalid(config);
  Image image;
  image.pixels.resize(config.resolution_rows, config.resolution_cols);
  RenderAnalyticInto(config, theta, image.pixels.data());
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

int Camera::observation_size() const { return config_.observation_size(); }

Image Camera::Render(double theta) const {
  return config_.renderer == CameraRenderer::kOpenCv ? RenderPendulum(config_, theta)
                                                     : RenderPendulumAnalytic(config_, theta);
}

void Camera::RenderInto(double theta, double* out) const {
  const long count = static_cast<long>(config_.resolution_rows) * config_.resolution_cols;
  thread_local ImageCache cache;
  const bool cacheable = count <= ImageCache::kMaxPixels;
  if (const double* cached = cacheable ? cache.Find(config_, theta) : nullptr) {
    std::copy(cached, cached + count, out);
    return;
  }
  if (config_.renderer == CameraRenderer::kOpenCv) {
    const Image image = RenderPendulum(config_, theta);
    std::copy(image.pixels.data(), image.pixels.data() + count, out);
  } else {
    RenderAnalyticInto(config_, theta, out);
  }
  if (cacheable) cache.Store(config_, theta, out, count);
}

void Camera::AddPixelNoise(double* pixels, Rng& noise) const {
  if (config_.pixel_noise_fraction <= 0.0) return;
  // The maximum intensity is 1 by construction of the normalisation.
  const long count = static_cast<long>(config_.resolution_rows) * config_.resolution_cols;
  for (long i = 0; i < count; ++i) pixels[i] += Normal(noise, 0.0, config_.pixel_noise_fraction);
}

Eigen::VectorXd Camera::Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                                const Eigen::Ref<const Eigen::VectorXd>& before, Rng& noise) const {
  if (now.size() < 1 || before.size() < 1) {
    throw std::invalid_argument("camera: state must hold the pendulum angle at index 0");
  }
  const Eigen::Index pixels = config_.resolution_rows * config_.resolution_cols;
  Eigen::VectorXd observation(observation_size());
  double* image = observation.data();
  RenderInto(now[0], image);
  AddPixelNoise(image, noise);
  if (config_.difference) {
    // The noisy previous image goes into the difference half, then is subtracted in place.
    double* difference = image + pixels;
    RenderInto(before[0], difference);
    AddPixelNoise(difference, noise);
    for (Eigen::Index i = 0; i < pixels; ++i) difference[i] = image[i] - difference[i];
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
  return EnumFromName<CameraRenderer>(text);
}

}  // namespace srl::runtime
