#include "runtime/world/pendulum_config.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "runtime/core/config_problems.h"

namespace srl::runtime {

std::string_view ToString(PendulumStart start) {
  switch (start) {
    case PendulumStart::kHanging:
      return "hanging";
    case PendulumStart::kUpright:
      return "upright";
    case PendulumStart::kUniform:
      return "uniform";
  }
  return "unknown";
}

std::string_view ToString(AngleWrap wrap) {
  return wrap == AngleWrap::kAsymmetric ? "asymmetric" : "symmetric";
}

std::string_view ToString(IntegrationMethod method) {
  return method == IntegrationMethod::kBdf ? "bdf" : "adams";
}

std::optional<PendulumStart> ParsePendulumStart(std::string_view text) {
  for (PendulumStart value :
       {PendulumStart::kHanging, PendulumStart::kUpright, PendulumStart::kUniform}) {
    if (text == ToString(value)) return value;
  }
  return std::nullopt;
}

std::optional<AngleWrap> ParseAngleWrap(std::string_view text) {
  for (AngleWrap value : {AngleWrap::kAsymmetric, AngleWrap::kSymmetric}) {
    if (text == ToString(value)) return value;
  }
  return std::nullopt;
}

std::optional<IntegrationMethod> ParseIntegrationMethod(std::string_view text) {
  for (IntegrationMethod value : {IntegrationMethod::kBdf, IntegrationMethod::kAdams}) {
    if (text == ToString(value)) return value;
  }
  return std::nullopt;
}

std::vector<std::string> PendulumConfig::Validate() const {
  ConfigProblems found;
  found.Positive("length_m", length_m);
  found.Positive("mass_kg", mass_kg);
  found.NonNegative("friction_nms", friction_nms);
  found.NonNegative("gravity_mps2", gravity_mps2);
  found.NonNegative("max_torque_nm", max_torque_nm);
  found.Positive("dt_s", dt_s);
  found.NonNegative("control_noise_nm", control_noise_nm);
  found.Check(reset_probability >= 0.0 && reset_probability <= 1.0, "reset_probability",
              reset_probability, "must be in [0, 1]");
  found.Check(max_steps >= 1, "max_steps", max_steps, "must be >= 1");
  found.NonNegative("start_angle_std_rad", start_angle_std_rad);
  found.NonNegative("angle_weight", angle_weight);
  found.NonNegative("velocity_weight", velocity_weight);
  found.NonNegative("action_weight", action_weight);
  found.Check(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0, "rtol", rtol, "must be in (0, 1)");
  found.Positive("atol", atol);
  found.Check(max_solver_steps >= 1, "max_solver_steps", static_cast<double>(max_solver_steps),
              "must be >= 1");
  return found.messages();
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
