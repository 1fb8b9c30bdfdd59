// Configuration of the pendulum camera: resolution, blur, difference image, pixel noise.
// Plain values with the paper's defaults; no OpenCV types.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/key_decl.h"
#include "runtime/core/enum_names.h"

namespace srl::runtime {

/// How the camera computes its images. Both routes give the same picture within 0.02 of the
/// maximum intensity (tested); the closed form is about two orders of magnitude faster.
enum class CameraRenderer {
  kAnalytic,  // closed form: Gaussian-blurred segment through the normal CDF
  kOpenCv,    // drawn anti-aliased at supersample x resolution, blurred, area-resized
};

constexpr std::array<Spelling<CameraRenderer>, 2> Spellings(CameraRenderer) {
  return {{{CameraRenderer::kAnalytic, "analytic"}, {CameraRenderer::kOpenCv, "opencv"}}};
}

/// "analytic", "opencv".
std::optional<CameraRenderer> ParseCameraRenderer(std::string_view text);

struct CameraConfig {
  int resolution_rows = 20;
  int resolution_cols = 20;
  /// Standard deviation of the Gaussian blur as a fraction of the image width.
  double blur_fraction = 0.2;
  /// Append the difference image I(now) - I(before) to the observation.
  bool difference = true;
  /// Standard deviation of additive pixel noise, as a fraction of the maximum intensity (1),
  /// added to each rendered image before differencing.
  double pixel_noise_fraction = 0.0;
  /// Rod length as a fraction of the image width (pivot at the centre).
  double rod_length_fraction = 0.4;
  /// Drawing resolution factor of the OpenCV route.
  int supersample = 10;
  CameraRenderer renderer = CameraRenderer::kAnalytic;

  /// Values per observation: the image, and the difference image after it when enabled.
  int observation_size() const {
    const int pixels = resolution_rows * resolution_cols;
    return difference ? 2 * pixels : pixels;
  }

  /// One message per problem ("blur = -1: must be in (0, 1]"); empty when valid.
  std::vector<std::string> Validate() const;

  /// The language keys of `sensor camera`: v(declaration, member) for each, in order;
  /// `resolution` is visited as v(declaration, rows, cols).
  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::KeyDecl;
    v(KeyDecl("resolution", "image size in pixels, width x height").Dims().Min(1).Max(1000),
      resolution_rows, resolution_cols);
    v(KeyDecl("blur", "std of the Gaussian blur, as a fraction of the image width")
          .Fraction()
          .Shown("20 %")
          .Min(0.0, false)
          .Max(1.0),
      blur_fraction);
    v(KeyDecl("difference", "append the difference to the previous image"), difference);
    v(KeyDecl("pixel_noise", "std of per-pixel noise, as a fraction of the maximum intensity")
          .Fraction()
          .Shown("0 %")
          .Unit(),
      pixel_noise_fraction);
    v(KeyDecl("rod_length", "rod length as a fraction of the image width")
          .Fraction()
          .Shown("40 %")
          .Min(0.0, false)
          .Max(1.0),
      rod_length_fraction);
    v(KeyDecl("supersample",
              "the rod is drawn at this multiple of the resolution (opencv renderer)")
          .Min(1)
          .Max(32),
      supersample);
    v(KeyDecl("renderer", "analytic (closed-form blurred rod) or opencv (drawn, blurred, resized)"),
      renderer);
  }
};

}  // namespace srl::runtime
