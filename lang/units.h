// Units of the experiment language: each unit word is an SI scale and a dimension vector over
// m, kg, s, rad and the count dimensions iterations, rollouts and steps.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostics.h"

namespace srl::lang {

/// Exponents over the base dimensions, in the order of Dimension::kBaseNames.
struct Dimension {
  static constexpr int kBaseCount = 7;
  static constexpr std::array<const char*, kBaseCount> kBaseNames = {
      "m", "kg", "s", "rad", "iterations", "rollouts", "steps"};
  std::array<int, kBaseCount> exponents{};

  static Dimension None() { return {}; }
  static Dimension Base(int index, int exponent = 1);
  static Dimension Length() { return Base(0); }
  static Dimension Mass() { return Base(1); }
  static Dimension Time() { return Base(2); }
  static Dimension Angle() { return Base(3); }
  static Dimension Iterations() { return Base(4); }
  static Dimension Rollouts() { return Base(5); }
  static Dimension Steps() { return Base(6); }
  static Dimension Frequency() { return Base(2, -1); }
  static Dimension Force();            // kg*m/s^2
  static Dimension Torque();           // N*m
  static Dimension TorqueTime();       // N*m*s
  static Dimension Acceleration();     // m/s^2
  static Dimension AngularVelocity();  // rad/s

  bool dimensionless() const { return *this == None(); }
  /// True for a single count dimension (iterations, rollouts or steps).
  bool is_count() const;
  Dimension operator*(const Dimension& other) const;
  Dimension Power(int exponent) const;
  bool operator==(const Dimension& other) const = default;

  /// The base-unit spelling, e.g. "kg*m^2/s", or "1" when dimensionless.
  std::string BaseUnits() const;
  /// A readable name with its unit, e.g. "a time (s)", "a torque (N*m)", "a number of
  /// iterations", "a plain number"; falls back to the base units.
  std::string Describe() const;
  /// The usual unit to write for this dimension ("s", "N*m", "iterations").
  std::string PreferredUnit() const;
};

/// A unit word or expression: value_in_si = number * scale.
struct UnitValue {
  double scale = 1.0;
  Dimension dimension;
};

/// The unit `word` ("ms", "N", "%", "deg", "iterations"), if it is known.
std::optional<UnitValue> LookUpUnit(std::string_view word);
/// Every unit word, in documentation order.
const std::vector<std::string>& UnitWords();

/// Evaluates `m/s^2`, `N*m*s`, `%`. Unknown factors are reported (with a suggestion) and
/// give nullopt.
std::optional<UnitValue> EvaluateUnit(const ast::Unit& unit, DiagnosticSink& sink);

}  // namespace srl::lang
