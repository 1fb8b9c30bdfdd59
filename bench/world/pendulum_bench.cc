// Cost of one environment step of the visual pendulum, broken down: CVODE dynamics, one
// rendered image by either route, a full camera observation (two images and their
// difference), and whole roll-outs collected alone or 100 in lockstep.
// Items are environment steps (or images for the rendering benchmarks).
#include <benchmark/benchmark.h>

#include <numbers>

#include "runtime/run/rollout.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/state_sensor.h"
#include "runtime/world/pendulum.h"

namespace srl::runtime {
namespace {

PendulumConfig WithMethod(int method) {
  PendulumConfig config;
  config.method = method == 0 ? IntegrationMethod::kBdf : IntegrationMethod::kAdams;
  return config;
}

// Dynamics alone: one control step of 0.05 s (CVODE re-initialised, noise drawn, reward).
void BM_PendulumStep(benchmark::State& state) {
  const Pendulum pendulum(WithMethod(static_cast<int>(state.range(0))));
  Rng rng(1);
  Eigen::VectorXd s = pendulum.SampleInitialState(rng);
  Eigen::VectorXd action(1);
  for (auto _ : state) {
    action[0] = UniformReal(rng, -30.0, 30.0);
    s = pendulum.Step(s, action, rng).next_state;
    benchmark::DoNotOptimize(s.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 0 ? "bdf" : "adams");
}
BENCHMARK(BM_PendulumStep)->Arg(0)->Arg(1);

// One 20 x 20 image by the closed form.
void BM_RenderAnalytic(benchmark::State& state) {
  const CameraConfig config;
  double theta = 0.0;
  for (auto _ : state) {
    Image image = RenderPendulumAnalytic(config, theta);
    benchmark::DoNotOptimize(image.pixels.data());
    theta += 0.01;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderAnalytic);

// One 20 x 20 image through OpenCV, drawn at supersample x the resolution (argument).
void BM_RenderOpenCv(benchmark::State& state) {
  CameraConfig config;
  config.supersample = static_cast<int>(state.range(0));
  double theta = 0.0;
  for (auto _ : state) {
    Image image = RenderPendulum(config, theta);
    benchmark::DoNotOptimize(image.pixels.data());
    theta += 0.01;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderOpenCv)->Arg(10)->Arg(4)->Unit(benchmark::kMicrosecond);

// A camera observation: two images, their difference (800 values). Argument: route.
void BM_CameraObserve(benchmark::State& state) {
  CameraConfig config;
  config.renderer = state.range(0) == 0 ? CameraRenderer::kAnalytic : CameraRenderer::kOpenCv;
  const Camera camera(config);
  Rng rng(1);
  Eigen::Vector2d now(std::numbers::pi, 0.0), before(std::numbers::pi - 0.05, 0.0);
  for (auto _ : state) {
    Eigen::VectorXd observation = camera.Observe(now, before, rng);
    benchmark::DoNotOptimize(observation.data());
    before = now;
    now[0] += 0.01;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 0 ? "analytic" : "opencv");
}
BENCHMARK(BM_CameraObserve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Whole roll-outs (mean 50 steps) under the uniform random policy, count = argument 0 in
// lockstep; argument 1 selects the sensor: 0 true state (dynamics only), 1 camera.
void BM_CollectRollouts(benchmark::State& state) {
  const Pendulum pendulum{PendulumConfig{}};
  const StateSensor state_sensor;
  const Camera camera{CameraConfig{}};
  const Sensor& sensor = state.range(1) == 0 ? static_cast<const Sensor&>(state_sensor) : camera;
  const UniformRandomPolicy policy(pendulum.action_limit());
  RolloutOptions options;
  options.count = static_cast<int>(state.range(0));
  long steps = 0;
  uint64_t first = 0;
  for (auto _ : state) {
    options.first_index = first;
    first += options.count;
    const std::vector<Rollout> rollouts =
        CollectRollouts(pendulum, sensor, IdentityFeaturizer(), policy, options);
    steps += TotalSteps(rollouts);
  }
  state.SetItemsProcessed(steps);
  // Seconds per environment step (printed with an SI prefix: 30u = 30 microseconds).
  state.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(1) == 0 ? "state" : "camera");
}
BENCHMARK(BM_CollectRollouts)
    ->Args({1, 0})
    ->Args({100, 0})
    ->Args({1, 1})
    ->Args({100, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srl::runtime

BENCHMARK_MAIN();
