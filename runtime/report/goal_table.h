// Goal tables: how often a variant's final mean policy reaches the task's goal, from the
// final_policy.csv of its runs (docs/batch.md), e.g. the tactile claim "the final policy
// brings the pole within 1 degree of the centre in roll-outs of at least 10 steps".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/report/goal_record.h"

namespace srl::runtime {

/// What counts: roll-outs of at least `min_steps` steps; "within" means a goal distance
/// below `within_deg`.
struct GoalCriterion {
  double within_deg = 1.0;
  int min_steps = 10;
};

struct GoalRunResult {
  std::string group;  // the run name without its seed part
  bool failed = false;
  bool missing = false;  // not run to completion yet
  /// The run's final_policy.csv; nullopt for a completed run without one (made before
  /// srl wrote it).
  std::optional<std::vector<GoalRolloutRecord>> rollouts;
};

struct GoalRow {
  std::string group;
  int runs = 0;  // planned runs of the group
  int failed = 0;
  int missing = 0;
  int without_record = 0;  // completed without final_policy.csv
  int counted = 0;         // runs in the statistics: completed, with at least one long roll-out
  int rollouts = 0;        // long roll-outs (>= min_steps) of the counted runs, pooled
  /// Per run, the percentage of its long roll-outs that end (final state) within the
  /// threshold and that come within it at some state; mean and sample std over counted runs.
  double ended_mean = 0, ended_std = 0;
  double reached_mean = 0, reached_std = 0;
  /// Median over the pooled long roll-outs of the final distance, degrees.
  double median_final_deg = 0;
};

/// One row per group, in order of first appearance.
std::vector<GoalRow> SummarizeGoal(const std::vector<GoalRunResult>& runs,
                                   const GoalCriterion& criterion);

/// Markdown: variant | runs | long roll-outs | ended within | came within | median final
/// distance; rows without counted runs say why ("n/a (2 of 5 runs failed)", "n/a (not run
/// yet)", "n/a (no final-policy record)"); "(k of n runs)" where only k are counted.
std::string GoalTableMarkdown(const std::vector<GoalRow>& rows, const GoalCriterion& criterion);
/// CSV readable by pandas with default arguments: header `variant,runs,failed,missing,
/// without_record,counted,rollouts,ended_mean,ended_std,reached_mean,reached_std,
/// median_final_deg`; rows without counted runs get empty numeric cells.
std::string GoalTableCsv(const std::vector<GoalRow>& rows);
/// The same as a booktabs LaTeX table with `caption` (empty: none).
std::string GoalTableLatex(const std::vector<GoalRow>& rows, const GoalCriterion& criterion,
                           const std::string& caption);

}  // namespace srl::runtime
