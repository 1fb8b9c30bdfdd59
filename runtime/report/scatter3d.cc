#include "runtime/report/scatter3d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "runtime/report/line_chart.h"

namespace srl::runtime {
namespace {

constexpr Rgb kInk{34, 34, 34};
constexpr Rgb kBox{170, 170, 170};
constexpr Rgb kNoValue{190, 190, 190};  // points whose colour value is not finite
constexpr double kTickSize = 8.5, kLabelSize = 10, kTitleSize = 11;
constexpr double kPointRadius = 1.7;
constexpr double kColourBarWidth = 70;
constexpr double kPanelTitleHeight = 22;  // room right of the cube for the bar and its labels

Eigen::Vector3d CubeCorner(int index) {
  return {(index & 1) ? 1.0 : -1.0, (index & 2) ? 1.0 : -1.0, (index & 4) ? 1.0 : -1.0};
}

Point Offset(Point p, Point direction, double distance) {
  return {p.x + direction.x * distance, p.y + direction.y * distance};
}

// Unit vector from `from` to `to` on the canvas (zero vector for coincident points).
Point Direction(Point from, Point to) {
  const double dx = to.x - from.x, dy = to.y - from.y, length = std::hypot(dx, dy);
  return length > 0 ? Point{dx / length, dy / length} : Point{0, 0};
}

// The edge along `axis` drawn with ticks: for the first two axes the one lowest on the
// canvas, for the third the leftmost; returned as its two cube end points (low, high).
std::pair<Eigen::Vector3d, Eigen::Vector3d> LabelledEdge(const ScatterProjection& projection,
                                                         int axis) {
  double best = -std::numeric_limits<double>::infinity();
  std::pair<Eigen::Vector3d, Eigen::Vector3d> chosen;
  for (int corner = 0; corner < 8; ++corner) {
    if (corner & (1 << axis)) continue;  // each edge once, from its low end
    const Eigen::Vector3d a = CubeCorner(corner), b = CubeCorner(corner | (1 << axis));
    const Point mid = projection.Project(projection.FromCube((a + b) / 2));
    const double score = axis == 2 ? -mid.x : mid.y;
    if (score > best + 1e-9) best = score, chosen = {a, b};
  }
  return chosen;
}

void DrawBox(const ScatterProjection& projection, Point centre, Canvas& canvas) {
  int nearest = 0;
  for (int corner = 1; corner < 8; ++corner) {
    if (projection.Depth(projection.FromCube(CubeCorner(corner))) >
        projection.Depth(projection.FromCube(CubeCorner(nearest)))) {
      nearest = corner;
    }
  }
  // The nine edges away from the nearest corner: the back of the box, behind every point.
  for (int corner = 0; corner < 8; ++corner) {
    for (int axis = 0; axis < 3; ++axis) {
      const int other = corner | (1 << axis);
      if (other == corner || corner == nearest || other == nearest) continue;
      canvas.Line(projection.Project(projection.FromCube(CubeCorner(corner))),
                  projection.Project(projection.FromCube(CubeCorner(other))), kBox, 0.8);
    }
  }
  static const std::array<const char*, 3> kNames = {"z1", "z2", "z3"};
  for (int axis = 0; axis < 3; ++axis) {
    const auto [a, b] = LabelledEdge(projection, axis);
    const Eigen::Vector3d low = projection.FromCube(a), high = projection.FromCube(b);
    const Point mid = projection.Project((low + high) / 2);
    const Point outward = Direction(centre, mid);
    const AxisTicks ticks = NiceTicks(low[axis], high[axis], 4);
    double widest = 0;
    for (double v : ticks.values) {
      widest = std::max(widest, TextWidth(TickLabel(v, ticks.decimals), kTickSize));
    }
    // A label's centre sits far enough out that its box clears the tick, whatever the side.
    auto clearance = [&](double text_width, double text_height) {
      return std::abs(outward.x) * text_width / 2 + std::abs(outward.y) * text_height / 2;
    };
    for (double v : ticks.values) {
      Eigen::Vector3d at = low;
      at[axis] = v;
      const Point p = projection.Project(at);
      canvas.Line(p, Offset(p, outward, 3), kInk, 0.7);
      const std::string text = TickLabel(v, ticks.decimals);
      const Point label = Offset(p, outward, 5 + clearance(TextWidth(text, kTickSize), kTickSize));
      canvas.Text({label.x, label.y + kTickSize * 0.35}, text,
                  {kTickSize, kInk, TextAnchor::kMiddle});
    }
    const double name_width = TextWidth(kNames[axis], kLabelSize);
    const Point name = Offset(
        mid, outward, 8 + 2 * clearance(widest, kTickSize) + clearance(name_width, kLabelSize));
    canvas.Text({name.x, name.y + kLabelSize * 0.35}, kNames[axis],
                {kLabelSize, kInk, TextAnchor::kMiddle});
  }
}

using ColourMap = Rgb (*)(double);

// Nice-number ticks, or for the angle map multiples of pi/2 labelled as such.
std::vector<std::pair<double, std::string>> ColourBarTicks(ColourMap map, double low, double high) {
  std::vector<std::pair<double, std::string>> ticks;
  if (map == CyclicColour) {
    const double pi = std::numbers::pi;
    return {{-pi, "\u2212\u03c0"},
            {-pi / 2, "\u2212\u03c0/2"},
            {0, "0"},
            {pi / 2, "\u03c0/2"},
            {pi, "\u03c0"}};
  }
  const AxisTicks nice = NiceTicks(low, high, 5);
  for (double v : nice.values) ticks.emplace_back(v, TickLabel(v, nice.decimals));
  return ticks;
}

void DrawColourBar(const std::string& name, ColourMap map, double low, double high, double x,
                   double top, double bottom, Canvas& canvas) {
  constexpr int kSteps = 128;
  constexpr double kBarWidth = 10;
  const double step_height = (bottom - top) / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const double t = (i + 0.5) / kSteps;
    // Each step overlaps the one above by half a unit so antialiased edges leave no seams.
    const double overlap = i + 1 < kSteps ? 0.5 : 0.0;
    canvas.FillRect(x, bottom - (i + 1) * step_height - overlap, kBarWidth, step_height + overlap,
                    map(t));
  }
  canvas.StrokeRect(x, top, kBarWidth, bottom - top, kInk, 0.7);
  canvas.Text({x + kBarWidth / 2, top - 8}, name, {kLabelSize, kInk, TextAnchor::kMiddle});
  for (const auto& [v, label] : ColourBarTicks(map, low, high)) {
    const double y = high > low ? bottom - (v - low) / (high - low) * (bottom - top) : bottom;
    canvas.Line({x + kBarWidth, y}, {x + kBarWidth + 3, y}, kInk, 0.7);
    canvas.Text({x + kBarWidth + 5, y + kTickSize * 0.35}, label,
                {kTickSize, kInk, TextAnchor::kStart});
  }
}

void FiniteRange(const Eigen::VectorXd& values, double& low, double& high) {
  low = std::numeric_limits<double>::infinity();
  high = -low;
  for (double v : values) {
    if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
  }
  if (!(low <= high)) low = 0, high = 1;
}

}  // namespace

