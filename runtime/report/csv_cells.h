// The CSV of srl's files (RFC 4180): writing one field, and reading records and cells, with
// quoted fields, as the tables write them, and numbers as FormatDouble writes them.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace srl::runtime {

/// RFC 4180: a field holding a comma, quote or line break is quoted, quotes doubled.
std::string CsvField(const std::string& text);
/// The records of `text`, without their "\n" or "\r\n"; a line break inside a quoted field
/// stays in its record. No empty last record for a final newline.
std::vector<std::string> SplitCsvLines(const std::string& text);
/// Cells of one record, split at every ',' outside quotes. A cell that starts with '"' is
/// quoted (CsvField): its text up to the closing quote, a doubled quote read as one; nullopt
/// when the closing quote is missing or followed by anything but ','. A quote inside an
/// unquoted cell is kept as text.
std::optional<std::vector<std::string>> SplitCsvCells(const std::string& line);
/// A number as FormatDouble writes it, or "nan", "inf", "-inf"; false for anything else.
bool ParseCsvNumber(const std::string& text, double& out);

}  // namespace srl::runtime
