// The learning results that results/findings.md and README.md state are those srl batch
// generated: each row of their claims summaries has the numbers and the verdict of its row of
// results/claims.csv, and findings.md lists every row there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "runtime/core/atomic_file.h"
#include "runtime/report/csv_cells.h"

namespace srl::runtime {
namespace {

const char kBegin[] = "<!-- claims summary";
const char kEnd[] = "<!-- end of claims summary -->";

std::string Source(const std::string& path) { return ReadFile(std::string(SRL_SOURCE_DIR) + "/" + path); }

std::string Trim(const std::string& text) {
  const size_t first = text.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(' ') - first + 1);
}

// The cells of a Markdown table row ("| a | b |" -> {"a", "b"}); `|` inside backticks is
// not expected in these tables.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = line.find('|');
  while (start != std::string::npos) {
    const size_t end = line.find('|', start + 1);
    if (end == std::string::npos) break;
    cells.push_back(Trim(line.substr(start + 1, end - start - 1)));
    start = end;
  }
  return cells;
}

std::string Printf(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// As claims.md writes a p value.
std::string PText(double p) { return Printf(p >= 1e-4 || p == 0.0 ? "%.4f" : "%.1e", p); }

struct CsvRow {
  std::string mean, n, t_p, verdict;
};

// results/claims.csv by "experiment/claim better vs other".
std::map<std::string, CsvRow> GeneratedClaims() {
  std::map<std::string, CsvRow> rows;
  const std::vector<std::string> lines = SplitCsvLines(Source("results/claims.csv"));
  EXPECT_FALSE(lines.empty());
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto cells = SplitCsvCells(lines[i]);
    if (!cells || cells->size() != 15) {
      ADD_FAILURE() << "results/claims.csv line " << i + 1 << ": " << lines[i];
      continue;
    }
    const std::vector<std::string>& c = *cells;
    double mean = 0.0, p = 0.0;
    CsvRow row;
    row.n = c[7];
    row.mean = ParseCsvNumber(c[10], mean) ? Printf("%+.2f", mean) : "n/a";
    row.t_p = ParseCsvNumber(c[12], p) ? PText(p) : "n/a";
    row.verdict = c[14];
    rows[c[0] + "/" + c[1] + " " + c[4] + " vs " + c[5]] = row;
  }
  return rows;
}

// Checks every row of the claims summary of `file` against the generated rows; returns the
// keys it lists.
std::vector<std::string> CheckSummary(const std::string& file,
                                      const std::map<std::string, CsvRow>& generated) {
  const std::string text = Source(file);
  const size_t begin = text.find(kBegin), end = text.find(kEnd);
  EXPECT_NE(begin, std::string::npos) << file << " has no claims summary";
  EXPECT_NE(end, std::string::npos) << file << " has no end of its claims summary";
  if (begin == std::string::npos || end == std::string::npos) return {};
  std::vector<std::string> listed;
  const std::vector<std::string> lines = SplitCsvLines(text.substr(begin, end - begin));
  for (const std::string& line : lines) {
    if (line.rfind("| ", 0) != 0 || line.rfind("| ---", 0) == 0 || line.rfind("| claim |", 0) == 0)
      continue;
    // | experiment/claim | better vs other | the paper | mean (n) | p | verdict |
    const std::vector<std::string> cells = Cells(line);
    if (cells.size() != 6) {
      ADD_FAILURE() << file << ": a summary row of " << cells.size() << " cells: " << line;
      continue;
    }
    const std::string key = cells[0] + " " + cells[1];
    listed.push_back(key);
    const auto it = generated.find(key);
    if (it == generated.end()) {
      ADD_FAILURE() << file << ": " << key << " is not a row of results/claims.csv";
      continue;
    }
    EXPECT_EQ(cells[3], it->second.mean + " (" + it->second.n + ")") << file << ": " << key;
    EXPECT_EQ(cells[4], it->second.t_p) << file << ": " << key;
    EXPECT_EQ(cells[5], it->second.verdict) << file << ": " << key;
  }
  return listed;
}

TEST(FindingsTest, FindingsSummaryIsTheGeneratedClaimsEveryOne) {
  const std::map<std::string, CsvRow> generated = GeneratedClaims();
  const std::vector<std::string> listed = CheckSummary("results/findings.md", generated);
  for (const auto& [key, row] : generated) {
    EXPECT_EQ(std::count(listed.begin(), listed.end(), key), 1)
        << key << " should be listed once in the summary of results/findings.md";
  }
}

TEST(FindingsTest, ReadmeHeadlineRowsAreGeneratedClaims) {
  const std::vector<std::string> listed = CheckSummary("README.md", GeneratedClaims());
  EXPECT_FALSE(listed.empty());
}

}  // namespace
}  // namespace srl::runtime
