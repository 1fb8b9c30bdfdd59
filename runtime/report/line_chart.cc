#include "runtime/report/line_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace srl::runtime {
namespace {

constexpr Rgb kInk{34, 34, 34};
constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kWhite{255, 255, 255};
constexpr double kTitleSize = 13, kLabelSize = 11, kTickSize = 10, kLegendSize = 10;
constexpr double kTickLength = 4;
constexpr double kLineWidth = 1.6;
// Series are shifted sideways by this much each (logical units) so that the error bars of
// variants evaluated at the same roll-out count do not hide one another.
constexpr double kDodge = 2.0;

struct Frame {
  double left, top, right, bottom;  // the plot area in canvas units
  AxisRange x, y;
  double MapX(double v) const { return left + (v - x.low) / (x.high - x.low) * (right - left); }
  double MapY(double v) const { return bottom - (v - y.low) / (y.high - y.low) * (bottom - top); }
};

void CheckSeries(const CurveSeries& series) {
  if (series.x.size() != series.mean.size() || series.x.size() != series.std.size()) {
    throw std::invalid_argument("line chart series '" + series.label + "': x has " +
                                std::to_string(series.x.size()) + " values, mean " +
                                std::to_string(series.mean.size()) + ", std " +
                                std::to_string(series.std.size()));
  }
}

// Data extent over all finite points; error bars count towards y.
void DataExtent(const LineChart& chart, AxisRange& x, AxisRange& y) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (const CurveSeries& series : chart.series) {
    for (size_t i = 0; i < series.x.size(); ++i) {
      if (!std::isfinite(series.x[i]) || !std::isfinite(series.mean[i])) continue;
      const double spread = std::isfinite(series.std[i]) ? std::abs(series.std[i]) : 0.0;
      x_min = std::min(x_min, series.x[i]);
      x_max = std::max(x_max, series.x[i]);
      y_min = std::min(y_min, series.mean[i] - spread);
      y_max = std::max(y_max, series.mean[i] + spread);
    }
  }
  x = PaddedRange(x_min, x_max, 0.03);
  y = PaddedRange(y_min, y_max, 0.06);
}

double LegendWidth(const LineChart& chart) {
  double widest = 0;
  for (const CurveSeries& series : chart.series) {
    widest = std::max(widest, TextWidth(series.label, kLegendSize));
  }
  return chart.series.empty() ? 0 : 28 + widest;
}

void DrawAxes(const LineChart& chart, const Frame& f, const AxisTicks& x_ticks,
              const AxisTicks& y_ticks, Canvas& canvas) {
  for (double v : x_ticks.values)
    canvas.Line({f.MapX(v), f.top}, {f.MapX(v), f.bottom}, kGrid, 0.8);
  for (double v : y_ticks.values)
    canvas.Line({f.left, f.MapY(v)}, {f.right, f.MapY(v)}, kGrid, 0.8);
  canvas.StrokeRect(f.left, f.top, f.right - f.left, f.bottom - f.top, kInk, 0.9);
  TextStyle tick{kTickSize, kInk, TextAnchor::kMiddle};
  for (double v : x_ticks.values) {
    const double px = f.MapX(v);
    canvas.Line({px, f.bottom}, {px, f.bottom + kTickLength}, kInk, 0.9);
    canvas.Text({px, f.bottom + kTickLength + 3 + kTickSize * 0.75}, TickLabel(v, x_ticks.decimals),
                tick);
  }
  tick.anchor = TextAnchor::kEnd;
  for (double v : y_ticks.values) {
    const double py = f.MapY(v);
    canvas.Line({f.left - kTickLength, py}, {f.left, py}, kInk, 0.9);
    canvas.Text({f.left - kTickLength - 3, py + kTickSize * 0.35}, TickLabel(v, y_ticks.decimals),
                tick);
  }
  const double mid_x = (f.left + f.right) / 2, mid_y = (f.top + f.bottom) / 2;
  if (!chart.x_label.empty()) {
    canvas.Text({mid_x, f.bottom + kTickLength + 3 + kTickSize + 6 + kLabelSize * 0.75},
                chart.x_label, {kLabelSize, kInk, TextAnchor::kMiddle});
  }
  canvas.Text({10 + kLabelSize * 0.75, mid_y}, chart.y_label,
              {kLabelSize, kInk, TextAnchor::kMiddle, false, true});
  if (!chart.title.empty()) {
    canvas.Text({mid_x, f.top - 12}, chart.title, {kTitleSize, kInk, TextAnchor::kMiddle, true});
  }
}

