#include "runtime/report/diagnostics_figure.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "runtime/report/figure_files.h"
#include "runtime/report/offset_canvas.h"

namespace srl::runtime {
namespace {

using Column = std::function<double(const IterationRecord&)>;

// Panels are at least this high; a long legend (17 units a line) makes them higher.
constexpr double kMinPanelHeight = 230;
constexpr double kLegendLine = 17;

// One run's values of `column` as a line without error bars. Iteration 0 is left out when
// `updates_only` (the initial policy has no update to diagnose), and so is every value that
// is not finite.
CurveSeries Series(const std::string& label, const std::vector<IterationRecord>& records,
                   const Column& column, bool updates_only, int colour, bool dashed) {
  CurveSeries series;
  series.label = label;
  series.style = {colour, dashed, false};
  for (const IterationRecord& record : records) {
    if (updates_only && record.iteration == 0) continue;
    const double value = column(record);
    if (!std::isfinite(value)) continue;
    series.x.push_back(record.rollouts);
    series.mean.push_back(value);
    series.std.push_back(0.0);
  }
  return series;
}

struct PanelSpec {
  std::string y_label;
  Column solid;
  bool updates_only = true;
  Column dashed = nullptr;   // a second column of the same run, dashed
  std::string dashed_label;  // appended to the run's label in the legend
  bool fraction = false;     // drawn on a fixed [0, 1] axis
};

std::vector<PanelSpec> PanelSpecs() {
  return {
      {"eval_reward (per step)", [](const IterationRecord& r) { return r.eval_reward; }, false,
       [](const IterationRecord& r) { return r.eval_mean_policy_reward; }, ", mean policy"},
      // The temperature spans decades; the chart has a linear axis, so its logarithm is drawn.
      {"log10 eta",
       [](const IterationRecord& r) {
         return r.eta > 0 ? std::log10(r.eta) : std::numeric_limits<double>::quiet_NaN();
       },
       true, nullptr, ""},
      {"policy_noise_std (action units)",
       [](const IterationRecord& r) { return r.policy_noise_std; }, true,
       [](const IterationRecord& r) { return r.policy_std_mean; }, ", policy_std_mean"},
      {"at_limit (fraction)", [](const IterationRecord& r) { return r.at_limit; }, true, nullptr,
       "", true},
      // KL between successive policies spans decades too (0.01 to more than 10).
      {"log10 policy_kl",
       [](const IterationRecord& r) {
         return r.policy_kl > 0 ? std::log10(r.policy_kl)
                                : std::numeric_limits<double>::quiet_NaN();
       },
       true, nullptr, ""},
  };
}

LineChart Chart(const PanelSpec& spec, const DiagnosticsFigure& figure) {
  LineChart chart;
  chart.y_label = spec.y_label;
  chart.x_label = "";
  for (size_t i = 0; i < figure.runs.size(); ++i) {
    const DiagnosticsRun& run = figure.runs[i];
    const int colour = static_cast<int>(i);
    chart.series.push_back(
        Series(run.label, run.records, spec.solid, spec.updates_only, colour, false));
    if (spec.dashed && !run.records.empty()) {
      chart.series.push_back(Series(run.label + spec.dashed_label, run.records, spec.dashed,
                                    spec.updates_only, colour, true));
    }
  }
  return chart;
}

// The roll-out range of every record (iteration 0 included): the x axis of every panel.
AxisRange SharedXRange(const DiagnosticsFigure& figure) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const DiagnosticsRun& run : figure.runs) {
    for (const IterationRecord& record : run.records) {
      low = std::min(low, static_cast<double>(record.rollouts));
      high = std::max(high, static_cast<double>(record.rollouts));
    }
  }
  return PaddedRange(low, high, 0.03);
}

}  // namespace

std::vector<DiagnosticsPanel> DiagnosticsPanels(const DiagnosticsFigure& figure) {
  const std::vector<PanelSpec> specs = PanelSpecs();
  std::vector<DiagnosticsPanel> panels;
  ChartMargins widest;
  for (size_t p = 0; p < specs.size(); ++p) {
    DiagnosticsPanel panel;
    panel.chart = Chart(specs[p], figure);
    panel.layout.x_range = SharedXRange(figure);
    panel.layout.dodge = false;
    if (specs[p].fraction) panel.layout.y_range = PaddedRange(0.0, 1.0, 0.06);
    const ChartMargins needed = LineChartMargins(panel.chart, panel.layout);
    widest.left = std::max(widest.left, needed.left);
    widest.right = std::max(widest.right, needed.right);
    const double legend = kLegendLine * static_cast<double>(panel.chart.series.size());
    panel.height = std::max(kMinPanelHeight, legend + 80);
    panels.push_back(std::move(panel));
  }
  for (DiagnosticsPanel& panel : panels) panel.layout.min_margins = widest;
  panels.front().chart.title = figure.title;
  panels.back().chart.x_label = "roll-outs";
  return panels;
}

void DrawDiagnosticsFigure(const std::vector<DiagnosticsPanel>& panels, Canvas& canvas) {
  double top = 0;
  for (const DiagnosticsPanel& panel : panels) {
    OffsetCanvas placed(canvas, 0, top);
    DrawLineChart(panel.chart, kLineChartWidth, panel.height, placed, panel.layout);
    top += panel.height;
  }
}

void WriteDiagnosticsFigure(const DiagnosticsFigure& figure, const std::string& stem) {
  const std::vector<DiagnosticsPanel> panels = DiagnosticsPanels(figure);
  double height = 0;
  for (const DiagnosticsPanel& panel : panels) height += panel.height;
  WriteSvgAndPng(
      kLineChartWidth, height, kChartPngScale,
      [&](Canvas& canvas) { DrawDiagnosticsFigure(panels, canvas); }, stem);
}

}  // namespace srl::runtime
