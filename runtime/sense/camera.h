// The pendulum camera: renders the rod as a blurred grey image and observes
// [image; image - previous image], as in the visual swing-up task.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "runtime/core/component.h"
#include "runtime/core/image.h"
#include "runtime/sense/camera_config.h"

namespace srl::runtime {

/// Peak of the unnormalised blurred rod, 2 Phi(L / (2 sigma)) - 1: the maximum over all angles
/// and positions of the continuous image. Both renderers divide by it, so pixels lie in [0, 1].
double PendulumImageScale(const CameraConfig& config);

/// The rod from the image centre to centre + L (sin theta, cos theta), image y axis up
/// (theta = 0 points up, theta = pi down), drawn anti-aliased by OpenCV at `supersample` times
/// the resolution, Gaussian-blurred (std blur_fraction * width), area-resized, normalised.
/// The drawn ink is rescaled to the rod's length, which removes the angle dependence of
/// OpenCV's anti-aliasing. Row 0 is the top of the picture.
/// @throws std::invalid_argument if config.Validate() reports problems.
Image RenderPendulum(const CameraConfig& config, double theta);

/// Closed form of the same picture at pixel centres: with u the coordinate along the rod from
/// the pivot and v the distance from its line, I = exp(-v^2 / 2 sigma^2)
/// [Phi((L - u) / sigma) - Phi(-u / sigma)] / PendulumImageScale.
/// @throws std::invalid_argument if config.Validate() reports problems.
Image RenderPendulumAnalytic(const CameraConfig& config, double theta);

/// Camera on the pendulum (state[0] = theta). Observation: vec(I(now)) followed, when
/// `difference` is set, by vec(I(now)) - vec(I(before)), both row-major. Pixel noise
/// N(0, pixel_noise^2) is added to each rendered image before differencing; `now` draws first.
/// Each thread keeps the noise-free images it rendered last (up to 256 angles, images of at
/// most 2048 pixels), so the image of `before` is usually not drawn a second time.
class Camera : public Sensor {
 public:
  /// @throws std::invalid_argument if config.Validate() reports problems.
  explicit Camera(const CameraConfig& config);

  std::string_view kind() const override { return "camera"; }
  int observation_size() const override;
  Eigen::VectorXd Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                          const Eigen::Ref<const Eigen::VectorXd>& before,
                          Rng& noise) const override;

  /// The noise-free image for angle theta, by the configured route.
  Image Render(double theta) const;
  /// Splits an observation into its image part and (if configured) its difference part.
  Image ImagePart(const Eigen::Ref<const Eigen::VectorXd>& observation) const;
  Image DifferencePart(const Eigen::Ref<const Eigen::VectorXd>& observation) const;
  const CameraConfig& config() const { return config_; }

 private:
  // The noise-free image, row-major, into out[0, rows * cols); from the thread's cache if
  // this angle was drawn with the same picture settings.
  void RenderInto(double theta, double* out) const;
  void AddPixelNoise(double* pixels, Rng& noise) const;

  CameraConfig config_;
};

}  // namespace srl::runtime
