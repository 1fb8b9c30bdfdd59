#include "runtime/run/rollout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "runtime/core/errors.h"
#include "runtime/learn/rff_policy.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/state_sensor.h"
#include "runtime/world/pendulum.h"

namespace srl::runtime {
namespace {

// A one-dimensional counter: cheap, so statistics over many roll-outs stay fast.
class CounterEnvironment : public Environment {
 public:
  explicit CounterEnvironment(double reset_probability) : reset_probability_(reset_probability) {}
  std::string_view kind() const override { return "counter"; }
  int state_size() const override { return 1; }
  int action_size() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"count"}; }
  Eigen::VectorXd action_limit() const override { return Eigen::VectorXd::Ones(1); }
  double dt_s() const override { return 0.1; }
  double reset_probability() const override { return reset_probability_; }
  Eigen::VectorXd SampleInitialState(Rng&) const override { return Eigen::VectorXd::Zero(1); }
  double GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return std::abs(state[0]);
  }
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                  const Eigen::Ref<const Eigen::VectorXd>& action, Rng&) const override {
    StepResult result;
    result.next_state = state + Eigen::VectorXd::Ones(1);
    result.clipped_action = action;
    result.executed_action = action;
    result.reward = -state[0];
    return result;
  }

 private:
  double reset_probability_;
};

class IdentitySensor : public Sensor {
 public:
  std::string_view kind() const override { return "identity"; }
  int observation_size() const override { return 1; }
  Eigen::VectorXd Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                          const Eigen::Ref<const Eigen::VectorXd>&, Rng&) const override {
    return now;
  }
};

void ExpectIdentical(const Rollout& a, const Rollout& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.end_reason, b.end_reason);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.sampled_actions, b.sampled_actions);
  EXPECT_EQ(a.policy_mean, b.policy_mean);
  EXPECT_EQ(a.policy_std, b.policy_std);
  EXPECT_EQ(a.executed_actions, b.executed_actions);
  EXPECT_EQ(a.rewards, b.rewards);
}

CameraConfig NoisyCamera() {
  CameraConfig config;
  config.pixel_noise_fraction = 0.01;
  return config;
}

TEST(RolloutTest, StreamsDependOnSeedAndIndexOnly) {
  RolloutStreams a = RolloutStreams::For(2016, 3);
  RolloutStreams b = RolloutStreams::For(2016, 3);
  RolloutStreams other_index = RolloutStreams::For(2016, 4);
  RolloutStreams other_seed = RolloutStreams::For(2017, 3);
  const uint64_t first = a.control_noise();
  EXPECT_EQ(first, b.control_noise());
  EXPECT_NE(first, other_index.control_noise());
  EXPECT_NE(first, other_seed.control_noise());
  // The five purposes are distinct streams.
  const uint64_t draws[] = {a.initial_state(), a.reset_coin(), a.sensor_noise(), a.policy_noise(),
                            b.control_noise()};
  for (size_t i = 0; i < 5; ++i) {
    for (size_t j = i + 1; j < 5; ++j) EXPECT_NE(draws[i], draws[j]);
  }
}

TEST(RolloutTest, TransitionsAreRecordedAsObserved) {
  const Pendulum pendulum{PendulumConfig{}};
  const Camera camera{CameraConfig{}};
  const UniformRandomPolicy policy(Eigen::VectorXd::Constant(1, 40.0));  // beyond the limit
  RolloutOptions options;
  options.seed = 5;
  options.count = 3;
  const std::vector<Rollout> rollouts =
      CollectRollouts(pendulum, camera, IdentityFeaturizer(), policy, options);
  ASSERT_EQ(rollouts.size(), 3u);
  for (size_t k = 0; k < rollouts.size(); ++k) {
    const Rollout& r = rollouts[k];
    const int steps = r.steps();
    EXPECT_EQ(r.index, k);
    EXPECT_EQ(r.end_reason, EndReason::kReset);
    ASSERT_EQ(r.states.rows(), steps + 1);
    ASSERT_EQ(r.observations.rows(), steps + 1);
    ASSERT_EQ(r.observations.cols(), 800);
    ASSERT_EQ(r.actions.rows(), steps);
    EXPECT_LE(r.actions.cwiseAbs().maxCoeff(), 30.0);
    // The first observation has a zero difference image.
    EXPECT_EQ(r.observations.row(0).tail(400).cwiseAbs().maxCoeff(), 0.0);
    for (int t = 0; t < steps; ++t) {
      EXPECT_DOUBLE_EQ(r.rewards[t], pendulum.Reward(r.states.row(t).transpose(), r.actions(t, 0)));
      EXPECT_EQ(pendulum.Integrate(r.states.row(t).transpose(), r.executed_actions(t, 0), 0.05),
                r.states.row(t + 1).transpose());
      Rng unused(0);
      const Eigen::VectorXd expected =
          camera.Observe(r.states.row(t + 1).transpose(), r.states.row(t).transpose(), unused);
      EXPECT_EQ(r.observations.row(t + 1).transpose(), expected);
    }
  }
}

