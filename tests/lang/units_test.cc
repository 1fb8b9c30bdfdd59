#include "lang/units.h"

#include <gtest/gtest.h>

#include <numbers>

namespace srl::lang {
namespace {

ast::Unit MakeUnit(const std::vector<std::tuple<char, std::string, int>>& factors) {
  ast::Unit unit;
  for (const auto& [op, name, exponent] : factors) {
    ast::Unit::Factor factor;
    factor.op = op;
    factor.name.text = name;
    factor.exponent = exponent;
    unit.factors.push_back(factor);
  }
  return unit;
}

TEST(UnitsTest, WordsConvertToSi) {
  EXPECT_DOUBLE_EQ(LookUpUnit("ms")->scale, 1e-3);
  EXPECT_EQ(LookUpUnit("ms")->dimension, Dimension::Time());
  EXPECT_DOUBLE_EQ(LookUpUnit("cm")->scale, 1e-2);
  EXPECT_DOUBLE_EQ(LookUpUnit("mm")->scale, 1e-3);
  EXPECT_DOUBLE_EQ(LookUpUnit("g")->scale, 1e-3);
  EXPECT_EQ(LookUpUnit("g")->dimension, Dimension::Mass());
  EXPECT_DOUBLE_EQ(LookUpUnit("kHz")->scale, 1e3);
  EXPECT_EQ(LookUpUnit("Hz")->dimension, Dimension::Time().Power(-1));
  EXPECT_EQ(LookUpUnit("N")->dimension, Dimension::Force());
  EXPECT_EQ(LookUpUnit("iterations")->dimension, Dimension::Iterations());
  EXPECT_FALSE(LookUpUnit("Ms").has_value());
}

TEST(UnitsTest, DegreesAreRadians) {
  EXPECT_DOUBLE_EQ(LookUpUnit("deg")->scale, std::numbers::pi / 180.0);
  EXPECT_EQ(LookUpUnit("deg")->dimension, Dimension::Angle());
}

TEST(UnitsTest, PercentIsAHundredthWithoutDimension) {
  EXPECT_DOUBLE_EQ(LookUpUnit("%")->scale, 0.01);
  EXPECT_TRUE(LookUpUnit("%")->dimension.dimensionless());
}

TEST(UnitsTest, ProductsAndQuotientsCombineDimensions) {
  DiagnosticSink sink;
  auto friction = EvaluateUnit(MakeUnit({{'*', "N", 1}, {'*', "m", 1}, {'*', "s", 1}}), sink);
  ASSERT_TRUE(friction.has_value());
  EXPECT_EQ(friction->dimension, Dimension::TorqueTime());
  EXPECT_EQ(friction->dimension.BaseUnits(), "m^2*kg/s");
  auto gravity = EvaluateUnit(MakeUnit({{'*', "m", 1}, {'/', "s", 2}}), sink);
  ASSERT_TRUE(gravity.has_value());
  EXPECT_EQ(gravity->dimension, Dimension::Acceleration());
  auto millis_squared = EvaluateUnit(MakeUnit({{'*', "ms", 2}}), sink);
  EXPECT_DOUBLE_EQ(millis_squared->scale, 1e-6);
  auto per_ms = EvaluateUnit(MakeUnit({{'*', "rad", 1}, {'/', "ms", 1}}), sink);
  EXPECT_DOUBLE_EQ(per_ms->scale, 1e3);
  EXPECT_EQ(per_ms->dimension, Dimension::AngularVelocity());
  EXPECT_FALSE(sink.has_errors());
}

TEST(UnitsTest, UnknownUnitIsAnErrorWithSuggestion) {
  DiagnosticSink sink;
  EXPECT_FALSE(EvaluateUnit(MakeUnit({{'*', "N", 1}, {'*', "mss", 1}}), sink).has_value());
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].message, "unknown unit 'mss'");
  ASSERT_EQ(sink.diagnostics()[0].notes.size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].notes[0].message, "did you mean 'ms'?");
}

TEST(UnitsTest, HugeExponentsAreRejected) {
  DiagnosticSink sink;
  EXPECT_FALSE(EvaluateUnit(MakeUnit({{'*', "N", 2147483647}}), sink).has_value());
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].message, "unit exponent 2147483647 is out of range (at most 16)");
}

TEST(UnitsTest, DimensionsDescribeThemselves) {
  EXPECT_EQ(Dimension::Time().Describe(), "a time (s)");
  EXPECT_EQ(Dimension::Torque().Describe(), "a torque (N*m)");
  EXPECT_EQ(Dimension::Iterations().Describe(), "a number of iterations");
  EXPECT_EQ(Dimension::None().Describe(), "a plain number");
  EXPECT_EQ((Dimension::Mass() * Dimension::Time()).Describe(), "a quantity in kg*s");
  EXPECT_EQ(Dimension::Acceleration().PreferredUnit(), "m/s^2");
  EXPECT_TRUE(Dimension::Rollouts().is_count());
  EXPECT_FALSE(Dimension::Time().is_count());
}

}  // namespace
}  // namespace srl::lang
