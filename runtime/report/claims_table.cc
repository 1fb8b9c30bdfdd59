#include "runtime/report/claims_table.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "runtime/report/csv_cells.h"
#include "runtime/report/summary_table.h"

namespace srl::runtime {
namespace {

std::string Printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// p in four decimals, or in scientific notation below 0.0001 (so that it never reads 0).
std::string PText(double p) {
  if (std::isnan(p)) return "n/a";
  return Printf(p >= 1e-4 || p == 0.0 ? "%.4f" : "%.1e", p);
}

std::string SeedsText(const std::vector<int>& seeds, const char* separator) {
  std::string text;
  for (size_t i = 0; i < seeds.size(); ++i) {
    text += (i > 0 ? separator : "") + std::to_string(seeds[i]);
  }
  return text;
}

// "5", or "4 of 5" when some planned pairs are missing.
std::string PairsText(const ClaimComparison& c) {
  const std::string n = std::to_string(c.test.n);
  return c.test.n == c.planned ? n : n + " of " + std::to_string(c.planned);
}

// Markdown cells hold no line breaks or bars.
std::string Cell(const std::string& text) {
  std::string cell;
  for (char c : text) cell += c == '\n' ? std::string(" ") : c == '|' ? "\\|" : std::string(1, c);
  return cell;
}

// The statistics of a comparison as Markdown cells: n, seeds, mean, std, t p, Wilcoxon p,
// verdict.
std::string StatisticsCells(const ClaimComparison& c) {
  const PairedTest& t = c.test;
  return PairsText(c) + " | " + (c.seeds.empty() ? "—" : SeedsText(c.seeds, ", ")) + " | " +
         (t.n > 0 ? Printf("%+.2f", t.mean) : "n/a") + " | " +
         (t.n > 1 ? Printf("%.2f", t.std) : "n/a") + " | " + PText(t.t_p) + " | " +
         PText(t.wilcoxon_p) + " | " + c.verdict + " |\n";
}

}  // namespace

std::optional<ClaimMetric> ParseClaimMetric(const std::string& text, int after_rollouts) {
  if (text == "final") return ClaimMetric{ClaimMetric::Kind::kFinal, 0};
  if (text == "area") return ClaimMetric{ClaimMetric::Kind::kArea, 0};
  if (text == "after") return ClaimMetric{ClaimMetric::Kind::kAfter, after_rollouts};
  return std::nullopt;
}

std::string ClaimMetricText(const ClaimMetric& metric) {
  switch (metric.kind) {
    case ClaimMetric::Kind::kFinal:
      return "final";
    case ClaimMetric::Kind::kArea:
      return "area";
    case ClaimMetric::Kind::kAfter:
      return "after " + std::to_string(metric.after_rollouts) + " rollouts";
  }
  return "";
}

std::optional<double> ClaimMetricValue(const std::vector<IterationRecord>& records,
                                       const ClaimMetric& metric) {
  if (records.empty()) return std::nullopt;
  switch (metric.kind) {
    case ClaimMetric::Kind::kFinal:
      return FinalReward(records);
    case ClaimMetric::Kind::kArea:
      return AreaUnderCurve(records);
    case ClaimMetric::Kind::kAfter:
      return RewardAfterRollouts(records, metric.after_rollouts);
  }
  return std::nullopt;
}

std::string ClaimVerdict(const PairedTest& test) {
  if (test.n < kMinClaimPairs) return kTooFewSeeds;
  if (test.mean == 0.0) return kNoDifference;
  const bool significant = test.t_p < kClaimAlpha;
  if (test.mean > 0.0) return significant ? kReproduced : kSameDirection;
  return significant ? kContradicted : kOppositeDirection;
}

ClaimComparison CompareClaimRuns(const ClaimMetric& metric, const std::vector<ClaimRun>& better,
                                 const std::vector<ClaimRun>& other) {
  std::map<uint64_t, const ClaimRun*> others;
  for (const ClaimRun& run : other) others.emplace(run.seed, &run);
  std::map<int, double> differences;  // by the better run's seed index, so ascending
  ClaimComparison comparison;
  for (const ClaimRun& run : better) {
    const auto pair = others.find(run.seed);
    if (pair == others.end()) continue;
    ++comparison.planned;
    if (!run.completed || !pair->second->completed) continue;
    const std::optional<double> a = ClaimMetricValue(run.records, metric);
    const std::optional<double> b = ClaimMetricValue(pair->second->records, metric);
    if (a && b) differences[run.seed_index] = *a - *b;
  }
  std::vector<double> values;
  for (const auto& [seed, difference] : differences) {
    comparison.seeds.push_back(seed);
    values.push_back(difference);
  }
  comparison.test = ComparePaired(values);
  comparison.verdict = ClaimVerdict(comparison.test);
  return comparison;
}

std::string ClaimsMarkdownSections(const std::vector<ClaimRow>& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    const ClaimRow& row = rows[i];
    if (i == 0 || rows[i - 1].claim != row.claim || rows[i - 1].experiment != row.experiment) {
      out += (i == 0 ? "## " : "\n## ") + row.claim + (row.title.empty() ? "" : ": " + row.title);
      out += "\n\nPaper: " + Cell(row.paper) + "\n\n";
      out +=
          "| better | other | metric | n | seeds | mean difference | std | t-test p | "
          "Wilcoxon p | verdict |\n"
          "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | --- |\n";
    }
    out += "| " + row.better + " | " + row.other + " | " + row.metric + " | " +
           StatisticsCells(row.comparison);
  }
  return out;
}

