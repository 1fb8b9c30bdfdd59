// The true-state pendulum learns the swing-up (docs/algorithms.md 6, 7): averaged over 5 seeds
// the evaluation reward per step rises from about -97 to better than -35 within 20 iterations
// (220 roll-outs), and once the mean curve has flattened no iteration loses more than a few
// units. One core: about 45 minutes in a -DSRL_NATIVE=ON build, about 2 hours portable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "lang/frontend.h"
#include "runtime/run/run_loop.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class NullObserver : public RunObserver {};

TEST(PendulumLearningSlowTest, TrueStateSwingUpOverFiveSeeds) {
  lang::SourceSet sources;
  lang::DiagnosticSink sink;
  const auto experiment =
      lang::LoadExperiment("experiments/pendulum_state.srl", {}, sources, sink);
  ASSERT_TRUE(experiment) << lang::RenderAll(sink);
  ASSERT_EQ(experiment->runs.size(), 5u);
  const fs::path folder =
      fs::temp_directory_path() / ("srl-learning-" + std::to_string(::getpid()));
  std::vector<std::vector<IterationRecord>> curves;
  for (const lang::RunSpec& run : experiment->runs) {
    RunOptions options;
    options.folder = (folder / run.name).string();
    options.resume = false;
    NullObserver observer;
    const RunOutcome outcome = ExecuteRun(run, options, observer);
    ASSERT_EQ(outcome.status, RunStatus::kCompleted)
        << run.name << ": " << (outcome.failure ? outcome.failure->message : "");
    ASSERT_EQ(outcome.records.size(), 21u);
    curves.push_back(outcome.records);
  }
  fs::remove_all(folder);

  std::vector<double> mean(21, 0.0);
  for (const auto& curve : curves)
    for (size_t k = 0; k < curve.size(); ++k) mean[k] += curve[k].eval_reward / curves.size();
  EXPECT_NEAR(mean.front(), -97.0, 5.0);  // the wide initial policy
  EXPECT_EQ(curves.front().back().rollouts, 220);
  EXPECT_GT(mean.back(), -35.0);
  // Flattened: from the first point within 10 units of the final value on.
  size_t flat = 0;
  while (flat < mean.size() && mean[flat] < mean.back() - 10.0) ++flat;
  for (size_t k = flat + 1; k < mean.size(); ++k) {
    EXPECT_GT(mean[k], mean[k - 1] - 5.0) << "mean reward fell at iteration " << k;
  }
}

}  // namespace
}  // namespace srl::runtime
