#include "runtime/world/tactile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "runtime/core/errors.h"
#include "runtime/world/tactile_scene.h"

namespace srl::runtime {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::VectorXd Advance(const TactilePlatform& env, Eigen::VectorXd state,
                        const Eigen::Vector2d& action, int steps) {
  Rng rng(7);
  for (int i = 0; i < steps; ++i) state = env.Step(state, action, rng).next_state;
  return state;
}

double Alpha(const Eigen::VectorXd& s) { return s[tactile::kAlpha]; }
double Beta(const Eigen::VectorXd& s) { return s[tactile::kBeta]; }

TEST(TactileConfigTest, DefaultsAreValidAndMatchThePaper) {
  const TactileConfig config;
  EXPECT_TRUE(config.Validate().empty());
  EXPECT_DOUBLE_EQ(config.reset_probability, 0.05);
  EXPECT_DOUBLE_EQ(config.control_window_s, 0.033);
  EXPECT_NEAR(config.initial_tilt_rad, 5.0 * kDeg, 1e-15);
  EXPECT_EQ(config.substeps_per_window(), 92);  // round(0.033 s * 2800 Hz)
}

TEST(TactileConfigTest, ValidateNamesFieldAndConstraint) {
  TactileConfig config;
  config.preload_n = -1.0;
  config.reset_probability = 1.5;
  const std::vector<std::string> problems = config.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "reset_probability = 1.5: must be in [0, 1]");
  EXPECT_EQ(problems[1], "preload = -1: must be >= 0 N");  // the language key and unit
  EXPECT_THROW(TactilePlatform{config}, std::invalid_argument);
}

TEST(TactilePlatformTest, StateNamesNameEveryComponentOnce) {
  const TactilePlatform env{TactileConfig{}};
  const std::vector<std::string> names = env.state_names();
  ASSERT_EQ(static_cast<int>(names.size()), env.state_size());
  EXPECT_EQ(env.state_size(), 13 + 12 * 6);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(names[0], "alpha");
  EXPECT_EQ(names[1], "beta");
  EXPECT_EQ(names[13], "contact0_force_x");
  EXPECT_EQ(names.back(), "contact11_point_z");
  EXPECT_EQ(env.action_size(), 2);
  EXPECT_DOUBLE_EQ(env.reset_probability(), 0.05);
  EXPECT_DOUBLE_EQ(env.action_limit()[1], 0.001);
}

TEST(TactilePlatformTest, RewardAtKnownAngles) {
  const double five_deg = 60.0 * (std::exp(-25.0 / 60.0) - 1.0);  // -20.4456
  EXPECT_DOUBLE_EQ(TactileReward(0.0, 0.0), 0.0);
  EXPECT_NEAR(TactileReward(5.0 * kDeg, 0.0), five_deg, 1e-12);
  EXPECT_NEAR(TactileReward(3.0 * kDeg, -4.0 * kDeg), five_deg, 1e-12);
  EXPECT_NEAR(TactileReward(0.0, 1.0 * kDeg), 60.0 * (std::exp(-1.0 / 60.0) - 1.0), 1e-12);
  EXPECT_NEAR(five_deg, -20.4456, 1e-4);
}

