#include "runtime/world/pendulum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "runtime/core/errors.h"

namespace srl::runtime {
namespace {

constexpr double kPi = std::numbers::pi;

PendulumConfig Frictionless() {
  PendulumConfig config;
  config.friction_nms = 0.0;
  config.control_noise_nm = 0.0;
  return config;
}

// The default rtol 1e-8 restarts BDF at order 1 every step; its global error over 20 s is
// about 3e-5 in energy. The accuracy tests ask for 1e-6, so they tighten the tolerances.
PendulumConfig Tight(PendulumConfig config) {
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

// Independent reference: classical RK4 with fixed sub-steps on the printed equation of motion.
Eigen::Vector2d Rk4(const PendulumConfig& c, Eigen::Vector2d s, double torque, double dt,
                    int substeps) {
  const double inertia = c.mass_kg * c.length_m * c.length_m / 3.0;
  auto f = [&](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(x[1], (c.gravity_mps2 * c.length_m * c.mass_kg * std::sin(x[0]) +
                                  torque - c.friction_nms * x[1]) /
                                     inertia);
  };
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) {
    const Eigen::Vector2d k1 = f(s);
    const Eigen::Vector2d k2 = f(s + 0.5 * h * k1);
    const Eigen::Vector2d k3 = f(s + 0.5 * h * k2);
    const Eigen::Vector2d k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

TEST(PendulumTest, DefaultsAreThePapersSetUp) {
  const PendulumConfig config;
  EXPECT_TRUE(config.Validate().empty());
  // sqrt(1 / dt), to the six digits that every experiment has run with.
  EXPECT_NEAR(config.control_noise_nm, std::sqrt(1.0 / 0.05), 1e-5);
  const Pendulum pendulum(config);
  EXPECT_EQ(pendulum.state_size(), 2);
  EXPECT_EQ(pendulum.action_size(), 1);
  EXPECT_EQ(pendulum.action_limit()[0], 30.0);
  EXPECT_EQ(pendulum.dt_s(), 0.05);
  EXPECT_EQ(pendulum.reset_probability(), 0.02);
}

TEST(PendulumTest, GoalDistanceIsTheAngleFromUprightWrapped) {
  const Pendulum pendulum{PendulumConfig{}};
  const double pi = std::numbers::pi;
  EXPECT_NEAR(pendulum.GoalDistance(Eigen::Vector2d(pi, 3.0)), pi, 1e-15);
  EXPECT_NEAR(pendulum.GoalDistance(Eigen::Vector2d(-0.25, 0.0)), 0.25, 1e-15);
  EXPECT_NEAR(pendulum.GoalDistance(Eigen::Vector2d(4 * pi + 0.25, 0.0)), 0.25, 1e-14);
  EXPECT_NEAR(pendulum.GoalDistance(Eigen::Vector2d(-2 * pi - 0.5, 0.0)), 0.5, 1e-14);
  EXPECT_THROW(pendulum.GoalDistance(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(PendulumTest, InvalidConfigurationIsRejected) {
  PendulumConfig config;
  config.mass_kg = -1.0;
  config.dt_s = 0.0;
  config.reset_probability = 1.5;
  EXPECT_EQ(config.Validate().size(), 3u);
  EXPECT_THROW(Pendulum{config}, std::invalid_argument);
}

TEST(PendulumTest, EnergyIsConservedWithoutFrictionAndTorque) {
  const Pendulum pendulum(Tight(Frictionless()));
  Eigen::VectorXd state = Eigen::Vector2d(2.0, 1.5);
  const double start_energy = pendulum.Energy(state);
  Rng noise(1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  double worst = 0.0;
  for (int step = 0; step < 400; ++step) {  // 20 s
    state = pendulum.Step(state, zero, noise).next_state;
    worst = std::max(worst, std::abs(pendulum.Energy(state) - start_energy));
  }
  EXPECT_LT(worst / std::abs(start_energy), 1e-6);
}

// Time in [lo, hi] where the angle from hanging changes sign, by bisection.
double ZeroCrossing(const Pendulum& pendulum, const Eigen::Vector2d& start, double lo, double hi) {
  auto offset = [&](double t) { return pendulum.Integrate(start, 0.0, t)[0] - kPi; };
  const double sign_lo = offset(lo);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (offset(mid) * sign_lo > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(PendulumTest, SmallOscillationsHaveTheAnalyticPeriod) {
  // Linearised about hanging: phi'' = -(g l m / I) phi - (k / I) phi', I = m l^2 / 3, so the
  // zeros of phi are half a damped period pi / omega_d apart, omega_d^2 = 3 g / l - (k / 2I)^2.
  for (const double friction : {0.0, 0.25}) {
    PendulumConfig config = Frictionless();
    config.friction_nms = friction;
    const Pendulum pendulum(config);
    const double inertia = config.mass_kg * config.length_m * config.length_m / 3.0;
    const double decay = friction / (2.0 * inertia);
    const double omega = std::sqrt(3.0 * config.gravity_mps2 / config.length_m - decay * decay);
    const double half_period = kPi / omega;
    const Eigen::Vector2d start(kPi + 1e-4, 0.0);
    const double first = ZeroCrossing(pendulum, start, 0.3 * half_period, 0.8 * half_period);
    const double second = ZeroCrossing(pendulum, start, 1.3 * half_period, 1.8 * half_period);
    EXPECT_NEAR((second - first) / half_period, 1.0, 1e-6) << "friction " << friction;
  }
}

// Whether the rod ever passes over the top within `steps` steps from rest, hanging, under a
// state-feedback torque.
template <typename Torque>
double LargestExcursionFromHanging(const Pendulum& pendulum, int steps, Torque torque) {
  Eigen::VectorXd state = Eigen::Vector2d(kPi, 0.0);
  Rng noise(3);
  double largest = 0.0;
  for (int step = 0; step < steps; ++step) {
    state = pendulum.Step(state, Eigen::VectorXd::Constant(1, torque(state)), noise).next_state;
    largest = std::max(largest, std::abs(state[0] - kPi));
  }
  return largest;
}

TEST(PendulumTest, MaximumConstantTorqueCannotSwingUp) {
  PendulumConfig config;
  config.control_noise_nm = 0.0;
  const Pendulum pendulum(config);
  // With 30 N*m against a peak gravity torque of 49.05 N*m, and no friction, the rod from rest
  // at pi would turn back at phi with 30 phi = 49.05 (1 - cos phi) (work = potential energy),
  // phi ~ 1.47 rad: far from upright (pi), and the unstable balance point is never passed.
  double peak = 1.0;
  for (int i = 0; i < 50; ++i) {
    const double residual = 30.0 * peak - 49.05 * (1.0 - std::cos(peak));
    peak -= residual / (30.0 - 49.05 * std::sin(peak));
  }
  ASSERT_NEAR(peak, 1.47, 0.01);
  for (const double torque : {30.0, -30.0}) {
    const double largest =
        LargestExcursionFromHanging(pendulum, 400, [torque](const auto&) { return torque; });
    EXPECT_LT(largest, peak);
    EXPECT_GT(largest, 0.9 * peak);  // friction takes a little (1.40 rad)
  }
}

TEST(PendulumTest, BangBangEnergyPumpingSwingsUp) {
  PendulumConfig config;
  config.control_noise_nm = 0.0;
  const Pendulum pendulum(config);
  // Torque along the velocity puts in energy at the full rate |a thetadot|.
  const double largest = LargestExcursionFromHanging(
      pendulum, 400, [](const auto& state) { return state[1] >= 0.0 ? 30.0 : -30.0; });
  EXPECT_GT(largest, kPi);  // went over the top
}

// 100 sequences of 40 random steps (2 s) each, torques beyond the limit included.
double WorstDifferenceFromRk4(PendulumConfig config, IntegrationMethod method) {
  config.method = method;
  {
    const Pendulum pendulum(config);
    Rng controls(2016);
    Rng noise(7);
    double worst = 0.0;
    for (int sequence = 0; sequence < 100; ++sequence) {
      Eigen::VectorXd state = pendulum.SampleInitialState(controls);
      state[1] = UniformReal(controls, -8.0, 8.0);
      Eigen::Vector2d reference = state;
      for (int step = 0; step < 40; ++step) {
        const Eigen::VectorXd action = Eigen::VectorXd::Constant(1, UniformReal(controls, -40, 40));
        const StepResult result = pendulum.Step(state, action, noise);
        reference = Rk4(config, reference, result.executed_action[0], config.dt_s, 50);
        state = result.next_state;
        worst = std::max(worst, (state - reference).cwiseAbs().maxCoeff());
      }
    }
    return worst;
  }
}

TEST(PendulumTest, CvodeAgreesWithIndependentRk4) {
  for (const IntegrationMethod method : {IntegrationMethod::kBdf, IntegrationMethod::kAdams}) {
    EXPECT_LT(WorstDifferenceFromRk4(Tight(PendulumConfig{}), method), 1e-6) << ToString(method);
  }
  // At the default tolerances the difference is about 1e-4 (BDF) and 2e-5 (Adams).
  EXPECT_LT(WorstDifferenceFromRk4(PendulumConfig{}, IntegrationMethod::kBdf), 1e-3);
}

TEST(PendulumTest, AdamsAtDefaultTolerancesAgreesWithRk4) {
  // Adams iterates to a fixed point instead of Newton; at rtol 1e-8 it stays within about
  // 2e-5 of the reference over 2 s of random torques.
  EXPECT_LT(WorstDifferenceFromRk4(PendulumConfig{}, IntegrationMethod::kAdams), 1e-4);
}

TEST(PendulumTest, BothMethodsAreBitIdenticalWhateverTheWorkspaceIntegratedBefore) {
  for (const IntegrationMethod method : {IntegrationMethod::kBdf, IntegrationMethod::kAdams}) {
    PendulumConfig config;
    config.method = method;
    const Pendulum pendulum(config);
    PendulumConfig other_config = config;
    other_config.rtol = 1e-5;  // same thread workspace, other tolerances
    const Pendulum other(other_config);
    auto trajectory = [](const Pendulum& p, uint64_t seed) {
      Rng rng(seed);
      Eigen::VectorXd state = p.SampleInitialState(rng);
      std::vector<double> out;
      for (int step = 0; step < 200; ++step) {
        const double action = UniformReal(rng, -30.0, 30.0);
        state = p.Step(state, Eigen::VectorXd::Constant(1, action), rng).next_state;
        out.insert(out.end(), {state[0], state[1]});
      }
      return out;
    };
    const std::vector<double> first = trajectory(pendulum, 5);
    trajectory(other, 6);
    EXPECT_EQ(trajectory(pendulum, 5), first) << ToString(method);
    std::vector<double> fresh;
    std::thread([&] { fresh = trajectory(pendulum, 5); }).join();
    EXPECT_EQ(fresh, first) << ToString(method);
  }
}

TEST(PendulumTest, StepClipsActionAndRewardsTheStartState) {
  PendulumConfig config;
  const Pendulum pendulum(config);
  Rng noise(5);
  const Eigen::Vector2d state(0.3, -2.0);
  const StepResult result = pendulum.Step(state, Eigen::VectorXd::Constant(1, 50.0), noise);
  EXPECT_EQ(result.clipped_action[0], 30.0);
  EXPECT_DOUBLE_EQ(result.reward, -10.0 * 0.09 - 0.1 * 4.0 - 1e-3 * 900.0);
  // The control noise is one normal from the stream: replay it.
  Rng replay(5);
  EXPECT_DOUBLE_EQ(result.executed_action[0], 30.0 + Normal(replay, 0.0, PendulumConfig{}.control_noise_nm));
  EXPECT_EQ(pendulum.Integrate(state, result.executed_action[0], 0.05), result.next_state);
}

TEST(PendulumTest, AngleWrapBoundaries) {
  const double half = 0.5 * kPi;
  EXPECT_EQ(WrapAngle(-half, AngleWrap::kAsymmetric), -half);
  EXPECT_DOUBLE_EQ(WrapAngle(3.0 * half, AngleWrap::kAsymmetric), -half);
  EXPECT_NEAR(WrapAngle(-half - 1e-9, AngleWrap::kAsymmetric), 3.0 * half - 1e-9, 1e-12);
  EXPECT_NEAR(WrapAngle(kPi + 2.0 * kPi * 5, AngleWrap::kAsymmetric), kPi, 1e-12);
  EXPECT_EQ(WrapAngle(-kPi, AngleWrap::kSymmetric), -kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi, AngleWrap::kSymmetric), -kPi);
  EXPECT_NEAR(WrapAngle(kPi - 1e-9, AngleWrap::kSymmetric), kPi - 1e-9, 1e-12);
  EXPECT_NEAR(WrapAngle(-7.0, AngleWrap::kSymmetric), -7.0 + 2.0 * kPi, 1e-12);
  for (double theta = -20.0; theta < 20.0; theta += 0.37) {
    const double a = WrapAngle(theta, AngleWrap::kAsymmetric);
    const double s = WrapAngle(theta, AngleWrap::kSymmetric);
    EXPECT_TRUE(a >= -half && a < 3.0 * half);
    EXPECT_TRUE(s >= -kPi && s < kPi);
    EXPECT_NEAR(std::remainder(a - theta, 2.0 * kPi), 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(s - theta, 2.0 * kPi), 0.0, 1e-12);
  }
}

TEST(PendulumTest, RewardUsesTheConfiguredWrap) {
  PendulumConfig config;
  const Pendulum asymmetric(config);
  config.wrap = AngleWrap::kSymmetric;
  const Pendulum symmetric(config);
  // Just past pi to the left (theta = 1.4 pi ~ -0.6 pi): far in [-pi/2, 3pi/2), near in [-pi, pi).
  const Eigen::Vector2d left(1.4 * kPi, 0.0);
  EXPECT_NEAR(asymmetric.Reward(left, 0.0), -10.0 * std::pow(1.4 * kPi, 2), 1e-9);
  EXPECT_NEAR(symmetric.Reward(left, 0.0), -10.0 * std::pow(0.6 * kPi, 2), 1e-9);
  // Hanging is pi in both; upright is 0 in both, also after whole turns.
  EXPECT_NEAR(asymmetric.Reward(Eigen::Vector2d(kPi, 0.0), 0.0), -10.0 * kPi * kPi, 1e-9);
  EXPECT_NEAR(symmetric.Reward(Eigen::Vector2d(6.0 * kPi, 0.0), 0.0), 0.0, 1e-9);
  // At -pi/2 - 0.01 the asymmetric wrap jumps to 3pi/2 - 0.01.
  EXPECT_NEAR(asymmetric.Reward(Eigen::Vector2d(-0.5 * kPi - 0.01, 0.0), 0.0),
              -10.0 * std::pow(1.5 * kPi - 0.01, 2), 1e-9);
  EXPECT_NEAR(asymmetric.Reward(Eigen::Vector2d(-0.5 * kPi + 0.01, 3.0), 2.0),
              -10.0 * std::pow(0.5 * kPi - 0.01, 2) - 0.9 - 0.004, 1e-9);
}

TEST(PendulumTest, StateIsNotWrapped) {
  PendulumConfig config;
  config.control_noise_nm = 0.0;
  config.friction_nms = 0.0;
  const Pendulum pendulum(config);
  Rng noise(1);
  // Spinning fast, the angle keeps growing past 2 pi.
  Eigen::VectorXd state = Eigen::Vector2d(0.0, 20.0);
  for (int step = 0; step < 20; ++step) {
    state = pendulum.Step(state, Eigen::VectorXd::Zero(1), noise).next_state;
  }
  EXPECT_GT(state[0], 2.0 * kPi);
}

TEST(PendulumTest, InitialStatesFollowTheStartDistribution) {
  PendulumConfig config;
  Rng rng(11);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 10000;
  const Pendulum hanging(config);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd s = hanging.SampleInitialState(rng);
    EXPECT_EQ(s[1], 0.0);
    sum += s[0];
    sum_sq += s[0] * s[0];
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, kPi, 4.0 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.1, 0.004);
  config.start = PendulumStart::kUniform;
  const Pendulum uniform(config);
  for (int i = 0; i < 100; ++i) {
    const double theta = uniform.SampleInitialState(rng)[0];
    EXPECT_TRUE(theta >= -kPi && theta < kPi);
  }
}

// At the torque limit, half the noise pushes beyond it; clip_noisy_torque keeps the executed
// torque within the limit (replayed draws: the same noise either way).
TEST(PendulumTest, NoisyTorqueIsClippedOnlyWhenAsked) {
  PendulumConfig clipped_config;
  clipped_config.clip_noisy_torque = true;
  const Pendulum plain{PendulumConfig{}}, clipped{clipped_config};
  Rng a(9), b(9), replay(9);
  const Eigen::Vector2d state(kPi, 0.0);
  int beyond = 0;
  for (int i = 0; i < 200; ++i) {
    const double eps = Normal(replay, 0.0, PendulumConfig{}.control_noise_nm);
    const StepResult r = plain.Step(state, Eigen::VectorXd::Constant(1, 45.0), a);
    const StepResult c = clipped.Step(state, Eigen::VectorXd::Constant(1, 45.0), b);
    EXPECT_DOUBLE_EQ(r.executed_action[0], 30.0 + eps);
    EXPECT_DOUBLE_EQ(c.executed_action[0], std::min(30.0 + eps, 30.0));
    EXPECT_EQ(c.clipped_action[0], 30.0);
    EXPECT_EQ(c.reward, r.reward);  // the reward charges the clipped command either way
    if (r.executed_action[0] > 30.0) ++beyond;
  }
  EXPECT_GT(beyond, 70);
  EXPECT_LT(beyond, 130);
}

TEST(PendulumTest, ControlNoiseHasConfiguredStd) {
  const Pendulum pendulum{PendulumConfig{}};
  Rng noise(4);
  const Eigen::Vector2d state(kPi, 0.0);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const StepResult r = pendulum.Step(state, Eigen::VectorXd::Constant(1, 10.0), noise);
    const double eps = r.executed_action[0] - 10.0;
    sum += eps;
    sum_sq += eps * eps;
  }
  const double std = 4.47213595499958;
  EXPECT_NEAR(sum / n, 0.0, 4.0 * std / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n), std, 4.0 * std / std::sqrt(2.0 * n));
}

TEST(PendulumTest, SameSeedGivesBitIdenticalTrajectoriesOnAnyThread) {
  const Pendulum pendulum{PendulumConfig{}};
  auto trajectory = [&pendulum](uint64_t seed) {
    Rng rng(seed);
    Eigen::VectorXd state = pendulum.SampleInitialState(rng);
    std::vector<double> out;
    for (int step = 0; step < 50; ++step) {
      const double action = UniformReal(rng, -30.0, 30.0);
      state = pendulum.Step(state, Eigen::VectorXd::Constant(1, action), rng).next_state;
      out.push_back(state[0]);
      out.push_back(state[1]);
    }
    return out;
  };
  const std::vector<double> first = trajectory(42);
  trajectory(43);  // the thread's CVODE memory now holds other history
  EXPECT_EQ(trajectory(42), first);
  std::vector<double> fresh;
  std::thread([&] { fresh = trajectory(42); }).join();
  EXPECT_EQ(fresh, first);
  EXPECT_NE(trajectory(43), first);
}

TEST(PendulumTest, NonFiniteActionIsANumericalError) {
  const Pendulum pendulum{PendulumConfig{}};
  Rng noise(1);
  const Eigen::Vector2d state(kPi, 0.0);
  try {
    pendulum.Step(state, Eigen::VectorXd::Constant(1, std::nan("")), noise);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    EXPECT_EQ(error.stage(), "world.pendulum");
    EXPECT_NE(std::string(error.what()).find("action nan"), std::string::npos) << error.what();
  }
  EXPECT_THROW(pendulum.Step(Eigen::Vector2d(std::nan(""), 0.0), Eigen::VectorXd::Zero(1), noise),
               NumericalError);
  EXPECT_THROW(pendulum.Step(state, Eigen::VectorXd::Zero(2), noise), std::invalid_argument);
}

TEST(PendulumTest, SolverFailureIsANumericalErrorNamingTheStep) {
  PendulumConfig config;
  config.max_solver_steps = 2;
  const Pendulum pendulum(config);
  Rng noise(1);
  try {
    pendulum.Step(Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Constant(1, 5.0), noise);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.stage(), "world.pendulum");
    EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos) << what;
    EXPECT_NE(what.find("(theta, thetadot) = (1 rad, 2 rad/s)"), std::string::npos) << what;
  }
  // The thread's solver memory recovers for the next step.
  const Pendulum healthy{PendulumConfig{}};
  EXPECT_TRUE(healthy.Step(Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Zero(1), noise)
                  .next_state.allFinite());
}

}  // namespace
}  // namespace srl::runtime
