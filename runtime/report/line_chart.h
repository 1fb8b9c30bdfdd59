// Learning-curve charts: nice-number axes, grid, one coloured series per variant with
// mean ± std error bars, legend outside the plot on the right. Drawn on any Canvas.
#pragma once

#include <string>
#include <vector>

#include "runtime/report/canvas.h"
#include "runtime/report/figures.h"

namespace srl::runtime {

/// Tick positions in [low, high] at a 1-2-5 step times a power of ten, about `target_count`
/// of them, with the decimals that the step needs.
struct AxisTicks {
  std::vector<double> values;
  double step = 0;
  int decimals = 0;
};
/// low < high (both finite) gives at least two ticks; otherwise the one value `low`.
AxisTicks NiceTicks(double low, double high, int target_count = 6);
/// `value` with `decimals` decimals, a minus sign (U+2212) for negatives, never "-0".
std::string TickLabel(double value, int decimals);

/// An axis interval: the data's [min, max] widened by `margin_fraction` of the span on each
/// side; a single value (or none) gets a unit-sized interval around it (or [0, 1]).
struct AxisRange {
  double low = 0, high = 1;
};
AxisRange PaddedRange(double min_value, double max_value, double margin_fraction);

/// Logical size of a chart; the PNG is drawn at kChartPngScale pixels per unit.
inline constexpr double kLineChartWidth = 720;
inline constexpr double kLineChartHeight = 440;
inline constexpr double kChartPngScale = 2.0;

/// Draws `chart` filling a canvas of width x height logical units.
/// @throws std::invalid_argument when a series' x, mean and std differ in length.
void DrawLineChart(const LineChart& chart, double width, double height, Canvas& canvas);

}  // namespace srl::runtime
