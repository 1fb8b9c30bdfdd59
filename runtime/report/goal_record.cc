#include "runtime/report/goal_record.h"

#include <stdexcept>

#include "runtime/report/csv_cells.h"
#include "runtime/report/iteration_record.h"

namespace srl::runtime {
namespace {

constexpr const char* kHeader = "rollout,steps,end,start_deg,final_deg,min_deg,reward_per_step";
constexpr int kColumns = 7;

bool Fail(std::string* error, size_t line, const std::string& message) {
  if (error) *error = "line " + std::to_string(line) + ": " + message;
  return false;
}

// A whole number held exactly by a double (roll-out indices and step counts).
bool ParseCount(const std::string& text, int& out) {
  double value = 0;
  if (!ParseCsvNumber(text, value) || value < 0 || value > 1e9 ||
      value != static_cast<double>(static_cast<int>(value))) {
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

}  // namespace

std::string GoalCsv(const std::vector<GoalRolloutRecord>& records) {
  std::string out = std::string(kHeader) + "\n";
  for (const GoalRolloutRecord& r : records) {
    if (r.end.empty() || r.end.find_first_of(",\n\r") != std::string::npos) {
      throw std::invalid_argument("final_policy.csv: bad end reason '" + r.end + "'");
    }
    out += std::to_string(r.rollout) + "," + std::to_string(r.steps) + "," + r.end + "," +
           FormatDouble(r.start_deg) + "," + FormatDouble(r.final_deg) + "," +
           FormatDouble(r.min_deg) + "," + FormatDouble(r.reward_per_step) + "\n";
  }
  return out;
}

std::optional<std::vector<GoalRolloutRecord>> ParseGoalCsv(const std::string& text,
                                                           std::string* error) {
  const std::vector<std::string> lines = SplitCsvLines(text);
  if (lines.empty() || lines[0] != kHeader) {
    Fail(error, 1, std::string("expected the header ") + kHeader);
    return std::nullopt;
  }
  std::vector<GoalRolloutRecord> records;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::optional<std::vector<std::string>> row = SplitCsvCells(lines[i]);
    if (!row) {
      Fail(error, i + 1, "malformed quoted cell");
      return std::nullopt;
    }
    const std::vector<std::string>& cells = *row;
    if (cells.size() != kColumns) {
      Fail(error, i + 1,
           std::to_string(cells.size()) + " cells, expected " + std::to_string(kColumns));
      return std::nullopt;
    }
    GoalRolloutRecord r;
    r.end = cells[2];
    const bool ok = ParseCount(cells[0], r.rollout) && ParseCount(cells[1], r.steps) &&
                    !r.end.empty() && ParseCsvNumber(cells[3], r.start_deg) &&
                    ParseCsvNumber(cells[4], r.final_deg) &&
                    ParseCsvNumber(cells[5], r.min_deg) &&
                    ParseCsvNumber(cells[6], r.reward_per_step);
    if (!ok) {
      Fail(error, i + 1, "malformed cell in '" + lines[i] + "'");
      return std::nullopt;
    }
    records.push_back(std::move(r));
  }
  return records;
}

}  // namespace srl::runtime
