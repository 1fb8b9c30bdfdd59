// Cost of the simulated tactile task: one control window of Bullet sub-steps (at the paper's
// 2.8 kHz and at 1 kHz), the fingertip sensor model alone, and whole environment steps with
// observation in roll-outs collected alone or 45 in lockstep (the paper's initial batch).
// Items are environment steps (observations for the sensor benchmark). Run with
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include "runtime/run/rollout.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/tactile.h"

namespace srl::runtime {
namespace {

TactileConfig AtRate(double substep_rate_hz) {
  TactileConfig config;
  config.substep_rate_hz = substep_rate_hz;
  return config;
}

// One Step: build the Bullet world, 92 (or 33) sub-steps, sample the contact. Arg: rate in Hz.
void BM_TactileStep(benchmark::State& state) {
  const TactilePlatform env(AtRate(static_cast<double>(state.range(0))));
  Rng rng(1);
  const Eigen::VectorXd start = env.SampleInitialState(rng);
  Eigen::VectorXd s = start;
  Eigen::Vector2d action;
  int steps = 0;
  for (auto _ : state) {
    action << UniformReal(rng, -0.001, 0.001), UniformReal(rng, -0.001, 0.001);
    s = env.Step(s, action, rng).next_state;
    if (++steps % 40 == 0) s = start;  // stay near the task's states
    benchmark::DoNotOptimize(s.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["substeps"] = env.config().substeps_per_window();
}
BENCHMARK(BM_TactileStep)->Arg(2800)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The sensor model alone: 12 samples x 19 electrodes with noise.
void BM_TactileArrayObserve(benchmark::State& state) {
  const TactilePlatform env{TactileConfig{}};
  const TactileArray sensor{TactileArrayConfig{}};
  Rng rng(1);
  const Eigen::VectorXd s = env.SampleInitialState(rng);
  for (auto _ : state) {
    Eigen::VectorXd observation = sensor.Observe(s, s, rng);
    benchmark::DoNotOptimize(observation.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TactileArrayObserve)->Unit(benchmark::kMicrosecond);

// Whole roll-outs (initial settle, steps, observations, uniform random policy), 20 steps
// each; Arg 0: roll-outs in lockstep, Arg 1: substep rate in Hz.
void BM_TactileRollouts(benchmark::State& state) {
  const TactilePlatform env(AtRate(static_cast<double>(state.range(1))));
  const TactileArray sensor{TactileArrayConfig{}};
  const UniformRandomPolicy policy(env.action_limit());
  RolloutOptions options;
  options.count = static_cast<int>(state.range(0));
  options.max_steps = 20;
  long steps = 0;
  for (auto _ : state) {
    const std::vector<Rollout> rollouts =
        CollectRollouts(env, sensor, IdentityFeaturizer(), policy, options);
    steps += TotalSteps(rollouts);
    ++options.seed;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_TactileRollouts)
    ->Args({1, 2800})
    ->Args({45, 2800})
    ->Args({1, 1000})
    ->Args({45, 1000})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srl::runtime

BENCHMARK_MAIN();
