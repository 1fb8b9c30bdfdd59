// Shared by the learning tests: an experiment's runs executed to completion in a scratch
// folder, their mean learning curve, and the check that it does not fall once flat.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "lang/frontend.h"
#include "runtime/run/run_loop.h"

namespace srl::runtime::testing {

/// Runs every run of `file` that `select` accepts, fresh, one after another; `inspect` sees
/// each completed run's folder before the scratch folder is removed. A run that does not
/// complete is a fatal failure (wrap the call in ASSERT_NO_FATAL_FAILURE).
inline void RunToCompletion(
    const std::string& file, const std::function<bool(const lang::RunSpec&)>& select,
    const std::function<void(const lang::RunSpec&, const std::string&)>& inspect,
    std::vector<std::vector<IterationRecord>>* curves,
    const std::vector<std::string>& overrides = {}) {
  class NullObserver : public RunObserver {};
  lang::SourceSet sources;
  lang::DiagnosticSink sink;
  const auto experiment = lang::LoadExperiment(file, overrides, sources, sink);
  ASSERT_TRUE(experiment) << lang::RenderAll(sink);
  const std::filesystem::path folder = std::filesystem::temp_directory_path() /
                                       ("srl-learning-" + std::to_string(::getpid()));
  for (const lang::RunSpec& run : experiment->runs) {
    if (!select(run)) continue;
    RunOptions options;
    options.folder = (folder / run.name).string();
    options.resume = false;
    NullObserver observer;
    const RunOutcome outcome = ExecuteRun(run, options, observer);
    ASSERT_EQ(outcome.status, RunStatus::kCompleted)
        << run.name << ": " << (outcome.failure ? outcome.failure->message : "");
    curves->push_back(outcome.records);
    if (inspect) inspect(run, options.folder);
  }
  std::filesystem::remove_all(folder);
}

/// The mean over runs of eval_reward at every iteration (all curves of equal length).
inline std::vector<double> MeanRewardCurve(const std::vector<std::vector<IterationRecord>>& curves) {
  std::vector<double> mean(curves.empty() ? 0 : curves.front().size(), 0.0);
  for (const auto& curve : curves) {
    EXPECT_EQ(curve.size(), mean.size());
    for (size_t k = 0; k < curve.size() && k < mean.size(); ++k)
      mean[k] += curve[k].eval_reward / curves.size();
  }
  return mean;
}

/// Stability: from the first point within `flat_within` of the final value on, no
/// iteration of `mean` loses more than `max_loss`.
inline void ExpectNoLossOnceFlat(const std::vector<double>& mean, double flat_within,
                                 double max_loss) {
  size_t flat = 0;
  while (flat < mean.size() && mean[flat] < mean.back() - flat_within) ++flat;
  for (size_t k = flat + 1; k < mean.size(); ++k) {
    EXPECT_GT(mean[k], mean[k - 1] - max_loss) << "mean reward fell at iteration " << k;
  }
}

}  // namespace srl::runtime::testing
