// Aggregates runs over seeds into one row per variant: final reward and area under the
// learning curve, mean ± sample standard deviation, with failed runs counted.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/report/iteration_record.h"

namespace srl::runtime {

struct RunResult {
  std::string group;  // the run name without its seed part, e.g. "fig4/vae5"
  std::vector<IterationRecord> records;
  bool failed = false;
  /// Not run to completion yet (a partial batch): left out of the statistics and counted,
  /// but not a failure.
  bool missing = false;
};

struct SummaryRow {
  std::string group;
  int runs = 0;     // planned runs of the group
  int failed = 0;
  int missing = 0;  // not run to completion yet
  int completed() const { return runs - failed - missing; }
  double final_mean = 0, final_std = 0;  // eval_reward of the last iteration
  double auc_mean = 0, auc_std = 0;      // AreaUnderCurve
};

/// Trapezoidal area under eval_reward against roll-outs, divided by the roll-out span: the
/// curve's average height, in reward per step. A single point gives its own value.
double AreaUnderCurve(const std::vector<IterationRecord>& records);

/// eval_reward of the last evaluation: a table's "final reward". 0 for no records.
double FinalReward(const std::vector<IterationRecord>& records);

/// eval_reward of the last evaluation made after at most `rollouts` roll-outs: the curve read
/// at x = rollouts, as a figure's curve holds its value until the next evaluation. nullopt
/// when the curve does not reach `rollouts` (its last evaluation comes earlier) or starts
/// after it.
std::optional<double> RewardAfterRollouts(const std::vector<IterationRecord>& records,
                                          int rollouts);

/// One row per group, in order of first appearance; failed and missing runs are left out of
/// the statistics and counted.
std::vector<SummaryRow> Summarize(const std::vector<RunResult>& runs);

/// Which statistics a table shows (the experiment language's `table { metric = ... }`).
enum class SummaryMetric { kBoth, kFinal, kAuc };
/// "both", "final", "auc" -> the metric; nullopt for anything else.
std::optional<SummaryMetric> ParseSummaryMetric(const std::string& text);

/// Markdown table: variant | runs | final reward | area under curve ("n/a (k of n runs
/// failed)" where runs failed; "n/a (not run yet)" where none completed; "m ± s (k of n
/// runs)" where only k completed and none failed).
std::string SummaryMarkdown(const std::vector<SummaryRow>& rows);
/// The same with only the chosen statistics' columns.
std::string SummaryMarkdown(const std::vector<SummaryRow>& rows, SummaryMetric metric);

/// CSV readable by pandas with default arguments: header
/// `variant,runs,failed,missing,final_mean,final_std,auc_mean,auc_std` (only the chosen
/// metric's columns), numbers by FormatDouble; groups with failed runs or without a completed
/// run get empty numeric cells.
/// Variant names holding ',' or '"' are quoted.
std::string SummaryCsv(const std::vector<SummaryRow>& rows,
                       SummaryMetric metric = SummaryMetric::kBoth);

/// A LaTeX table (booktabs: \toprule, \midrule, \bottomrule) in a table environment with
/// `caption` (empty: none); mean $\pm$ std with two decimals, "n/a (k of n runs failed)"
/// where runs failed; _ % & # $ { } ~ ^ and backslash in text are escaped.
std::string SummaryLatex(const std::vector<SummaryRow>& rows, const std::string& caption,
                         SummaryMetric metric = SummaryMetric::kBoth);

/// Group name of a run: its name without the trailing "/seed-<k>".
std::string RunGroup(const std::string& run_name);

}  // namespace srl::runtime