TEST(RolloutTest, SampledActionsAndThePolicysDistributionAreRecorded) {
  PendulumConfig world;
  world.max_steps = 50;
  const Pendulum pendulum(world);
  const StateSensor sensor;
  // sigma0 = 2 u_max: about 62 % of the draws lie beyond the limit.
  const learn::GaussianInitialPolicy policy(pendulum.action_limit(), 2.0);
  RolloutOptions options;
  options.seed = 11;
  options.count = 20;
  options.max_steps = world.max_steps;
  options.record_distribution = true;
  const std::vector<Rollout> rollouts =
      CollectRollouts(pendulum, sensor, IdentityFeaturizer(), policy, options);
  long beyond = 0, steps = 0;
  for (const Rollout& r : rollouts) {
    ASSERT_EQ(r.sampled_actions.rows(), r.steps());
    ASSERT_EQ(r.policy_mean.rows(), r.steps());
    ASSERT_EQ(r.policy_std.rows(), r.steps());
    for (int t = 0; t < r.steps(); ++t) {
      EXPECT_EQ(r.actions(t, 0), std::clamp(r.sampled_actions(t, 0), -30.0, 30.0));
      EXPECT_EQ(r.policy_mean(t, 0), 0.0);
      EXPECT_EQ(r.policy_std(t, 0), 60.0);
      beyond += std::abs(r.sampled_actions(t, 0)) > 30.0;
    }
    steps += r.steps();
  }
  EXPECT_GT(beyond, steps / 2);
  // Without the option nothing of the distribution is kept, and the draws are the same.
  options.record_distribution = false;
  const std::vector<Rollout> plain =
      CollectRollouts(pendulum, sensor, IdentityFeaturizer(), policy, options);
  for (size_t k = 0; k < plain.size(); ++k) {
    EXPECT_EQ(plain[k].policy_mean.size(), 0);
    EXPECT_EQ(plain[k].sampled_actions, rollouts[k].sampled_actions);
  }
}

TEST(RolloutTest, LockstepEqualsOneByOneAndRepeats) {
  PendulumConfig world;
  world.max_steps = 200;
  const Pendulum pendulum(world);
  const Camera camera(NoisyCamera());
  const UniformRandomPolicy policy(pendulum.action_limit());
  RolloutOptions options;
  options.seed = 2016;
  options.first_index = 1000;
  options.count = 100;
  options.max_steps = world.max_steps;
  const std::vector<Rollout> lockstep =
      CollectRollouts(pendulum, camera, IdentityFeaturizer(), policy, options);
  ASSERT_EQ(lockstep.size(), 100u);
  for (int k = 0; k < 100; k += 7) {
    RolloutOptions one = options;
    one.first_index = options.first_index + k;
    one.count = 1;
    const std::vector<Rollout> alone =
        CollectRollouts(pendulum, camera, IdentityFeaturizer(), policy, one);
    ExpectIdentical(lockstep[k], alone.front());
  }
  const std::vector<Rollout> again =
      CollectRollouts(pendulum, camera, IdentityFeaturizer(), policy, options);
  for (size_t k = 0; k < lockstep.size(); ++k) ExpectIdentical(lockstep[k], again[k]);
  // Different roll-outs see different noise and start states.
  EXPECT_NE(lockstep[0].states(0, 0), lockstep[1].states(0, 0));
  EXPECT_NE(lockstep[0].executed_actions(0, 0), lockstep[1].executed_actions(0, 0));
}

TEST(RolloutTest, ResetProbabilityGivesMeanLengthFifty) {
  // Geometric length with p = 0.02: mean 50, std sqrt(1 - p) / p = 49.5, so the mean of
  // 10000 lengths has standard error 0.495; allow 4 of them.
  const CounterEnvironment env(0.02);
  RolloutOptions options;
  options.seed = 77;
  options.count = 10000;
  const std::vector<Rollout> rollouts =
      CollectRollouts(env, IdentitySensor(), IdentityFeaturizer(), ZeroPolicy(), options);
  double sum = 0.0, sum_sq = 0.0;
  for (const Rollout& r : rollouts) {
    EXPECT_EQ(r.end_reason, EndReason::kReset);  // 0.98^1000 ~ 2e-9: no truncation expected
    sum += r.steps();
    sum_sq += static_cast<double>(r.steps()) * r.steps();
  }
  const double mean = sum / 10000.0;
  EXPECT_NEAR(mean, 50.0, 4.0 * 0.495);
  EXPECT_NEAR(std::sqrt(sum_sq / 10000.0 - mean * mean), 49.5, 2.0);
}

