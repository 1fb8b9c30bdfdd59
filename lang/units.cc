#include "lang/units.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "lang/spelling.h"
#include "lang/str_cat.h"

namespace srl::lang {
namespace {

struct UnitEntry {
  const char* word;
  double scale;
  Dimension dimension;
};

const std::vector<UnitEntry>& UnitTable() {
  static const std::vector<UnitEntry> table = {
      {"m", 1.0, Dimension::Length()},
      {"cm", 1e-2, Dimension::Length()},
      {"mm", 1e-3, Dimension::Length()},
      {"kg", 1.0, Dimension::Mass()},
      {"g", 1e-3, Dimension::Mass()},
      {"s", 1.0, Dimension::Time()},
      {"ms", 1e-3, Dimension::Time()},
      {"Hz", 1.0, Dimension::Frequency()},
      {"kHz", 1e3, Dimension::Frequency()},
      {"N", 1.0, Dimension::Force()},
      {"rad", 1.0, Dimension::Angle()},
      {"deg", std::numbers::pi / 180.0, Dimension::Angle()},
      {"%", 0.01, Dimension::None()},
      {"iterations", 1.0, Dimension::Iterations()},
      {"rollouts", 1.0, Dimension::Rollouts()},
      {"steps", 1.0, Dimension::Steps()},
  };
  return table;
}

struct NamedDimension {
  Dimension dimension;
  const char* name;  // with its article
  const char* unit;
};

const std::vector<NamedDimension>& NamedDimensions() {
  static const std::vector<NamedDimension> names = {
      {Dimension::None(), "a plain number", ""},
      {Dimension::Length(), "a length", "m"},
      {Dimension::Mass(), "a mass", "kg"},
      {Dimension::Time(), "a time", "s"},
      {Dimension::Angle(), "an angle", "rad"},
      {Dimension::Frequency(), "a frequency", "Hz"},
      {Dimension::Force(), "a force", "N"},
      {Dimension::Torque(), "a torque", "N*m"},
      {Dimension::TorqueTime(), "a torque times time", "N*m*s"},
      {Dimension::Acceleration(), "an acceleration", "m/s^2"},
      {Dimension::AngularVelocity(), "an angular velocity", "rad/s"},
      {Dimension::Iterations(), "a number of iterations", "iterations"},
      {Dimension::Rollouts(), "a number of rollouts", "rollouts"},
      {Dimension::Steps(), "a number of steps", "steps"},
  };
  return names;
}

}  // namespace

Dimension Dimension::Base(int index, int exponent) {
  Dimension d;
  d.exponents[index] = exponent;
  return d;
}
Dimension Dimension::Force() { return Mass() * Length() * Time().Power(-2); }
Dimension Dimension::Torque() { return Force() * Length(); }
Dimension Dimension::TorqueTime() { return Torque() * Time(); }
Dimension Dimension::Acceleration() { return Length() * Time().Power(-2); }
Dimension Dimension::AngularVelocity() { return Angle() * Time().Power(-1); }

bool Dimension::is_count() const {
  return *this == Iterations() || *this == Rollouts() || *this == Steps();
}

Dimension Dimension::operator*(const Dimension& other) const {
  Dimension d;
  for (int i = 0; i < kBaseCount; ++i) d.exponents[i] = exponents[i] + other.exponents[i];
  return d;
}

Dimension Dimension::Power(int exponent) const {
  Dimension d;
  for (int i = 0; i < kBaseCount; ++i) d.exponents[i] = exponents[i] * exponent;
  return d;
}

std::string Dimension::BaseUnits() const {
  std::string numerator, denominator;
  for (int i = 0; i < kBaseCount; ++i) {
    const int e = exponents[i];
    if (e == 0) continue;
    std::string& side = e > 0 ? numerator : denominator;
    if (!side.empty()) side += "*";
    side += kBaseNames[i];
    if (std::abs(e) != 1) side += StrCat("^", std::to_string(std::abs(e)));
  }
  if (numerator.empty() && denominator.empty()) return "1";
  if (numerator.empty()) return StrCat("1/", denominator);
  return denominator.empty() ? numerator : StrCat(numerator, "/", denominator);
}

std::string Dimension::Describe() const {
  for (const NamedDimension& named : NamedDimensions()) {
    if (named.dimension != *this) continue;
    std::string text = named.name;
    if (!is_count() && !dimensionless()) text += std::string(" (") + named.unit + ")";
    return text;
  }
  return "a quantity in " + BaseUnits();
}

std::string Dimension::PreferredUnit() const {
  for (const NamedDimension& named : NamedDimensions()) {
    if (named.dimension == *this) return named.unit;
  }
  return BaseUnits();
}

std::optional<UnitValue> LookUpUnit(std::string_view word) {
  for (const UnitEntry& entry : UnitTable()) {
    if (word == entry.word) return UnitValue{entry.scale, entry.dimension};
  }
  return std::nullopt;
}

const std::vector<std::string>& UnitWords() {
  static const std::vector<std::string> words = [] {
    std::vector<std::string> all;
    for (const UnitEntry& entry : UnitTable()) all.push_back(entry.word);
    return all;
  }();
  return words;
}

std::optional<UnitValue> EvaluateUnit(const ast::Unit& unit, DiagnosticSink& sink) {
  UnitValue result;
  bool ok = true;
  for (const ast::Unit::Factor& factor : unit.factors) {
    std::optional<UnitValue> word = LookUpUnit(factor.name.text);
    if (!word) {
      Diagnostic& d = sink.Error(factor.name.range, "unknown unit '" + factor.name.text + "'");
      if (auto match = ClosestMatch(factor.name.text, UnitWords())) {
        d.notes.push_back({factor.name.range, "did you mean '" + *match + "'?"});
      }
      ok = false;
      continue;
    }
    if (factor.exponent > 16 || factor.exponent < -16) {
      sink.Error(factor.name.range, StrCat("unit exponent ", std::to_string(factor.exponent),
                                           " is out of range (at most 16)"));
      ok = false;
      continue;
    }
    const int exponent = factor.op == '/' ? -factor.exponent : factor.exponent;
    result.scale *= std::pow(word->scale, exponent);
    result.dimension = result.dimension * word->dimension.Power(exponent);
  }
  if (!ok) return std::nullopt;
  return result;
}

}  // namespace srl::lang
