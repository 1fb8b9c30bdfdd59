#include "runtime/report/summary_table.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace srl::runtime {
namespace {

void MeanStd(const std::vector<double>& values, double& mean, double& std) {
  mean = std = 0.0;
  if (values.empty()) return;
  for (double v : values) mean += v;
  mean /= values.size();
  if (values.size() < 2) return;
  double sum_squares = 0.0;
  for (double v : values) sum_squares += (v - mean) * (v - mean);
  std = std::sqrt(sum_squares / (values.size() - 1));
}

std::string PlusMinus(double mean, double std) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.2f ± %.2f", mean, std);
  return buffer;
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
      if (run->failed || run->records.empty()) {
        ++row.failed;
        continue;
      }
      finals.push_back(run->records.back().eval_reward);
      areas.push_back(AreaUnderCurve(run->records));
    }
    MeanStd(finals, row.final_mean, row.final_std);
    MeanStd(areas, row.auc_mean, row.auc_std);
    rows.push_back(row);
  }
  return rows;
}

std::string SummaryMarkdown(const std::vector<SummaryRow>& rows) {
  std::string out =
      "| variant | runs | final reward per step | area under curve |\n"
      "| --- | ---: | ---: | ---: |\n";
  for (const SummaryRow& row : rows) {
    std::string final_cell, auc_cell;
    if (row.failed > 0) {
      final_cell = auc_cell = "n/a (" + std::to_string(row.failed) + " of " +
                              std::to_string(row.runs) + " runs failed)";
    } else {
      final_cell = PlusMinus(row.final_mean, row.final_std);
      auc_cell = PlusMinus(row.auc_mean, row.auc_std);
    }
    out += "| " + row.group + " | " + std::to_string(row.runs) + " | " + final_cell + " | " +
           auc_cell + " |\n";
  }
  return out;
}

std::optional<SummaryMetric> ParseSummaryMetric(const std::string&) {
  throw std::logic_error("ParseSummaryMetric: not implemented yet");
}
std::string SummaryMarkdown(const std::vector<SummaryRow>&, SummaryMetric) {
  throw std::logic_error("SummaryMarkdown: not implemented yet");
}
std::string SummaryCsv(const std::vector<SummaryRow>&, SummaryMetric) {
  throw std::logic_error("SummaryCsv: not implemented yet");
}
std::string SummaryLatex(const std::vector<SummaryRow>&, const std::string&, SummaryMetric) {
  throw std::logic_error("SummaryLatex: not implemented yet");
}

}  // namespace srl::runtime