TEST(RolloutTest, StepLimitTruncatesAndTheCoinEndsEarlier) {
  RolloutOptions options;
  options.count = 5;
  options.max_steps = 7;
  for (const Rollout& r : CollectRollouts(CounterEnvironment(0.0), IdentitySensor(),
                                          IdentityFeaturizer(), ZeroPolicy(), options)) {
    EXPECT_EQ(r.steps(), 7);
    EXPECT_EQ(r.end_reason, EndReason::kStepLimit);
    EXPECT_EQ(r.states(7, 0), 7.0);  // the final next state is recorded
  }
  for (const Rollout& r : CollectRollouts(CounterEnvironment(1.0), IdentitySensor(),
                                          IdentityFeaturizer(), ZeroPolicy(), options)) {
    EXPECT_EQ(r.steps(), 1);
    EXPECT_EQ(r.end_reason, EndReason::kReset);
    EXPECT_EQ(r.observations.rows(), 2);
  }
}

TEST(RolloutTest, RewardSummariesPoolOrAverage) {
  std::vector<Rollout> rollouts(2);
  rollouts[0].rewards = Eigen::Vector2d(-1.0, -3.0);
  rollouts[1].rewards = Eigen::VectorXd::Constant(1, -8.0);
  EXPECT_EQ(TotalSteps(rollouts), 3);
  EXPECT_DOUBLE_EQ(RewardPerStep(rollouts), -12.0 / 3.0);
  EXPECT_DOUBLE_EQ(MeanRolloutAverageReward(rollouts), (-2.0 - 8.0) / 2.0);
  EXPECT_THROW(RewardPerStep({}), std::invalid_argument);
}

TEST(RolloutTest, HangingPendulumUnderZeroTorqueScoresAboutMinusTenPiSquared) {
  const Pendulum pendulum{PendulumConfig{}};
  RolloutOptions options;
  options.seed = 1;
  options.count = 20;
  const std::vector<Rollout> rollouts =
      CollectRollouts(pendulum, StateSensor(), IdentityFeaturizer(), ZeroPolicy(), options);
  // Noise shakes it a little: each step costs at least 10 (pi - |offset|)^2.
  const double per_step = RewardPerStep(rollouts);
  EXPECT_LT(per_step, -90.0);
  EXPECT_GT(per_step, -10.0 * std::numbers::pi * std::numbers::pi - 5.0);
}

TEST(RolloutTest, SinePolicyReadsTheTimeFeature) {
  RolloutOptions options;
  options.count = 2;
  options.max_steps = 6;
  options.append_time_feature = true;
  const SinePolicy policy(0.5, 1.25);  // a quarter period every 0.2 s = two steps
  for (const Rollout& r : CollectRollouts(CounterEnvironment(0.0), IdentitySensor(),
                                          IdentityFeaturizer(), policy, options)) {
    for (int t = 0; t < r.steps(); ++t) {
      EXPECT_NEAR(r.actions(t, 0), 0.5 * std::sin(2.0 * std::numbers::pi * 1.25 * 0.1 * t), 1e-12);
    }
  }
}

TEST(RolloutTest, SimplePoliciesActPerRow) {
  std::vector<Rng> rngs{Rng(1), Rng(2), Rng(3)};
  const Eigen::MatrixXd features = Eigen::MatrixXd::Zero(3, 4);
  const UniformRandomPolicy uniform(Eigen::Vector2d(1.0, 30.0));
  const Eigen::MatrixXd a = uniform.Act(features, rngs, true);
  ASSERT_EQ(a.rows(), 3);
  ASSERT_EQ(a.cols(), 2);
  EXPECT_LE(a.col(0).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LE(a.col(1).cwiseAbs().maxCoeff(), 30.0);
  Rng replay(2);
  EXPECT_EQ(a(1, 0), UniformReal(replay, -1.0, 1.0));
  EXPECT_EQ(uniform.Act(features, rngs, false), Eigen::MatrixXd::Zero(3, 2));
  EXPECT_EQ(ConstantPolicy(Eigen::VectorXd::Constant(1, 4.0)).Act(features, rngs, true),
            Eigen::MatrixXd::Constant(3, 1, 4.0));
  EXPECT_EQ(ZeroPolicy(1).Act(features, rngs, true), Eigen::MatrixXd::Zero(3, 1));
}

TEST(RolloutTest, MismatchesAndNumericalFaultsAreReported) {
  const Pendulum pendulum{PendulumConfig{}};
  RolloutOptions options;
  EXPECT_THROW(
      CollectRollouts(pendulum, StateSensor(), IdentityFeaturizer(), ZeroPolicy(2), options),
      std::invalid_argument);
  const Featurizer drops_a_row = [](const Eigen::MatrixXd& obs) {
    return Eigen::MatrixXd(obs.topRows(obs.rows() - 1));
  };
  EXPECT_THROW(CollectRollouts(pendulum, StateSensor(), drops_a_row, ZeroPolicy(), options),
               std::invalid_argument);
  const ConstantPolicy nan_policy(Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_THROW(CollectRollouts(pendulum, StateSensor(), IdentityFeaturizer(), nan_policy, options),
               NumericalError);
}

}  // namespace
}  // namespace srl::runtime
