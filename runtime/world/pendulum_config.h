// Configuration of the simulated pendulum of the visual swing-up task: physical constants,
// control limits and noise, reward weights, start distribution and integrator settings.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace srl::runtime {

/// Start distribution (language key `start`: hanging, upright, uniform).
enum class PendulumStart {
  kHanging,  // theta ~ N(pi, start_angle_std^2), thetadot = 0
  kUpright,  // theta ~ N(0, start_angle_std^2), thetadot = 0
  kUniform,  // theta ~ U[-pi, pi), thetadot = 0
};

/// Range the reward wraps the angle into (language key `wrap`: asymmetric, symmetric).
enum class AngleWrap {
  kAsymmetric,  // [-pi/2, 3pi/2): clockwise and counter-clockwise swing-ups earn differently
  kSymmetric,   // [-pi, pi)
};

/// CVODE's linear multistep family (language key `method`: adams, bdf). Adams, for non-stiff
/// problems like the pendulum, is the default: more accurate at rtol 1e-8 and about half the
/// cost of BDF per control step (bench/world).
enum class IntegrationMethod { kBdf, kAdams };

std::string_view ToString(PendulumStart start);
std::string_view ToString(AngleWrap wrap);
std::string_view ToString(IntegrationMethod method);
std::optional<PendulumStart> ParsePendulumStart(std::string_view text);
std::optional<AngleWrap> ParseAngleWrap(std::string_view text);
std::optional<IntegrationMethod> ParseIntegrationMethod(std::string_view text);

/// SI units throughout; defaults are the paper's set-up. Comments name the language key.
struct PendulumConfig {
  double length_m = 0.5;        // length
  double mass_kg = 10.0;        // mass
  double friction_nms = 0.25;   // friction: viscous, N*m*s per rad
  double gravity_mps2 = 9.81;   // gravity
  double max_torque_nm = 30.0;  // max_torque: commanded torque is clipped to +-max_torque
  double dt_s = 0.05;           // dt: control period, torque held constant over it
  /// control_noise: std of the additive torque noise, sqrt(1 / dt) at dt = 0.05 s.
  double control_noise_nm = 4.47213595499958;
  double reset_probability = 0.02;  // reset_probability: chance a roll-out ends after a step
  int max_steps = 1000;             // max_steps: roll-outs are truncated after this many steps
  PendulumStart start = PendulumStart::kHanging;         // start
  double start_angle_std_rad = 0.1;                      // start_angle_std
  AngleWrap wrap = AngleWrap::kAsymmetric;               // wrap
  double angle_weight = 10.0;                            // angle_weight
  double velocity_weight = 0.1;                          // velocity_weight
  double action_weight = 1e-3;                           // action_weight
  IntegrationMethod method = IntegrationMethod::kAdams;  // method
  double rtol = 1e-8;                                    // rtol
  double atol = 1e-10;                                   // atol
  /// Not a language key: CVODE's limit on internal steps per control step.
  long max_solver_steps = 5000;

  /// One message per problem ("mass_kg = -1: must be > 0"); empty when valid.
  std::vector<std::string> Validate() const;

  /// Calls v(key, field) for every field that the experiment language sets, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    v("length", length_m);
    v("mass", mass_kg);
    v("friction", friction_nms);
    v("gravity", gravity_mps2);
    v("max_torque", max_torque_nm);
    v("dt", dt_s);
    v("control_noise", control_noise_nm);
    v("reset_probability", reset_probability);
    v("max_steps", max_steps);
    v("start", start);
    v("start_angle_std", start_angle_std_rad);
    v("wrap", wrap);
    v("angle_weight", angle_weight);
    v("velocity_weight", velocity_weight);
    v("action_weight", action_weight);
    v("method", method);
    v("rtol", rtol);
    v("atol", atol);
  }
};

/// theta wrapped into the range of `wrap`: [-pi/2, 3pi/2) or [-pi, pi).
double WrapAngle(double theta, AngleWrap wrap);

}  // namespace srl::runtime
