// Learning-curve charts: nice-number axes, grid, one coloured series per variant with
// mean ± std error bars, legend outside the plot on the right. Drawn on any Canvas.
#pragma once

#include <optional>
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

/// Room left of a chart's plot area (y label and tick labels) and right of it (the legend).
struct ChartMargins {
  double left = 0, right = 0;
};

/// Fixed axes and margins for a chart drawn with others: charts stacked over one x axis get
/// the same x range and margins, so that their plot areas line up.
struct ChartLayout {
  std::optional<AxisRange> x_range, y_range;  // nullopt: the data's padded extent
  ChartMargins min_margins;                   // at least this much room beside the plot area
  /// Shift series sideways so that error bars at one x stay apart; false draws every series
  /// at its x exactly (charts without error bars whose x must match another chart's).
  bool dodge = true;
};

/// The room `chart` needs beside its plot area under `layout` (its min_margins ignored).
ChartMargins LineChartMargins(const LineChart& chart, const ChartLayout& layout = {});

/// Logical size of a chart; the PNG is drawn at kChartPngScale pixels per unit.
inline constexpr double kLineChartWidth = 720;
inline constexpr double kLineChartHeight = 440;
inline constexpr double kChartPngScale = 2.0;

/// Draws `chart` filling a canvas of width x height logical units. An empty x label is left
/// out (its room stays).
/// @throws std::invalid_argument when a series' x, mean and std differ in length.
void DrawLineChart(const LineChart& chart, double width, double height, Canvas& canvas,
                   const ChartLayout& layout = {});

}  // namespace srl::runtime
