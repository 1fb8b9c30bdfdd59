#include "runtime/report/csv_cells.h"

#include <charconv>
#include <cmath>

namespace srl::runtime {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> SplitCsvLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  auto end_line = [&] {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    line.clear();
  };
  bool quoted = false, cell_start = true;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      line += c;
      if (c != '"') continue;
      // A doubled quote is a quote of the text; a single one closes the field.
      if (i + 1 < text.size() && text[i + 1] == '"') {
        line += text[++i];
      } else {
        quoted = false;
      }
      continue;
    }
    if (c == '\n') {
      end_line();
      cell_start = true;
      continue;
    }
    quoted = cell_start && c == '"';
    cell_start = c == ',';
    line += c;
  }
  if (!line.empty()) end_line();
  return lines;
}

std::optional<std::vector<std::string>> SplitCsvCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool cell_start = true;
  for (size_t i = 0; i < line.size();) {
    const char c = line[i];
    if (cell_start && c == '"') {
      for (++i;; ++i) {
        if (i == line.size()) return std::nullopt;  // no closing quote
        if (line[i] != '"') {
          cells.back() += line[i];
        } else if (i + 1 < line.size() && line[i + 1] == '"') {
          cells.back() += line[++i];
        } else {
          break;
        }
      }
      ++i;  // past the closing quote
      if (i < line.size() && line[i] != ',') return std::nullopt;
      cell_start = false;
      continue;
    }
    if (c == ',') {
      cells.emplace_back();
      cell_start = true;
    } else {
      cells.back() += c;
      cell_start = false;
    }
    ++i;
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
