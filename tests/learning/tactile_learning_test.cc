// The tactile task learns from the 228 electrode values through the VAE (the paper III-C,
// Fig. 7 left): averaged over 5 seeds the evaluation reward per step improves clearly and
// stably, and the final mean policy keeps the pole within 1 degree of the centre in roll-outs
// of at least 10 steps. One core: about 17 minutes in a -DSRL_NATIVE=ON build, 45 portable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "lang/frontend.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/goal_record.h"
#include "runtime/run/run_loop.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class NullObserver : public RunObserver {};

TEST(TactileLearningSlowTest, LearnedFeaturesCentreThePoleOverFiveSeeds) {
  lang::SourceSet sources;
  lang::DiagnosticSink sink;
  const auto experiment = lang::LoadExperiment("experiments/tactile.srl", {}, sources, sink);
  ASSERT_TRUE(experiment) << lang::RenderAll(sink);
  const fs::path folder =
      fs::temp_directory_path() / ("srl-tactile-learning-" + std::to_string(::getpid()));
  std::vector<std::vector<IterationRecord>> curves;
  int long_rollouts = 0, ended_within = 0;
  for (const lang::RunSpec& run : experiment->runs) {
    if (run.variant != "vae") continue;
    RunOptions options;
    options.folder = (folder / run.name).string();
    options.resume = false;
    NullObserver observer;
    const RunOutcome outcome = ExecuteRun(run, options, observer);
    ASSERT_EQ(outcome.status, RunStatus::kCompleted)
        << run.name << ": " << (outcome.failure ? outcome.failure->message : "");
    curves.push_back(outcome.records);
    std::string error;
    const auto goal = ParseGoalCsv(ReadFile(options.folder + "/final_policy.csv"), &error);
    ASSERT_TRUE(goal) << error;
    for (const GoalRolloutRecord& r : *goal) {
      if (r.steps < 10) continue;
      ++long_rollouts;
      ended_within += r.final_deg < 1.0;
    }
  }
  fs::remove_all(folder);
  ASSERT_EQ(curves.size(), 5u);

  std::vector<double> mean(curves.front().size(), 0.0);
  for (const auto& curve : curves) {
    ASSERT_EQ(curve.size(), mean.size());
    for (size_t k = 0; k < curve.size(); ++k) mean[k] += curve[k].eval_reward / curves.size();
  }
  // From 5 degrees the reward is about -20 per step; at the centre 0.
  EXPECT_NEAR(mean.front(), -20.3, 2.0);
  EXPECT_GT(mean.back(), -5.0);
  // Stable: from the first point within 1 of the final value on, no loss above 0.5.
  size_t flat = 0;
  while (flat < mean.size() && mean[flat] < mean.back() - 1.0) ++flat;
  for (size_t k = flat + 1; k < mean.size(); ++k) {
    EXPECT_GT(mean[k], mean[k - 1] - 0.5) << "mean reward fell at iteration " << k;
  }
  // The paper's claim about the final policy, on the pooled long roll-outs of all seeds.
  ASSERT_GT(long_rollouts, 100);
  EXPECT_GT(static_cast<double>(ended_within) / long_rollouts, 0.9);
}

}  // namespace
}  // namespace srl::runtime
