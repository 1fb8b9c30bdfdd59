#include "runtime/report/goal_table.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "runtime/report/iteration_record.h"
#include "runtime/report/csv_cells.h"
#include "runtime/report/table_text.h"

namespace srl::runtime {
namespace {

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

// Why a row has no statistics, or "" when it has some.
std::string NoStatistics(const GoalRow& row) {
  if (row.counted > 0) return "";
  if (row.failed > 0) {
    return "n/a (" + std::to_string(row.failed) + " of " + std::to_string(row.runs) +
           " runs failed)";
  }
  if (row.without_record > 0) return "n/a (no final-policy record)";
  if (row.missing > 0) return "n/a (not run yet)";
  return "n/a (no roll-out long enough)";
}

std::string PartialNote(const GoalRow& row) {
  if (row.counted == row.runs) return "";
  return " (" + std::to_string(row.counted) + " of " + std::to_string(row.runs) + " runs)";
}

std::string DegreesText(double degrees) {
  // Whole numbers without decimals: "1", else as given ("0.5").
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%g", degrees);
  return buffer;
}

}  // namespace

std::vector<GoalRow> SummarizeGoal(const std::vector<GoalRunResult>& runs,
                                   const GoalCriterion& criterion) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const GoalRunResult*>> groups;
  for (const GoalRunResult& run : runs) {
    if (groups.find(run.group) == groups.end()) order.push_back(run.group);
    groups[run.group].push_back(&run);
  }
  std::vector<GoalRow> rows;
  for (const std::string& group : order) {
    GoalRow row;
    row.group = group;
    std::vector<double> ended, reached, finals;
    for (const GoalRunResult* run : groups[group]) {
      ++row.runs;
      if (run->missing) {
        ++row.missing;
        continue;
      }
      if (run->failed) {
        ++row.failed;
        continue;
      }
      if (!run->rollouts) {
        ++row.without_record;
        continue;
      }
      int long_rollouts = 0, ended_within = 0, reached_within = 0;
      for (const GoalRolloutRecord& r : *run->rollouts) {
        if (r.steps < criterion.min_steps) continue;
        ++long_rollouts;
        ended_within += r.final_deg < criterion.within_deg;
        reached_within += r.min_deg < criterion.within_deg;
        finals.push_back(r.final_deg);
      }
      if (long_rollouts == 0) continue;
      ++row.counted;
      row.rollouts += long_rollouts;
      ended.push_back(100.0 * ended_within / long_rollouts);
      reached.push_back(100.0 * reached_within / long_rollouts);
    }
    MeanStd(ended, row.ended_mean, row.ended_std);
    MeanStd(reached, row.reached_mean, row.reached_std);
    row.median_final_deg = Median(finals);
    rows.push_back(row);
  }
  return rows;
}

std::string GoalTableMarkdown(const std::vector<GoalRow>& rows, const GoalCriterion& criterion) {
  const std::string within = DegreesText(criterion.within_deg);
  const std::string steps = std::to_string(criterion.min_steps);
  std::string out = "| variant | runs | roll-outs of ≥ " + steps + " steps | ended within " +
                    within + "° (%) | came within " + within +
                    "° (%) | median final distance (°) |\n"
                    "| --- | ---: | ---: | ---: | ---: | ---: |\n";
  for (const GoalRow& row : rows) {
    out += "| " + row.group + " | " + std::to_string(row.runs) + " | ";
    const std::string none = NoStatistics(row);
    if (!none.empty()) {
      out += none + " | " + none + " | " + none + " | " + none + " |\n";
      continue;
    }
    const std::string partial = PartialNote(row);
    out += std::to_string(row.rollouts) + partial + " | " + Fixed(row.ended_mean, 1) + " ± " +
           Fixed(row.ended_std, 1) + " | " + Fixed(row.reached_mean, 1) + " ± " +
           Fixed(row.reached_std, 1) + " | " + Fixed(row.median_final_deg, 2) + " |\n";
  }
  return out;
}

std::string GoalTableCsv(const std::vector<GoalRow>& rows) {
  std::string out =
      "variant,runs,failed,missing,without_record,counted,rollouts,ended_mean,ended_std,"
      "reached_mean,reached_std,median_final_deg\n";
  for (const GoalRow& row : rows) {
    out += CsvField(row.group) + "," + std::to_string(row.runs) + "," +
           std::to_string(row.failed) + "," + std::to_string(row.missing) + "," +
           std::to_string(row.without_record) + "," + std::to_string(row.counted) + "," +
           std::to_string(row.rollouts);
    const double values[] = {row.ended_mean,   row.ended_std, row.reached_mean,
                             row.reached_std, row.median_final_deg};
    for (double value : values) {
      out += ',';
      if (row.counted > 0) out += FormatDouble(value);
    }
    out += '\n';
  }
  return out;
}

std::string GoalTableLatex(const std::vector<GoalRow>& rows, const GoalCriterion& criterion,
                           const std::string& caption) {
  const std::string within = DegreesText(criterion.within_deg);
  std::string out = "\\begin{table}[ht]\n\\centering\n";
  if (!caption.empty()) out += "\\caption{" + LatexEscape(caption) + "}\n";
  out += "\\begin{tabular}{lrrrrr}\n\\toprule\nvariant & runs & roll-outs of $\\geq " +
         std::to_string(criterion.min_steps) + "$ steps & ended within $" + within +
         "^\\circ$ (\\%) & came within $" + within +
         "^\\circ$ (\\%) & median final distance ($^\\circ$) \\\\\n\\midrule\n";
  for (const GoalRow& row : rows) {
    out += LatexEscape(row.group) + " & " + std::to_string(row.runs);
    const std::string none = NoStatistics(row);
    if (!none.empty()) {
      out += " & " + none + " & " + none + " & " + none + " & " + none + " \\\\\n";
      continue;
    }
    out += " & " + std::to_string(row.rollouts) + PartialNote(row) + " & $" +
           Fixed(row.ended_mean, 1) + " \\pm " + Fixed(row.ended_std, 1) + "$ & $" +
           Fixed(row.reached_mean, 1) + " \\pm " + Fixed(row.reached_std, 1) + "$ & " +
           Fixed(row.median_final_deg, 2) + " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out;
}

}  // namespace srl::runtime
