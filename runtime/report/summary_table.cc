#include "runtime/report/summary_table.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "runtime/report/csv_cells.h"
#include "runtime/report/table_text.h"

namespace srl::runtime {
namespace {

std::string PlusMinus(double mean, double std) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2f ± %.2f", mean, std);
  return buffer;
}

std::string LatexPlusMinus(double mean, double std) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "$%.2f \\pm %.2f$", mean, std);
  return buffer;
}

std::string FailedCell(const SummaryRow& row) {
  return "n/a (" + std::to_string(row.failed) + " of " + std::to_string(row.runs) + " runs failed)";
}

// No statistics: runs failed, or none has completed yet.
bool WithoutStatistics(const SummaryRow& row) { return row.failed > 0 || row.completed() == 0; }

// The text of a row whose statistics are not shown.
std::string NoStatisticsCell(const SummaryRow& row) {
  return row.failed > 0 ? FailedCell(row) : "n/a (not run yet)";
}

// " (k of n runs)" when only some runs completed.
std::string PartialNote(const SummaryRow& row) {
  if (row.missing == 0) return "";
  return " (" + std::to_string(row.completed()) + " of " + std::to_string(row.runs) + " runs)";
}

}  // namespace

double AreaUnderCurve(const std::vector<IterationRecord>& records) {
  if (records.empty()) return 0.0;
  if (records.size() == 1) return records.front().eval_reward;
  double area = 0.0;
  for (size_t i = 1; i < records.size(); ++i) {
    const double width = records[i].rollouts - records[i - 1].rollouts;
    area += 0.5 * width * (records[i].eval_reward + records[i - 1].eval_reward);
  }
  const double span = records.back().rollouts - records.front().rollouts;
  return span > 0 ? area / span : records.back().eval_reward;
}

double FinalReward(const std::vector<IterationRecord>& records) {
  return records.empty() ? 0.0 : records.back().eval_reward;
}

std::optional<double> RewardAfterRollouts(const std::vector<IterationRecord>& records,
                                          int rollouts) {
  if (records.empty() || records.back().rollouts < rollouts) return std::nullopt;
  std::optional<double> reward;
  for (const IterationRecord& record : records) {
    if (record.rollouts > rollouts) break;
    reward = record.eval_reward;
  }
  return reward;
}

std::string RunGroup(const std::string& run_name) {
  const size_t slash = run_name.rfind("/seed-");
  return slash == std::string::npos ? run_name : run_name.substr(0, slash);
}

std::vector<SummaryRow> Summarize(const std::vector<RunResult>& runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const RunResult*>> groups;
  for (const RunResult& run : runs) {
    if (groups.find(run.group) == groups.end()) order.push_back(run.group);
    groups[run.group].push_back(&run);
  }
  std::vector<SummaryRow> rows;
  for (const std::string& group : order) {
    SummaryRow row;
    row.group = group;
    std::vector<double> finals, areas;
    for (const RunResult* run : groups[group]) {
      ++row.runs;
      if (run->missing) {
        ++row.missing;
        continue;
      }
      if (run->failed || run->records.empty()) {
        ++row.failed;
        continue;
      }
      finals.push_back(FinalReward(run->records));
      areas.push_back(AreaUnderCurve(run->records));
    }
    MeanStd(finals, row.final_mean, row.final_std);
    MeanStd(areas, row.auc_mean, row.auc_std);
    rows.push_back(row);
  }
  return rows;
}

std::string SummaryMarkdown(const std::vector<SummaryRow>& rows) {
  return SummaryMarkdown(rows, SummaryMetric::kBoth);
}

std::optional<SummaryMetric> ParseSummaryMetric(const std::string& text) {
  if (text == "both") return SummaryMetric::kBoth;
  if (text == "final") return SummaryMetric::kFinal;
  if (text == "auc") return SummaryMetric::kAuc;
  return std::nullopt;
}

std::string SummaryMarkdown(const std::vector<SummaryRow>& rows, SummaryMetric metric) {
  const bool final = metric != SummaryMetric::kAuc, auc = metric != SummaryMetric::kFinal;
  std::string out = std::string("| variant | runs |") + (final ? " final reward per step |" : "") +
                    (auc ? " area under curve |" : "") + "\n| --- | ---: |" +
                    (final ? " ---: |" : "") + (auc ? " ---: |" : "") + "\n";
  for (const SummaryRow& row : rows) {
    out += "| " + row.group + " | " + std::to_string(row.runs) + " |";
    auto cell = [&](double mean, double std) {
      out += ' ';
      out += WithoutStatistics(row) ? NoStatisticsCell(row) : PlusMinus(mean, std) + PartialNote(row);
      out += " |";
    };
    if (final) cell(row.final_mean, row.final_std);
    if (auc) cell(row.auc_mean, row.auc_std);
    out += "\n";
  }
  return out;
}

std::string SummaryCsv(const std::vector<SummaryRow>& rows, SummaryMetric metric) {
  const bool final = metric != SummaryMetric::kAuc, auc = metric != SummaryMetric::kFinal;
  std::string out = "variant,runs,failed,missing";
  if (final) out += ",final_mean,final_std";
  if (auc) out += ",auc_mean,auc_std";
  out += '\n';
  for (const SummaryRow& row : rows) {
    out += CsvField(row.group) + "," + std::to_string(row.runs) + "," +
           std::to_string(row.failed) + "," + std::to_string(row.missing);
    const bool empty = WithoutStatistics(row);
    auto cell = [&](double value) {
      out += ',';
      if (!empty) out += FormatDouble(value);
    };
    if (final) cell(row.final_mean), cell(row.final_std);
    if (auc) cell(row.auc_mean), cell(row.auc_std);
    out += '\n';
  }
  return out;
}

std::string SummaryLatex(const std::vector<SummaryRow>& rows, const std::string& caption,
                         SummaryMetric metric) {
  const bool final = metric != SummaryMetric::kAuc, auc = metric != SummaryMetric::kFinal;
  std::string out = "\\begin{table}[ht]\n\\centering\n";
  if (!caption.empty()) out += "\\caption{" + LatexEscape(caption) + "}\n";
  out += std::string("\\begin{tabular}{lr") + (final ? "r" : "") + (auc ? "r" : "") + "}\n";
  out += "\\toprule\nvariant & runs";
  if (final) out += " & final reward per step";
  if (auc) out += " & area under curve";
  out += " \\\\\n\\midrule\n";
  for (const SummaryRow& row : rows) {
    out += LatexEscape(row.group) + " & " + std::to_string(row.runs);
    const bool none = WithoutStatistics(row);
    const std::string partial = PartialNote(row);
    if (final) {
      out += " & " + (none ? NoStatisticsCell(row)
                           : LatexPlusMinus(row.final_mean, row.final_std) + partial);
    }
    if (auc) {
      out += " & " + (none ? NoStatisticsCell(row)
                           : LatexPlusMinus(row.auc_mean, row.auc_std) + partial);
    }
    out += " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out;
}

}  // namespace srl::runtime