TEST(TactilePlatformTest, GoalDistanceIsTheTiltInTheRewardsMeasure) {
  const TactilePlatform env{TactileConfig{}};
  const double degree = std::numbers::pi / 180.0;
  EXPECT_NEAR(env.GoalDistance(env.RestingState(3 * degree, -4 * degree)), 5 * degree, 1e-15);
  EXPECT_EQ(env.GoalDistance(env.RestingState(0.0, 0.0)), 0.0);
  EXPECT_THROW(env.GoalDistance(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(TactilePlatformTest, RestingFingerPressesWithThePreload) {
  const TactilePlatform env{TactileConfig{}};
  const Eigen::VectorXd state = env.RestingState(0.0, 0.0);
  const double radius = 0.0075;
  for (int k = 0; k < 12; ++k) {
    const tactile::ContactSample s = tactile::ReadSample(state, k);
    EXPECT_NEAR(s.force_n.z(), 1.0, 0.01) << k;
    EXPECT_NEAR(s.force_n.head<2>().norm(), 0.0, 1e-6) << k;
    EXPECT_NEAR(s.point_m.z(), -radius, 1e-4) << k;
    EXPECT_NEAR(s.point_m.head<2>().norm(), 0.0, 1e-6) << k;
  }
}

TEST(TactilePlatformTest, InitialTiltIsFiveDegreesInAUniformDirection) {
  const TactilePlatform env{TactileConfig{}};
  constexpr int kDraws = 240;
  constexpr int kBins = 6;
  std::vector<int> bins(kBins, 0);
  double sum_cos = 0.0, sum_sin = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    Rng rng(DeriveSeed(11, static_cast<uint64_t>(i)));
    const Eigen::VectorXd s = env.SampleInitialState(rng);
    ASSERT_NEAR(std::hypot(Alpha(s), Beta(s)), 5.0 * kDeg, 1e-12);
    ASSERT_EQ(s[tactile::kAlphaRate], 0.0);
    ASSERT_EQ(s[tactile::kTime], 0.0);
    const double phi = std::atan2(Beta(s), Alpha(s));
    sum_cos += std::cos(phi);
    sum_sin += std::sin(phi);
    bins[std::min(kBins - 1, static_cast<int>((phi + std::numbers::pi) / (2 * std::numbers::pi) *
                                              kBins))] += 1;
  }
  // Means of cos and sin: std 1/sqrt(2 N) = 0.046 each; 4 sigma.
  EXPECT_LT(std::abs(sum_cos / kDraws), 0.18);
  EXPECT_LT(std::abs(sum_sin / kDraws), 0.18);
  // Chi-square with 5 degrees of freedom: 20.5 is its 0.999 quantile.
  double chi2 = 0.0;
  for (int count : bins) chi2 += std::pow(count - kDraws / kBins, 2) / (kDraws / kBins);
  EXPECT_LT(chi2, 20.5);
}

TEST(TactilePlatformTest, FingerHoldsThePoleWhereItWasLeft) {
  const TactilePlatform env{TactileConfig{}};
  const Eigen::VectorXd start = env.RestingState(0.0, 5.0 * kDeg);
  const Eigen::VectorXd later = Advance(env, start, Eigen::Vector2d::Zero(), 15);
  EXPECT_NEAR(Beta(later), 5.0 * kDeg, 0.1 * kDeg);
  EXPECT_NEAR(Alpha(later), 0.0, 0.01 * kDeg);
}

TEST(TactilePlatformTest, WithoutContactThePoleReturnsToTheCentreAndStays) {
  TactileConfig config;
  config.workspace_radius_m = 0.1;
  const TactilePlatform env(config);
  Eigen::VectorXd state = env.RestingState(2.0 * kDeg, -3.0 * kDeg);
  // Move the finger and its target 6 cm away from the pole, at rest.
  state.segment<3>(tactile::kFingerPosition) << 0.06, 0.0, tactile::DriveTargetHeight(config);
  state.segment<3>(tactile::kFingerVelocity).setZero();
  state.segment<2>(tactile::kTarget) << 0.06, 0.0;
  const Eigen::VectorXd settled = Advance(env, state, Eigen::Vector2d::Zero(), 30);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(tactile::ReadSample(settled, k).force_n.norm(), 0.0);
  // Coulomb friction stops the pole within friction / (spring - m g h / 2) of the centre.
  const double band = config.joint_friction_nm /
                      (config.spring_nm_per_rad -
                       config.pole_mass_kg * config.gravity_mps2 * config.pole_height_m / 2);
  EXPECT_LT(std::abs(Alpha(settled)), band);
  EXPECT_LT(std::abs(Beta(settled)), band);
  const Eigen::VectorXd later = Advance(env, settled, Eigen::Vector2d::Zero(), 15);
  EXPECT_NEAR(Alpha(later), Alpha(settled), 0.01 * kDeg);
  EXPECT_NEAR(Beta(later), Beta(settled), 0.01 * kDeg);
  EXPECT_GT(env.Reward(later), -0.1);
}

TEST(TactilePlatformTest, PushInPlusXTiltsThePoleTopTowardPlusX) {
  const TactileConfig config;
  const TactilePlatform env(config);
  const Eigen::VectorXd start = env.RestingState(0.0, 0.0);
  const Eigen::VectorXd pushed = Advance(env, start, Eigen::Vector2d(0.001, 0.0), 8);
  // Quasi-static: the 8 mm target move splits between the servo and the pole's stiffness at
  // its top, (spring - (preload + m g / 2) h) / h^2; the pole top moves by the rest.
  const double h = config.pole_height_m;
  const double pole_stiffness =
      (config.spring_nm_per_rad -
       (config.preload_n + config.pole_mass_kg * config.gravity_mps2 / 2) * h) /
      (h * h);
  const double top_move = 0.008 * config.drive_stiffness_lateral_npm /
                          (config.drive_stiffness_lateral_npm + pole_stiffness);
  const double expected_beta = std::asin(top_move / h);
  EXPECT_GT(Beta(pushed), 0.0);
  EXPECT_NEAR(Beta(pushed), expected_beta, 0.25 * expected_beta);
  EXPECT_NEAR(Alpha(pushed), 0.0, 0.01 * kDeg);
  EXPECT_GT(pushed[tactile::kFingerPosition], 0.006);
  // Left-right: +y moves the top to +y, which is negative roll.
  const Eigen::VectorXd left = Advance(env, start, Eigen::Vector2d(0.0, 0.001), 8);
  EXPECT_LT(Alpha(left), 0.0);
  EXPECT_NEAR(Beta(left), 0.0, 0.01 * kDeg);
}

TEST(TactilePlatformTest, SymmetricPushesGiveSymmetricAngles) {
  const TactilePlatform env{TactileConfig{}};
  const Eigen::VectorXd start = env.RestingState(0.0, 0.0);
  const Eigen::VectorXd plus_x = Advance(env, start, Eigen::Vector2d(0.001, 0.0), 6);
  const Eigen::VectorXd minus_x = Advance(env, start, Eigen::Vector2d(-0.001, 0.0), 6);
  const Eigen::VectorXd plus_y = Advance(env, start, Eigen::Vector2d(0.0, 0.001), 6);
  const Eigen::VectorXd minus_y = Advance(env, start, Eigen::Vector2d(0.0, -0.001), 6);
  const double tolerance = 0.005 * Beta(plus_x);
  EXPECT_NEAR(Beta(minus_x), -Beta(plus_x), tolerance);
  EXPECT_NEAR(Alpha(plus_y), -Beta(plus_x), tolerance);
  EXPECT_NEAR(Alpha(minus_y), Beta(plus_x), tolerance);
  EXPECT_NEAR(env.Reward(plus_x), env.Reward(minus_y), 0.01 * std::abs(env.Reward(plus_x)));
}

TEST(TactilePlatformTest, SameStateAndActionGiveBitIdenticalResults) {
  const TactilePlatform first{TactileConfig{}};
  const TactilePlatform second{TactileConfig{}};
  Rng rng_a = MakeStream(3, "initial");
  Rng rng_b = MakeStream(3, "initial");
  Eigen::VectorXd a = first.SampleInitialState(rng_a);
  Eigen::VectorXd b = second.SampleInitialState(rng_b);
  ASSERT_EQ(a, b);
  Rng actions = MakeStream(3, "actions");
  Rng noise(1);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector2d action(UniformReal(actions, -0.001, 0.001),
                                 UniformReal(actions, -0.001, 0.001));
    // Interleaved: a step of one object between two of the other's changes nothing.
    const StepResult once = first.Step(a, action, noise);
    const StepResult other = second.Step(b, -action, noise);
    const StepResult again = first.Step(a, action, noise);
    ASSERT_EQ(once.next_state, again.next_state);
    ASSERT_EQ(second.Step(b, action, noise).next_state, once.next_state);
    ASSERT_NE(other.next_state, once.next_state);
    a = once.next_state;
    b = once.next_state;
  }
}

TEST(TactilePlatformTest, StepClipsActionsAndDrawsNoNoise) {
  const TactilePlatform env{TactileConfig{}};
  const Eigen::VectorXd start = env.RestingState(0.0, 0.0);
  Rng noise(5);
  const Rng untouched = noise;
  const StepResult result = env.Step(start, Eigen::Vector2d(0.01, -0.0004), noise);
  EXPECT_EQ(noise, untouched);
  EXPECT_EQ(result.clipped_action, Eigen::Vector2d(0.001, -0.0004));
  EXPECT_EQ(result.executed_action, result.clipped_action);
  EXPECT_NEAR(result.next_state[tactile::kTarget] - start[tactile::kTarget], 0.001, 1e-15);
  EXPECT_NEAR(result.next_state[tactile::kTime], 0.033, 1e-15);
  EXPECT_DOUBLE_EQ(result.reward, env.Reward(start));
}

TEST(TactilePlatformTest, DesiredPositionStaysInTheWorkspaceAndTheFingerOnThePlate) {
  const TactileConfig config;
  const TactilePlatform env(config);
  const Eigen::VectorXd pushed =
      Advance(env, env.RestingState(0.0, 0.0), Eigen::Vector2d(0.001, 0.001), 30);
  EXPECT_NEAR(pushed.segment<2>(tactile::kTarget).norm(), config.workspace_radius_m, 1e-15);
  // The finger slipped on the plate but still presses on it.
  for (int k = 0; k < 12; ++k) EXPECT_GT(tactile::ReadSample(pushed, k).force_n.z(), 0.5);
  EXPECT_LT(std::hypot(Alpha(pushed), Beta(pushed)), 12.0 * kDeg);
}

TEST(TactilePlatformTest, BadInputsThrow) {
  const TactilePlatform env{TactileConfig{}};
  const Eigen::VectorXd start = env.RestingState(0.0, 0.0);
  Rng noise(1);
  EXPECT_THROW(env.Step(start.head(10), Eigen::Vector2d::Zero(), noise), std::invalid_argument);
  EXPECT_THROW(env.Step(start, Eigen::Vector3d::Zero(), noise), std::invalid_argument);
  EXPECT_THROW(env.Step(start, Eigen::Vector2d(std::nan(""), 0.0), noise), NumericalError);
}

}  // namespace
}  // namespace srl::runtime
