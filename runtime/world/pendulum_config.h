// Configuration of the simulated pendulum of the visual swing-up task: physical constants,
// control limits and noise, reward weights, start distribution and integrator settings.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/key_decl.h"
#include "runtime/core/enum_names.h"

namespace srl::runtime {

/// Start distribution (language key `start`).
enum class PendulumStart {
  kHanging,  // theta ~ N(pi, start_angle_std^2), thetadot = 0
  kUpright,  // theta ~ N(0, start_angle_std^2), thetadot = 0
  kUniform,  // theta ~ U[-pi, pi), thetadot = 0
};
constexpr std::array<Spelling<PendulumStart>, 3> Spellings(PendulumStart) {
  return {{{PendulumStart::kHanging, "hanging"},
           {PendulumStart::kUpright, "upright"},
           {PendulumStart::kUniform, "uniform"}}};
}

/// Range the reward wraps the angle into (language key `wrap`).
enum class AngleWrap {
  kAsymmetric,  // [-pi/2, 3pi/2): clockwise and counter-clockwise swing-ups earn differently
  kSymmetric,   // [-pi, pi)
};
constexpr std::array<Spelling<AngleWrap>, 2> Spellings(AngleWrap) {
  return {{{AngleWrap::kAsymmetric, "asymmetric"}, {AngleWrap::kSymmetric, "symmetric"}}};
}

/// CVODE's linear multistep family (language key `method`: adams, bdf). Adams, for non-stiff
/// problems like the pendulum, is the default: more accurate at rtol 1e-8 and about half the
/// cost of BDF per control step (bench/world).
enum class IntegrationMethod { kBdf, kAdams };
constexpr std::array<Spelling<IntegrationMethod>, 2> Spellings(IntegrationMethod) {
  return {{{IntegrationMethod::kAdams, "adams"}, {IntegrationMethod::kBdf, "bdf"}}};
}

std::string_view ToString(PendulumStart start);
std::string_view ToString(AngleWrap wrap);
std::string_view ToString(IntegrationMethod method);
std::optional<PendulumStart> ParsePendulumStart(std::string_view text);
std::optional<AngleWrap> ParseAngleWrap(std::string_view text);
std::optional<IntegrationMethod> ParseIntegrationMethod(std::string_view text);

/// SI units throughout; defaults are the paper's set-up. Visit declares the language keys.
struct PendulumConfig {
  double length_m = 0.5;
  double mass_kg = 10.0;
  double friction_nms = 0.25;  // viscous, N*m*s per rad
  double gravity_mps2 = 9.81;
  double max_torque_nm = 30.0;
  double dt_s = 0.05;
  /// sqrt(1 / dt) at dt = 0.05 s, to the six digits every experiment has been run with.
  double control_noise_nm = 4.47214;
  /// Clip the noisy torque to max_torque as well, so that the executed torque never exceeds
  /// it (the order of the papers' group's toolbox, PendulumPeriodic.m:55); off: the noise is
  /// added to the clipped torque and not clipped again.
  bool clip_noisy_torque = false;
  double reset_probability = 0.02;
  int max_steps = 1000;
  PendulumStart start = PendulumStart::kHanging;
  double start_angle_std_rad = 0.1;
  AngleWrap wrap = AngleWrap::kAsymmetric;
  double angle_weight = 10.0;
  double velocity_weight = 0.1;
  double action_weight = 1e-3;
  IntegrationMethod method = IntegrationMethod::kAdams;
  double rtol = 1e-8;
  double atol = 1e-10;
  /// Not a language key: CVODE's limit on internal steps per control step.
  long max_solver_steps = 5000;

  /// One message per problem ("length = -1: must be > 0", language key names); empty when
  /// valid.
  std::vector<std::string> Validate() const;

  /// The language keys of `world pendulum`: v(declaration, member) for each, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::Dimension;
    using lang::KeyDecl;
    v(KeyDecl("length", "rod length l").In(Dimension::Length()).Positive(), length_m);
    v(KeyDecl("mass", "mass m").In(Dimension::Mass()).Positive(), mass_kg);
    v(KeyDecl("friction", "viscous friction coefficient k at the pivot")
          .In(Dimension::TorqueTime())
          .NonNegative(),
      friction_nms);
    v(KeyDecl("gravity", "gravitational acceleration g")
          .In(Dimension::Acceleration())
          .NonNegative(),
      gravity_mps2);
    v(KeyDecl("max_torque", "actions are clipped to [-max_torque, max_torque]")
          .In(Dimension::Torque())
          .Positive(),
      max_torque_nm);
    v(KeyDecl("dt", "control step; the torque is held constant over it")
          .In(Dimension::Time())
          .Shown("50 ms")
          .Positive(),
      dt_s);
    v(KeyDecl("control_noise", "std of the Gaussian noise added to the clipped torque (sqrt(1/dt))")
          .In(Dimension::Torque())
          .NonNegative(),
      control_noise_nm);
    v(KeyDecl("clip_noisy_torque",
              "clip the noisy torque to max_torque too, so the executed torque never exceeds it "
              "(the toolbox's order); false: the noise is added after the clip")
          .HashedWhenSet(),
      clip_noisy_torque);
    v(KeyDecl("reset_probability", "probability of ending the roll-out after each step")
          .Fraction()
          .Unit(),
      reset_probability);
    v(KeyDecl("max_steps", "step limit of a roll-out (truncates)").In(Dimension::Steps()).Min(1),
      max_steps);
    v(KeyDecl("start", "initial state: hanging (theta ~ N(pi, std^2)), upright or uniform angle"),
      start);
    v(KeyDecl("start_angle_std", "std of the initial angle around the start position")
          .In(Dimension::Angle())
          .NonNegative(),
      start_angle_std_rad);
    v(KeyDecl("wrap", "reward angle wrap: asymmetric [-pi/2, 3pi/2) or symmetric [-pi, pi)"), wrap);
    v(KeyDecl("angle_weight", "reward weight of theta^2").NonNegative(), angle_weight);
    v(KeyDecl("velocity_weight", "reward weight of thetadot^2").NonNegative(), velocity_weight);
    v(KeyDecl("action_weight", "reward weight of a^2").NonNegative(), action_weight);
    v(KeyDecl("method", "CVODE linear multistep method"), method);
    v(KeyDecl("rtol", "CVODE relative tolerance").Positive().Max(1.0, false), rtol);
    v(KeyDecl("atol", "CVODE absolute tolerance").Positive(), atol);
  }
};

/// theta wrapped into the range of `wrap`: [-pi/2, 3pi/2) or [-pi, pi).
double WrapAngle(double theta, AngleWrap wrap);

}  // namespace srl::runtime
