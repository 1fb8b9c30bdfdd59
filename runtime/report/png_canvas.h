// The raster back-end of Canvas: an antialiased RGB image drawn with OpenCV at `scale` pixels
// per logical unit, encoded as PNG. Text uses OpenCV's Hershey font (ASCII; a few common
// symbols such as ± are spelt out).
#pragma once

#include <memory>
#include <string>

#include "runtime/report/canvas.h"

namespace srl::runtime {

class PngCanvas : public Canvas {
 public:
  /// A white image of round(width * scale) x round(height * scale) pixels.
  PngCanvas(double width, double height, double scale);
  ~PngCanvas() override;
  void Line(Point from, Point to, Rgb colour, double width) override;
  void Polyline(const std::vector<Point>& points, Rgb colour, double width) override;
  void FillRect(double x, double y, double width, double height, Rgb colour) override;
  void StrokeRect(double x, double y, double width, double height, Rgb colour,
                  double line_width) override;
  void FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) override;
  void FillCircle(Point centre, double radius, Rgb colour) override;
  void Text(Point at, const std::string& text, const TextStyle& style) override;
  /// PNG file bytes. @throws std::runtime_error when encoding fails.
  std::string EncodePng() const;

 private:
  struct Raster;  // keeps cv::Mat out of this header
  std::unique_ptr<Raster> raster_;
  double scale_;
};

/// Width of `text` in OpenCV's raster font at font `size`, in logical units.
double RasterTextWidth(const std::string& text, double size);
/// `text` reduced to what the raster font can draw: ± -> "+/-", − – — -> "-", × -> "x",
/// π -> "pi", θ -> "theta", other non-ASCII -> "?", control characters -> " ".
std::string RasterText(const std::string& text);

}  // namespace srl::runtime
