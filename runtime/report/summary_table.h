// Aggregates runs over seeds into one row per variant: final reward and area under the
// learning curve, mean ± sample standard deviation, with failed runs counted.
#pragma once

#include <string>
#include <vector>

#include "runtime/report/iteration_record.h"

namespace srl::runtime {

struct RunResult {
  std::string group;  // the run name without its seed part, e.g. "fig4/vae5"
  std::vector<IterationRecord> records;
  bool failed = false;
};

struct SummaryRow {
  std::string group;
  int runs = 0;
  int failed = 0;
  double final_mean = 0, final_std = 0;  // eval_reward of the last iteration
  double auc_mean = 0, auc_std = 0;      // AreaUnderCurve
};

/// Trapezoidal area under eval_reward against roll-outs, divided by the roll-out span: the
/// curve's average height, in reward per step. A single point gives its own value.
double AreaUnderCurve(const std::vector<IterationRecord>& records);

/// One row per group, in order of first appearance; failed runs are left out of the
/// statistics and counted.
std::vector<SummaryRow> Summarize(const std::vector<RunResult>& runs);

/// Markdown table: variant | runs | final reward | area under curve ("n/a (k of n runs
/// failed)" where runs failed).
std::string SummaryMarkdown(const std::vector<SummaryRow>& rows);

/// Group name of a run: its name without the trailing "/seed-<k>".
std::string RunGroup(const std::string& run_name);

}  // namespace srl::runtime
