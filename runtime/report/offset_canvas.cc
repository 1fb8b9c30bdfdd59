#include "runtime/report/offset_canvas.h"

namespace srl::runtime {

std::vector<Point> OffsetCanvas::Moved(const std::vector<Point>& points) const {
  std::vector<Point> moved;
  moved.reserve(points.size());
  for (const Point& p : points) moved.push_back(Moved(p));
  return moved;
}

void OffsetCanvas::Line(Point from, Point to, Rgb colour, double width) {
  target_.Line(Moved(from), Moved(to), colour, width);
}

void OffsetCanvas::Polyline(const std::vector<Point>& points, Rgb colour, double width) {
  target_.Polyline(Moved(points), colour, width);
}

void OffsetCanvas::FillRect(double x, double y, double width, double height, Rgb colour) {
  target_.FillRect(x + dx_, y + dy_, width, height, colour);
}

void OffsetCanvas::StrokeRect(double x, double y, double width, double height, Rgb colour,
                              double line_width) {
  target_.StrokeRect(x + dx_, y + dy_, width, height, colour, line_width);
}

void OffsetCanvas::FillPolygon(const std::vector<Point>& points, Rgb colour, double opacity) {
  target_.FillPolygon(Moved(points), colour, opacity);
}

void OffsetCanvas::FillCircle(Point centre, double radius, Rgb colour) {
  target_.FillCircle(Moved(centre), radius, colour);
}

void OffsetCanvas::Text(Point at, const std::string& text, const TextStyle& style) {
  target_.Text(Moved(at), text, style);
}

}  // namespace srl::runtime
