// Exploration diagnostics of a few runs (the chosen seeds of one variant): five line charts
// stacked over one roll-out axis, drawn from each run's curve.csv records.
#pragma once

#include <string>
#include <vector>

#include "runtime/report/canvas.h"
#include "runtime/report/figures.h"
#include "runtime/report/iteration_record.h"
#include "runtime/report/line_chart.h"

namespace srl::runtime {

/// One run of the figure, in its own colour in every panel.
struct DiagnosticsRun {
  std::string label;                     // legend text, e.g. "seed 3" or "seed 1 (failed)"
  std::vector<IterationRecord> records;  // its curve; empty: a legend entry without a line
};

struct DiagnosticsFigure {
  std::string title;
  std::vector<DiagnosticsRun> runs;  // colours in this order
};

/// A panel of the figure: its chart, the layout it is drawn with, and its height.
struct DiagnosticsPanel {
  LineChart chart;
  ChartLayout layout;
  double height = 0;  // logical units; the width is kLineChartWidth
};

/// The five panels, top to bottom: eval_reward (the mean policy's dashed), log10 of eta,
/// policy_noise_std (sigma_n; policy_std_mean dashed), at_limit on [0, 1] and log10 of policy_kl. The
/// panels share the x range (roll-outs) and their margins, so their plot areas line up; the
/// title is above the first, the x label under the last. Panels 2 to 5 leave out iteration 0
/// (the initial policy, made by no update) and values they cannot show (not finite; eta or policy_kl <= 0).
std::vector<DiagnosticsPanel> DiagnosticsPanels(const DiagnosticsFigure& figure);

/// Draws the panels one under the other on a canvas kLineChartWidth wide and as high as
/// their heights together.
void DrawDiagnosticsFigure(const std::vector<DiagnosticsPanel>& panels, Canvas& canvas);

/// Writes <stem>.svg and <stem>.png (atomically).
/// @throws std::runtime_error on I/O failure.
void WriteDiagnosticsFigure(const DiagnosticsFigure& figure, const std::string& stem);

}  // namespace srl::runtime
