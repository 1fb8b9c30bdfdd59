// The SVG back-end of Canvas: SVG 1.1 text built in memory, numbers with fixed formatting so
// the same drawing gives the same bytes.
#pragma once

#include <string>

#include "runtime/report/canvas.h"

namespace srl::runtime {

class SvgCanvas : public Canvas {
 public:
  SvgCanvas(double width, double height);
  void Line(Point from, Point to, Rgb colour, double width) override;
  void Polyline(const std::vector<Point>& points, Rgb colour, double width) override;
  void FillRect(double x, double y, double width, double height, Rgb colour) override;
  void StrokeRect(double x, double y, double width, double height, Rgb colour,
                  double line_width) override;
  void FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) override;
  void FillCircle(Point centre, double radius, Rgb colour) override;
  void Text(Point at, const std::string& text, const TextStyle& style) override;
  /// The whole document (closes the root element).
  std::string Finish() const;

 private:
  std::string body_;
  double width_, height_;
};

/// `text` with &, <, >, " and ' replaced by XML entities, control characters (but tab) as
/// spaces and bytes that are not well-formed UTF-8 as '?', so any text gives valid XML.
std::string XmlEscape(const std::string& text);
/// A coordinate with at most two decimals, trailing zeros dropped, never "-0".
std::string SvgNumber(double value);

}  // namespace srl::runtime
