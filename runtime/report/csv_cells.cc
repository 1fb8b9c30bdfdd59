#include "runtime/report/csv_cells.h"

#include <charconv>
#include <cmath>

namespace srl::runtime {

std::vector<std::string> SplitCsvLines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> SplitCsvCells(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

bool ParseCsvNumber(const std::string& text, double& out) {
  if (text == "nan") return out = std::nan(""), true;
  if (text == "inf") return out = INFINITY, true;
  if (text == "-inf") return out = -INFINITY, true;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace srl::runtime
