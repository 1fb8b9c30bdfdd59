#include "runtime/report/png_canvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace srl::runtime {
namespace {

constexpr int kShiftBits = 4;  // sub-pixel precision of OpenCV's drawing calls
constexpr double kSubPixel = 1 << kShiftBits;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
// Cap height of sans-serif fonts as a fraction of the em (the SVG font-size).
constexpr double kCapHeightEm = 0.70;

cv::Scalar Bgr(Rgb colour) { return cv::Scalar(colour.b, colour.g, colour.r); }

// OpenCV's font scale that draws capitals `cap_px` pixels tall.
double FontScaleForCapHeight(double cap_px) {
  static const double cap_at_unit_scale = [] {
    int baseline = 0;
    return static_cast<double>(cv::getTextSize("H", kFont, 1.0, 1, &baseline).height);
  }();
  return cap_px / cap_at_unit_scale;
}

int StrokeThickness(double size_px, bool bold) {
  const double base = size_px / (bold ? 12.0 : 17.0);
  return std::max(1, static_cast<int>(std::lround(base)));
}

}  // namespace

struct PngCanvas::Raster {
  cv::Mat image;  // CV_8UC3, BGR
};

std::string RasterText(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = text[i];
    if (c < 0x80) {
      out += (c < 32) ? ' ' : static_cast<char>(c);
      continue;
    }
    size_t length = (c >= 0xF0) ? 4 : (c >= 0xE0) ? 3 : (c >= 0xC0) ? 2 : 1;
    const std::string sequence = text.substr(i, length);
    if (sequence == "\u00b1") {
      out += "+/-";
    } else if (sequence == "\u2212" || sequence == "\u2013" || sequence == "\u2014") {
      out += '-';
    } else if (sequence == "\u00d7") {
      out += 'x';
    } else if (sequence == "\u03c0") {
      out += "pi";
    } else if (sequence == "\u03b8") {
      out += "theta";
    } else {
      out += '?';
    }
    i += length - 1;
  }
  return out;
}

double RasterTextWidth(const std::string& text, double size) {
  // Measured at a fixed reference of 4 pixels per unit, so the answer does not depend on
  // the resolution a canvas is drawn at.
  constexpr double kReference = 4.0;
  const double size_px = size * kReference;
  int baseline = 0;
  const cv::Size extent =
      cv::getTextSize(RasterText(text), kFont, FontScaleForCapHeight(kCapHeightEm * size_px),
                      StrokeThickness(size_px, false), &baseline);
  return extent.width / kReference;
}

PngCanvas::PngCanvas(double width, double height, double scale)
    : raster_(std::make_unique<Raster>()), scale_(scale) {
  const int cols = static_cast<int>(std::lround(width * scale));
  const int rows = static_cast<int>(std::lround(height * scale));
  if (cols <= 0 || rows <= 0) throw std::invalid_argument("PngCanvas: empty image size");
  raster_->image = cv::Mat(rows, cols, CV_8UC3, cv::Scalar(255, 255, 255));
}

PngCanvas::~PngCanvas() = default;

namespace {
cv::Point Fixed(Point p, double scale) {
  return cv::Point(static_cast<int>(std::lround(p.x * scale * kSubPixel)),
                   static_cast<int>(std::lround(p.y * scale * kSubPixel)));
}
int Pixels(double width, double scale) {
  return std::max(1, static_cast<int>(std::lround(width * scale)));
}
}  // namespace

void PngCanvas::Line(Point from, Point to, Rgb colour, double width) {
  cv::line(raster_->image, Fixed(from, scale_), Fixed(to, scale_), Bgr(colour),
           Pixels(width, scale_), cv::LINE_AA, kShiftBits);
}

void PngCanvas::Polyline(const std::vector<Point>& points, Rgb colour, double width) {
  if (points.size() < 2) return;
  std::vector<cv::Point> fixed;
  for (const Point& p : points) fixed.push_back(Fixed(p, scale_));
  cv::polylines(raster_->image, fixed, false, Bgr(colour), Pixels(width, scale_), cv::LINE_AA,
                kShiftBits);
}

