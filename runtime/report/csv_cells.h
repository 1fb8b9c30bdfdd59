// The little CSV reading our own record files need (no quoting: their cells never hold
// commas): lines, cells, and numbers as FormatDouble writes them.
#pragma once

#include <string>
#include <vector>

namespace srl::runtime {

/// Lines without their '\n' (and a trailing '\r'); no empty last line for a final newline.
std::vector<std::string> SplitCsvLines(const std::string& text);
/// Cells of one line, split at every ','.
std::vector<std::string> SplitCsvCells(const std::string& line);
/// A number as FormatDouble writes it, or "nan", "inf", "-inf"; false for anything else.
bool ParseCsvNumber(const std::string& text, double& out);

}  // namespace srl::runtime
