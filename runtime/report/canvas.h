// A small drawing surface for figures, in logical units (origin top left, y down), with two
// back-ends: SVG text (svg_canvas.h) and an antialiased raster encoded as PNG (png_canvas.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace srl::runtime {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

struct Point {
  double x = 0, y = 0;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

struct TextStyle {
  double size = 11;  // font size (em height) in logical units
  Rgb colour{};
  TextAnchor anchor = TextAnchor::kStart;
  bool bold = false;
  bool vertical = false;  // rotated a quarter turn anticlockwise, reading upwards
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void Line(Point from, Point to, Rgb colour, double width) = 0;
  virtual void Polyline(const std::vector<Point>& points, Rgb colour, double width) = 0;
  virtual void FillRect(double x, double y, double width, double height, Rgb colour) = 0;
  virtual void StrokeRect(double x, double y, double width, double height, Rgb colour,
                          double line_width) = 0;
  /// A filled polygon blended over what is below with `opacity` in [0, 1].
  virtual void FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) = 0;
  virtual void FillCircle(Point centre, double radius, Rgb colour) = 0;
  /// `at` is the start, middle or end of the text's baseline, per style.anchor.
  virtual void Text(Point at, const std::string& text, const TextStyle& style) = 0;
};

/// Width of `text` at font `size`: the wider of a sans-serif estimate and the raster font's
/// measurement, so layouts leave room in both back-ends.
double TextWidth(const std::string& text, double size);

/// Okabe-Ito colour-blind-safe palette, in the order used for series (yellow last: it is
/// faint on white).
const std::vector<Rgb>& SeriesPalette();
/// Viridis colour map (perceptually uniform, colour-blind safe) at t in [0, 1] (clamped).
Rgb Viridis(double t);
/// A cyclic colour map for angles, t in [0, 1) going once round (t wraps, so 0 and 1 give
/// the same colour): dark at 0 (-pi), blue at 0.25, light grey at 0.5 (0), red at 0.75; the
/// two halves differ in hue (blue against red) and match in lightness.
Rgb CyclicColour(double t);

}  // namespace srl::runtime
