// Cell text shared by the summary and goal tables: statistics over seeds and LaTeX escapes
// (CSV fields: csv_cells.h).
#pragma once

#include <string>
#include <vector>

namespace srl::runtime {

/// Mean and sample standard deviation (0 for fewer than two values; both 0 for none).
void MeanStd(const std::vector<double>& values, double& mean, double& std);

/// _ % & # $ { } escaped with a backslash; backslash, ~ and ^ as text commands.
std::string LatexEscape(const std::string& text);

}  // namespace srl::runtime