// Draws `points` as a line, solid or dashed (dashes follow the path across its corners).
void DrawPath(const std::vector<Point>& points, Rgb colour, bool dashed, Canvas& canvas) {
  if (!dashed) return canvas.Polyline(points, colour, kLineWidth);
  constexpr double kDash = 6, kGap = 3.5;
  std::vector<Point> dash;
  double phase = 0;  // distance into the current dash (or gap) pattern
  bool drawing = true;
  for (size_t i = 1; i < points.size(); ++i) {
    const Point a = points[i - 1], b = points[i];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    double done = 0;
    if (drawing && dash.empty()) dash.push_back(a);
    while (length - done > 1e-12) {
      const double left_in_pattern = (drawing ? kDash : kGap) - phase;
      const double step = std::min(left_in_pattern, length - done);
      done += step;
      phase += step;
      const Point at{a.x + (b.x - a.x) * done / length, a.y + (b.y - a.y) * done / length};
      if (drawing) dash.push_back(at);
      if (phase >= (drawing ? kDash : kGap) - 1e-12) {
        if (drawing) canvas.Polyline(dash, colour, kLineWidth);
        dash.clear();
        drawing = !drawing;
        phase = 0;
        if (drawing) dash.push_back(at);
      }
    }
  }
  if (drawing) canvas.Polyline(dash, colour, kLineWidth);
}

// Filled for solid series, open (a ring) for dashed ones, so the two read apart in grey too.
void DrawMarker(Point at, Rgb colour, bool open, Canvas& canvas) {
  canvas.FillCircle(at, 2.6, colour);
  if (open) canvas.FillCircle(at, 1.3, kWhite);
}

Rgb SeriesColour(const CurveSeries& series, size_t position) {
  const std::vector<Rgb>& palette = SeriesPalette();
  const size_t index =
      series.style.colour_index >= 0 ? static_cast<size_t>(series.style.colour_index) : position;
  return palette[index % palette.size()];
}

void DrawSeries(const CurveSeries& series, double dodge, Rgb colour, const Frame& f,
                Canvas& canvas) {
  std::vector<Point> run;  // the current unbroken stretch of the line
  auto flush = [&] {
    DrawPath(run, colour, series.style.dashed, canvas);
    run.clear();
  };
  for (size_t i = 0; i < series.x.size(); ++i) {
    if (!std::isfinite(series.x[i]) || !std::isfinite(series.mean[i])) {
      flush();
      continue;
    }
    const double px = f.MapX(series.x[i]) + dodge;
    const double py = f.MapY(series.mean[i]);
    if (series.style.error_bars && std::isfinite(series.std[i]) && series.std[i] > 0) {
      const double lo = f.MapY(series.mean[i] - series.std[i]);
      const double hi = f.MapY(series.mean[i] + series.std[i]);
      canvas.Line({px, lo}, {px, hi}, colour, 1.0);
      canvas.Line({px - 3, lo}, {px + 3, lo}, colour, 1.0);
      canvas.Line({px - 3, hi}, {px + 3, hi}, colour, 1.0);
    }
    run.push_back({px, py});
  }
  flush();
  for (size_t i = 0; i < series.x.size(); ++i) {
    if (!std::isfinite(series.x[i]) || !std::isfinite(series.mean[i])) continue;
    const Point at{f.MapX(series.x[i]) + dodge, f.MapY(series.mean[i])};
    DrawMarker(at, colour, series.style.dashed, canvas);
  }
}

void DrawLegend(const LineChart& chart, double left, double top, Canvas& canvas) {
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Rgb colour = SeriesColour(chart.series[i], i);
    const double y = top + 8 + 17 * static_cast<double>(i);
    if (chart.series[i].style.dashed) {  // two dashes either side of the marker
      canvas.Line({left, y}, {left + 6.5, y}, colour, kLineWidth);
      canvas.Line({left + 13.5, y}, {left + 20, y}, colour, kLineWidth);
    } else {
      canvas.Line({left, y}, {left + 20, y}, colour, kLineWidth);
    }
    DrawMarker({left + 10, y}, colour, chart.series[i].style.dashed, canvas);
    canvas.Text({left + 26, y + kLegendSize * 0.35}, chart.series[i].label,
                {kLegendSize, kInk, TextAnchor::kStart});
  }
}

struct Axes {
  AxisRange x, y;
};