std::string ClaimsMarkdownOverview(const std::vector<ClaimRow>& rows) {
  std::string out =
      "| experiment | claim | better | other | metric | n | seeds | mean difference | std | "
      "t-test p | Wilcoxon p | verdict |\n"
      "| --- | --- | --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | --- |\n";
  std::map<std::string, int> counts;
  for (const ClaimRow& row : rows) {
    out += "| " + row.experiment + " | " + row.claim + " | " + row.better + " | " + row.other +
           " | " + row.metric + " | " + StatisticsCells(row.comparison);
    ++counts[row.comparison.verdict];
  }
  out += "\n| verdict | comparisons |\n| --- | ---: |\n";
  for (const char* verdict : {kReproduced, kSameDirection, kNoDifference, kOppositeDirection,
                              kContradicted, kTooFewSeeds}) {
    out += "| " + std::string(verdict) + " | " + std::to_string(counts[verdict]) + " |\n";
  }
  out += "\nThe paper's statements:\n\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i - 1].claim == rows[i].claim && rows[i - 1].experiment == rows[i].experiment)
      continue;
    out += "- `" + rows[i].experiment + "/" + rows[i].claim + "`: " + Cell(rows[i].paper) + "\n";
  }
  return out;
}

std::string ClaimsCsv(const std::vector<ClaimRow>& rows) {
  std::string out =
      "experiment,claim,title,paper,better,other,metric,n,planned,seeds,mean_difference,std,t_p,"
      "wilcoxon_p,verdict\n";
  for (const ClaimRow& row : rows) {
    const PairedTest& t = row.comparison.test;
    out += CsvField(row.experiment) + "," + CsvField(row.claim) + "," + CsvField(row.title) + "," +
           CsvField(row.paper) + "," + CsvField(row.better) + "," + CsvField(row.other) + "," +
           CsvField(row.metric) + "," + std::to_string(t.n) + "," +
           std::to_string(row.comparison.planned) + "," + SeedsText(row.comparison.seeds, " ") +
           "," + (t.n > 0 ? Printf("%.6f", t.mean) : "") + "," +
           (t.n > 1 ? Printf("%.6f", t.std) : "") + "," + (t.n > 1 ? Printf("%.6g", t.t_p) : "") +
           "," + (t.n > 0 ? Printf("%.6g", t.wilcoxon_p) : "") + "," +
           CsvField(row.comparison.verdict) + "\n";
  }
  return out;
}

}  // namespace srl::runtime