ScatterProjection::ScatterProjection(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                     Point centre, double half_width, double half_height,
                                     ScatterView view)
    : low_(low), high_(high), centre_(centre) {
  const double a = view.azimuth_deg * std::numbers::pi / 180;
  const double e = view.elevation_deg * std::numbers::pi / 180;
  towards_viewer_ = {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
  right_ = {-std::sin(a), std::cos(a), 0};
  up_ = {-std::sin(e) * std::cos(a), -std::sin(e) * std::sin(a), std::cos(e)};
  double extent_x = 0, extent_y = 0;
  for (int corner = 0; corner < 8; ++corner) {
    extent_x = std::max(extent_x, std::abs(CubeCorner(corner).dot(right_)));
    extent_y = std::max(extent_y, std::abs(CubeCorner(corner).dot(up_)));
  }
  scale_ = std::min(half_width / extent_x, half_height / extent_y);
}

Eigen::Vector3d ScatterProjection::ToCube(const Eigen::Vector3d& p) const {
  return (2.0 * (p - low_).array() / (high_ - low_).array() - 1.0).matrix();
}

Eigen::Vector3d ScatterProjection::FromCube(const Eigen::Vector3d& q) const {
  return (low_.array() + (q.array() + 1.0) / 2.0 * (high_ - low_).array()).matrix();
}

Point ScatterProjection::Project(const Eigen::Vector3d& data_point) const {
  const Eigen::Vector3d q = ToCube(data_point);
  return {centre_.x + scale_ * q.dot(right_), centre_.y - scale_ * q.dot(up_)};
}

double ScatterProjection::Depth(const Eigen::Vector3d& data_point) const {
  return ToCube(data_point).dot(towards_viewer_);
}

void DataBox(const Eigen::MatrixXd& points, Eigen::Vector3d& low, Eigen::Vector3d& high) {
  for (int axis = 0; axis < 3; ++axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      if (!points.row(i).allFinite()) continue;
      lo = std::min(lo, points(i, axis));
      hi = std::max(hi, points(i, axis));
    }
    if (!(lo <= hi)) lo = hi = 0;
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) lo -= 0.5, hi += 0.5;
    low[axis] = lo;
    high[axis] = hi;
  }
}

