// Configuration of the pendulum camera: resolution, blur, difference image, pixel noise.
// Plain values with the paper's defaults; no OpenCV types.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace srl::runtime {

/// How the camera computes its images. Both routes give the same picture within 0.02 of the
/// maximum intensity (tested); the closed form is about two orders of magnitude faster.
enum class CameraRenderer {
  kAnalytic,  // closed form: Gaussian-blurred segment through the normal CDF
  kOpenCv,    // drawn anti-aliased at supersample x resolution, blurred, area-resized
};

/// "analytic", "opencv".
std::optional<CameraRenderer> ParseCameraRenderer(std::string_view text);

struct CameraConfig {
  // Language key `resolution` (`20 x 20`, rows x cols).
  int resolution_rows = 20;
  int resolution_cols = 20;
  /// `blur`: standard deviation of the Gaussian blur as a fraction of the image width.
  double blur_fraction = 0.2;
  /// `difference`: append the difference image I(now) - I(before) to the observation.
  bool difference = true;
  /// `pixel_noise`: standard deviation of additive pixel noise, as a fraction of the maximum
  /// intensity (1), added to each rendered image before differencing.
  double pixel_noise_fraction = 0.0;
  /// `rod_length`: rod length as a fraction of the image width (pivot at the centre).
  double rod_length_fraction = 0.4;
  /// `supersample`: drawing resolution factor of the OpenCV route.
  int supersample = 10;
  /// `renderer`: the rendering route used by Camera.
  CameraRenderer renderer = CameraRenderer::kAnalytic;

  /// One message per problem ("blur_fraction = -1: must be > 0"); empty when valid.
  std::vector<std::string> Validate() const;

  /// Calls v(key, field) for every field that the experiment language sets, in order;
  /// `resolution` is visited as v("resolution", rows, cols).
  template <typename Visitor>
  void Visit(Visitor&& v) {
    v("resolution", resolution_rows, resolution_cols);
    v("blur", blur_fraction);
    v("difference", difference);
    v("pixel_noise", pixel_noise_fraction);
    v("rod_length", rod_length_fraction);
    v("supersample", supersample);
    v("renderer", renderer);
  }
};

}  // namespace srl::runtime
