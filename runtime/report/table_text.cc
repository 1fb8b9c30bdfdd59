#include "runtime/report/table_text.h"

#include <cmath>

namespace srl::runtime {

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

std::string LatexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '_':
      case '%':
      case '&':
      case '#':
      case '$':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace srl::runtime