void PngCanvas::FillRect(double x, double y, double width, double height, Rgb colour) {
  // Pixel-aligned edges: filled areas (backgrounds, colour-bar steps) must tile exactly.
  const int x0 = static_cast<int>(std::lround(x * scale_));
  const int y0 = static_cast<int>(std::lround(y * scale_));
  const int x1 = static_cast<int>(std::lround((x + width) * scale_));
  const int y1 = static_cast<int>(std::lround((y + height) * scale_));
  if (x1 <= x0 || y1 <= y0) return;
  cv::rectangle(raster_->image, cv::Point(x0, y0), cv::Point(x1 - 1, y1 - 1), Bgr(colour),
                cv::FILLED);
}

void PngCanvas::StrokeRect(double x, double y, double width, double height, Rgb colour,
                           double line_width) {
  Polyline({{x, y}, {x + width, y}, {x + width, y + height}, {x, y + height}, {x, y}}, colour,
           line_width);
}

void PngCanvas::FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) {
  if (points.size() < 3) return;
  std::vector<cv::Point> fixed;
  for (const Point& p : points) fixed.push_back(Fixed(p, scale_));
  cv::Mat overlay = raster_->image.clone();
  cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{fixed}, Bgr(colour), cv::LINE_AA,
               kShiftBits);
  cv::addWeighted(overlay, opacity, raster_->image, 1.0 - opacity, 0.0, raster_->image);
}

void PngCanvas::FillCircle(Point centre, double radius, Rgb colour) {
  cv::circle(raster_->image, Fixed(centre, scale_),
             static_cast<int>(std::lround(radius * scale_ * kSubPixel)), Bgr(colour), cv::FILLED,
             cv::LINE_AA, kShiftBits);
}

void PngCanvas::Text(Point at, const std::string& text, const TextStyle& style) {
  const std::string drawable = RasterText(text);
  const double size_px = style.size * scale_;
  const double font_scale = FontScaleForCapHeight(kCapHeightEm * size_px);
  const int thickness = StrokeThickness(size_px, style.bold);
  int baseline = 0;
  const cv::Size extent = cv::getTextSize(drawable, kFont, font_scale, thickness, &baseline);
  const double offset = style.anchor == TextAnchor::kStart    ? 0.0
                        : style.anchor == TextAnchor::kMiddle ? extent.width / 2.0
                                                              : extent.width;
  if (!style.vertical) {
    const cv::Point origin(static_cast<int>(std::lround(at.x * scale_ - offset)),
                           static_cast<int>(std::lround(at.y * scale_)));
    cv::putText(raster_->image, drawable, origin, kFont, font_scale, Bgr(style.colour), thickness,
                cv::LINE_AA);
    return;
  }
  // Draw horizontally on a white strip, turn it, and darken the canvas with it (the figures
  // put text on light backgrounds only).
  const int pad = thickness + 2;
  cv::Mat strip(extent.height + baseline + 2 * pad, extent.width + 2 * pad, CV_8UC3,
                cv::Scalar(255, 255, 255));
  cv::putText(strip, drawable, cv::Point(pad, pad + extent.height), kFont, font_scale,
              Bgr(style.colour), thickness, cv::LINE_AA);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  // After the turn the baseline runs upwards along column (pad + extent.height) of the strip,
  // which is now the turned image's column index pad + extent.height from the left.
  const int left = static_cast<int>(std::lround(at.x * scale_)) - (pad + extent.height);
  const int top = static_cast<int>(std::lround(at.y * scale_ - (extent.width - offset))) - pad;
  cv::Rect target(left, top, turned.cols, turned.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, raster_->image.cols, raster_->image.rows);
  if (clipped.empty()) return;
  cv::Mat source =
      turned(cv::Rect(clipped.x - left, clipped.y - top, clipped.width, clipped.height));
  cv::Mat destination = raster_->image(clipped);
  cv::min(destination, source, destination);
}

std::string PngCanvas::EncodePng() const {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", raster_->image, bytes)) {
    throw std::runtime_error("PNG encoding failed");
  }
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace srl::runtime