// The chart's axis ranges: the layout's where it fixes them, else the data's padded extent.
Axes AxesOf(const LineChart& chart, const ChartLayout& layout) {
  Axes axes;
  DataExtent(chart, axes.x, axes.y);
  if (layout.x_range) axes.x = *layout.x_range;
  if (layout.y_range) axes.y = *layout.y_range;
  return axes;
}

// Left: the rotated y label, the widest tick label and the ticks; right: the legend.
ChartMargins MarginsFor(const LineChart& chart, AxisRange y) {
  const AxisTicks y_ticks = NiceTicks(y.low, y.high);
  double widest_y_tick = 0;
  for (double v : y_ticks.values) {
    widest_y_tick = std::max(widest_y_tick, TextWidth(TickLabel(v, y_ticks.decimals), kTickSize));
  }
  const double legend_width = LegendWidth(chart);
  return {10 + kLabelSize + 8 + widest_y_tick + kTickLength + 3,
          16 + (legend_width > 0 ? legend_width + 14 : 0)};
}

}  // namespace

AxisTicks NiceTicks(double low, double high, int target_count) {
  AxisTicks ticks;
  if (!(std::isfinite(low) && std::isfinite(high) && high > low)) {
    ticks.values = {low};
    return ticks;
  }
  const double raw = (high - low) / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalised = raw / magnitude;
  const double factor = normalised < 1.5 ? 1 : normalised < 3 ? 2 : normalised < 7 ? 5 : 10;
  ticks.step = factor * magnitude;
  const double tolerance = 1e-9 * ticks.step;
  const long long first = static_cast<long long>(std::ceil((low - tolerance) / ticks.step));
  for (long long k = first; k * ticks.step <= high + tolerance; ++k) {
    ticks.values.push_back(k == 0 ? 0.0 : k * ticks.step);
  }
  if (ticks.values.size() < 2) return NiceTicks(low, high, target_count * 2);
  ticks.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(ticks.step) + 1e-9)));
  return ticks;
}

std::string TickLabel(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text = buffer;
  const bool all_zero = text.find_first_not_of("-0.") == std::string::npos;
  if (text.front() == '-') text.replace(0, 1, all_zero ? "" : "\u2212");
  return text;
}

AxisRange PaddedRange(double min_value, double max_value, double margin_fraction) {
  if (!(std::isfinite(min_value) && std::isfinite(max_value))) return {0, 1};
  if (max_value <= min_value) {
    const double half = std::max(0.5, 0.1 * std::abs(min_value));
    return {min_value - half, min_value + half};
  }
  const double margin = margin_fraction * (max_value - min_value);
  return {min_value - margin, max_value + margin};
}

ChartMargins LineChartMargins(const LineChart& chart, const ChartLayout& layout) {
  return MarginsFor(chart, AxesOf(chart, layout).y);
}

void DrawLineChart(const LineChart& chart, double width, double height, Canvas& canvas,
                   const ChartLayout& layout) {
  for (const CurveSeries& series : chart.series) CheckSeries(series);
  Frame f{};
  const Axes axes = AxesOf(chart, layout);
  f.x = axes.x;
  f.y = axes.y;
  const AxisTicks x_ticks = NiceTicks(f.x.low, f.x.high);
  const AxisTicks y_ticks = NiceTicks(f.y.low, f.y.high);
  const ChartMargins margins = MarginsFor(chart, f.y);
  const double legend_width = LegendWidth(chart);
  f.left = std::max(margins.left, layout.min_margins.left);
  f.top = chart.title.empty() ? 14 : 38;
  f.right = width - 16 - (legend_width > 0 ? legend_width + 14 : 0);
  if (width - f.right < layout.min_margins.right) f.right = width - layout.min_margins.right;
  f.bottom = height - (kTickLength + 3 + kTickSize + 6 + kLabelSize + 12);
  if (f.right - f.left < 80) f.right = f.left + 80;  // very long labels: the legend spills
  DrawAxes(chart, f, x_ticks, y_ticks, canvas);
  const double n = static_cast<double>(chart.series.size());
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const double dodge = layout.dodge ? (static_cast<double>(i) - (n - 1) / 2) * kDodge : 0.0;
    DrawSeries(chart.series[i], dodge, SeriesColour(chart.series[i], i), f, canvas);
  }
  if (legend_width > 0) DrawLegend(chart, f.right + 14, f.top, canvas);
}

}  // namespace srl::runtime
