// Images to 8-bit grey PNG files: single frames and contact sheets of many frames.
// Files are written to a temporary name and renamed, so none is ever left half-written.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/image.h"

namespace srl::runtime {

/// How intensities become grey levels.
struct PngOptions {
  /// Each pixel becomes upscale x upscale pixels (nearest neighbour), so pixels stay visible.
  int upscale = 1;
  /// false: [0, range] -> black..white. true (difference images): [-range, range] ->
  /// black..white with 0 at mid-grey (128). Values outside are clamped.
  bool is_signed = false;
  double range = 1.0;
};

struct ContactSheetOptions {
  PngOptions png;
  /// Frames per row of the grid; rows follow from the number of frames.
  int columns = 10;
  /// Width of the separator lines between cells, in output pixels, and their grey level.
  int separator_px = 1;
  int separator_grey = 200;
};

/// The grey levels (0..255) of `image` under `options`, row-major, rows() x cols() after
/// upscaling. @throws std::invalid_argument for upscale < 1 or range <= 0.
std::vector<unsigned char> ToGreyLevels(const Image& image, const PngOptions& options);

/// Writes `image` as an 8-bit grey PNG; creates missing parent folders.
/// @throws std::invalid_argument for bad options, std::runtime_error when writing fails.
void WritePng(const Image& image, const std::string& path, const PngOptions& options = {});

/// Writes `frames` (all of one size, at least one) in a grid, left to right then top to
/// bottom, with separators between cells; unused cells of the last row are separator grey.
/// @throws std::invalid_argument for no frames, mixed sizes or bad options,
///         std::runtime_error when writing fails.
void WriteContactSheet(const std::vector<Image>& frames, const std::string& path,
                       const ContactSheetOptions& options = {});

}  // namespace srl::runtime