ScatterProjection PanelProjection(const Eigen::MatrixXd& points, bool has_title,
                                  bool has_colour_bar, double left, double top, double width,
                                  double height) {
  const double cube_right = left + width - (has_colour_bar ? kColourBarWidth : 10);
  const double title_height = has_title ? kPanelTitleHeight : 0;
  const double cube_left = left + 20;  // the third axis' labels and name sit left of the cube
  const Point centre{(cube_left + cube_right) / 2,
                     top + title_height + (height - title_height) / 2};
  Eigen::Vector3d low, high;
  DataBox(points, low, high);
  // Room outside the cube for tick labels and axis names.
  return ScatterProjection(low, high, centre, (cube_right - cube_left) / 2 - 34,
                           (height - title_height) / 2 - 30);
}

void DrawScatterPanel(const Eigen::MatrixXd& points, const Eigen::VectorXd& colour,
                      const std::string& colour_name, const std::string& title, double left,
                      double top, double width, double height, Canvas& canvas, bool cyclic) {
  if (points.cols() != 3 || colour.size() != points.rows()) {
    throw std::invalid_argument("scatter panel '" + title + "': points are " +
                                std::to_string(points.rows()) + " x " +
                                std::to_string(points.cols()) + " (need N x 3), colour has " +
                                std::to_string(colour.size()) + " values");
  }
  const bool has_bar = !colour_name.empty();
  const double cube_right = left + width - (has_bar ? kColourBarWidth : 10);
  const double title_height = title.empty() ? 0 : kPanelTitleHeight;
  const ScatterProjection projection =
      PanelProjection(points, !title.empty(), has_bar, left, top, width, height);
  const Point centre = projection.Project(projection.FromCube(Eigen::Vector3d::Zero()));
  if (!title.empty()) {
    canvas.Text({(left + cube_right) / 2, top + 14}, title,
                {kTitleSize, kInk, TextAnchor::kMiddle, true});
  }
  DrawBox(projection, centre, canvas);
  double colour_low = -std::numbers::pi, colour_high = std::numbers::pi;
  if (!cyclic) FiniteRange(colour, colour_low, colour_high);
  const ColourMap map = cyclic ? CyclicColour : Viridis;
  std::vector<Eigen::Index> order;
  std::vector<double> depth(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) continue;
    order.push_back(i);
    depth[i] = projection.Depth(points.row(i).transpose());
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return depth[a] < depth[b]; });
  const double span = colour_high > colour_low ? colour_high - colour_low : 1.0;
  for (Eigen::Index i : order) {
    const Rgb fill = !has_bar                   ? SeriesPalette().front()
                     : std::isfinite(colour[i]) ? map((colour[i] - colour_low) / span)
                                                : kNoValue;
    canvas.FillCircle(projection.Project(points.row(i).transpose()), kPointRadius, fill);
  }
  if (has_bar) {
    DrawColourBar(colour_name, map, colour_low, colour_high, cube_right + 14,
                  top + title_height + 30, top + height - 30, canvas);
  }
}

}  // namespace srl::runtime
