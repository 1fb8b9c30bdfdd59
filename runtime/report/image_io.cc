#include "runtime/report/image_io.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string_view>

#include "runtime/core/atomic_file.h"

namespace srl::runtime {
namespace {

void CheckOptions(const PngOptions& options) {
  if (options.upscale < 1 || options.upscale > 1000) {
    throw std::invalid_argument("png: upscale = " + std::to_string(options.upscale) +
                                ": must be in [1, 1000]");
  }
  if (!(options.range > 0.0) || !std::isfinite(options.range)) {
    throw std::invalid_argument("png: range = " + std::to_string(options.range) + ": must be > 0");
  }
}

unsigned char GreyLevel(double value, const PngOptions& options) {
  const double unit = options.is_signed ? 0.5 + 0.5 * value / options.range : value / options.range;
  if (!(unit > 0.0)) return 0;  // also NaN
  return static_cast<unsigned char>(std::lround(std::min(unit, 1.0) * 255.0));
}

// Writes the grey levels of `image` into `canvas` with the top-left corner at (top, left).
void Paint(const Image& image, const PngOptions& options, cv::Mat& canvas, int top, int left) {
  const int k = options.upscale;
  for (int r = 0; r < image.rows(); ++r) {
    for (int c = 0; c < image.cols(); ++c) {
      const unsigned char grey = GreyLevel(image.pixels(r, c), options);
      canvas(cv::Rect(left + c * k, top + r * k, k, k)).setTo(cv::Scalar(grey));
    }
  }
}

void WriteMat(const cv::Mat& canvas, const std::string& path) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", canvas, bytes)) {
    throw std::runtime_error("cannot encode PNG for '" + path + "'");
  }
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

std::vector<unsigned char> ToGreyLevels(const Image& image, const PngOptions& options) {
  CheckOptions(options);
  cv::Mat canvas(image.rows() * options.upscale, image.cols() * options.upscale, CV_8U);
  Paint(image, options, canvas, 0, 0);
  return std::vector<unsigned char>(canvas.datastart, canvas.dataend);
}

void WritePng(const Image& image, const std::string& path, const PngOptions& options) {
  CheckOptions(options);
  if (image.rows() == 0 || image.cols() == 0) {
    throw std::invalid_argument("png: empty image for '" + path + "'");
  }
  cv::Mat canvas(image.rows() * options.upscale, image.cols() * options.upscale, CV_8U);
  Paint(image, options, canvas, 0, 0);
  WriteMat(canvas, path);
}

void WriteContactSheet(const std::vector<Image>& frames, const std::string& path,
                       const ContactSheetOptions& options) {
  CheckOptions(options.png);
  if (frames.empty()) throw std::invalid_argument("contact sheet: no frames for '" + path + "'");
  if (options.columns < 1 || options.separator_px < 0 || options.separator_grey < 0 ||
      options.separator_grey > 255) {
    throw std::invalid_argument(
        "contact sheet: need columns >= 1, separator_px >= 0 and "
        "separator_grey in [0, 255]");
  }
  const int rows = frames.front().rows();
  const int cols = frames.front().cols();
  for (const Image& frame : frames) {
    if (frame.rows() != rows || frame.cols() != cols || rows == 0 || cols == 0) {
      throw std::invalid_argument("contact sheet: frames of different or empty sizes");
    }
  }
  const int count = static_cast<int>(frames.size());
  const int grid_cols = std::min(options.columns, count);
  const int grid_rows = (count + grid_cols - 1) / grid_cols;
  const int cell_h = rows * options.png.upscale;
  const int cell_w = cols * options.png.upscale;
  const int gap = options.separator_px;
  cv::Mat canvas(grid_rows * cell_h + (grid_rows - 1) * gap,
                 grid_cols * cell_w + (grid_cols - 1) * gap, CV_8U,
                 cv::Scalar(options.separator_grey));
  for (int i = 0; i < count; ++i) {
    Paint(frames[i], options.png, canvas, (i / grid_cols) * (cell_h + gap),
          (i % grid_cols) * (cell_w + gap));
  }
  WriteMat(canvas, path);
}

}  // namespace srl::runtime
