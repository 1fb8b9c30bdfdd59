#include "runtime/world/pendulum_config.h"

#include <cmath>
#include <numbers>

#include "runtime/core/config_problems.h"

namespace srl::runtime {

std::string_view ToString(PendulumStart start) { return EnumName(start); }
std::string_view ToString(AngleWrap wrap) { return EnumName(wrap); }
std::string_view ToString(IntegrationMethod method) { return EnumName(method); }
std::optional<PendulumStart> ParsePendulumStart(std::string_view text) {
  return EnumFromName<PendulumStart>(text);
}
std::optional<AngleWrap> ParseAngleWrap(std::string_view text) {
  return EnumFromName<AngleWrap>(text);
}
std::optional<IntegrationMethod> ParseIntegrationMethod(std::string_view text) {
  return EnumFromName<IntegrationMethod>(text);
}

std::vector<std::string> PendulumConfig::Validate() const {
  std::vector<std::string> problems = CheckFields(*this);
  if (max_solver_steps < 1) {
    problems.push_back("max_solver_steps = " + std::to_string(max_solver_steps) +
                       ": must be >= 1");
  }
  return problems;
}

double WrapAngle(double theta, AngleWrap wrap) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double lo = wrap == AngleWrap::kAsymmetric ? -0.5 * std::numbers::pi : -std::numbers::pi;
  double wrapped = theta - kTwoPi * std::floor((theta - lo) / kTwoPi);
  // Rounding can land exactly on the excluded upper end (or just below the lower one).
  if (wrapped >= lo + kTwoPi) wrapped -= kTwoPi;
  if (wrapped < lo) wrapped += kTwoPi;
  return wrapped;
}

}  // namespace srl::runtime
