// A Canvas that draws onto another one shifted by a fixed offset, so that a drawing made for
// a canvas of its own (a chart) can be placed as a panel inside a larger figure.
#pragma once

#include <string>
#include <vector>

#include "runtime/report/canvas.h"

namespace srl::runtime {

class OffsetCanvas : public Canvas {
 public:
  /// Draws onto `target` (which must outlive this) with every point moved by (dx, dy).
  OffsetCanvas(Canvas& target, double dx, double dy) : target_(target), dx_(dx), dy_(dy) {}

  void Line(Point from, Point to, Rgb colour, double width) override;
  void Polyline(const std::vector<Point>& points, Rgb colour, double width) override;
  void FillRect(double x, double y, double width, double height, Rgb colour) override;
  void StrokeRect(double x, double y, double width, double height, Rgb colour,
                  double line_width) override;
  void FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) override;
  void FillCircle(Point centre, double radius, Rgb colour) override;
  void Text(Point at, const std::string& text, const TextStyle& style) override;

 private:
  Point Moved(Point p) const { return {p.x + dx_, p.y + dy_}; }
  std::vector<Point> Moved(const std::vector<Point>& points) const;

  Canvas& target_;
  double dx_, dy_;
};

}  // namespace srl::runtime
