#include "runtime/core/config_problems.h"

#include <cmath>
#include <sstream>

namespace srl::runtime {

void ConfigProblems::Check(bool ok, const char* field, double value, const char* constraint) {
  if (ok) return;
  std::ostringstream text;
  text << field << " = " << value << ": " << constraint;
  messages_.push_back(text.str());
}

void ConfigProblems::Positive(const char* field, double value) {
  Check(std::isfinite(value) && value > 0.0, field, value, "must be > 0");
}

void ConfigProblems::NonNegative(const char* field, double value) {
  Check(std::isfinite(value) && value >= 0.0, field, value, "must be >= 0");
}

}  // namespace srl::runtime
