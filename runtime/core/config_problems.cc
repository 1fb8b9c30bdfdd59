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

void ConfigProblems::InRange(const lang::KeyDecl& key, double value) {
  const lang::FieldSchema& f = key.partial_schema();
  bool ok = std::isfinite(value);
  if (f.min) ok = ok && (f.min_inclusive ? value >= *f.min : value > *f.min);
  if (f.max) ok = ok && (f.max_inclusive ? value <= *f.max : value < *f.max);
  if (ok) return;
  const std::string range = f.RangeText();
  const std::string constraint = range.empty() ? "must be finite" : "must be " + range;
  Check(false, key.name().c_str(), value, constraint.c_str());
}

}  // namespace srl::runtime
