// Shared by the batch tests: experiments loaded from text, run folders written as a
// finished run would leave them, a scratch folder per test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "lang/frontend.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/iteration_record.h"
#include "runtime/report/manifest.h"
#include "runtime/run/run_key.h"

namespace srl::runtime::batch::testing {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary folder, removed at the end of the test.
class ScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("srl-batch-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  /// Loads `text` saved as <scratch>/<file> with command-line `overrides`; fails the test on
  /// diagnostics.
  const lang::CheckedExperiment& Load(const std::string& file, const std::string& text,
                                      const std::vector<std::string>& overrides = {}) {
    const std::string path = (scratch_ / file).string();
    WriteFileAtomically(path, text);
    sources_.push_back(std::make_unique<lang::SourceSet>());
    lang::DiagnosticSink sink;
    auto experiment = lang::LoadExperiment(path, overrides, *sources_.back(), sink);
    EXPECT_TRUE(experiment.has_value()) << file;
    experiments_.push_back(std::make_unique<lang::CheckedExperiment>(std::move(*experiment)));
    return *experiments_.back();
  }

  fs::path scratch_;
  std::vector<std::unique_ptr<lang::SourceSet>> sources_;
  std::vector<std::unique_ptr<lang::CheckedExperiment>> experiments_;
};

/// A small experiment on the true pendulum state: variants a and b, `seeds` seeds each.
inline std::string TwoVariantExperiment(const std::string& name, int seeds = 2,
                                        const std::string& extra = "") {
  return "experiment " + name + " {\n  seeds = " + std::to_string(seeds) +
         "\n  iterations = 2\n}\n"
         "world pendulum {\n  max_steps = 20\n}\n"
         "sensor state {\n  sees = pendulum\n}\n"
         "learner npreps {\n  features = state\n  initial_rollouts = 4\n  rollouts = 2\n"
         "  cv_evaluations = 5\n  rff_features = 20\n}\n"
         "evaluate {\n  rollouts = 3\n}\n"
         "variant a {\n  npreps.rollouts = 2\n}\n"
         "variant b {\n  npreps.rollouts = 3\n}\n" +
         extra;
}

/// The records of a run that completed `iterations`, with eval_reward = offset + iteration.
inline std::vector<IterationRecord> Records(int iterations, double offset) {
  std::vector<IterationRecord> records;
  for (int i = 0; i <= iterations; ++i) {
    IterationRecord r;
    r.iteration = i;
    r.rollouts = 4 * i;
    r.eval_reward = offset + i;
    r.eval_mean_policy_reward = offset + 2 * i;
    records.push_back(r);
  }
  return records;
}

/// The manifest a completed run of `run` writes.
inline Manifest CompletedManifest(const lang::RunSpec& run) {
  Manifest m;
  m.run_name = run.name;
  m.experiment = run.experiment;
  m.variant = run.variant;
  m.seed_index = run.seed_index;
  m.seed = run.seed;
  m.config_hash = lang::HashHex(RunConfigHash(run));
  m.canonical_config = run.canonical_config;
  m.iterations_planned = run.iterations;
  m.iterations_completed = run.iterations;
  FillBuildInfo(m);
  m.algorithm_version = kAlgorithmVersion;
  m.status = RunStatus::kCompleted;
  return m;
}

/// Writes manifest.json and curve.csv of a completed run into `folder`.
inline void WriteCompletedRun(const lang::RunSpec& run, const std::string& folder,
                              double offset = 0.0) {
  WriteFileAtomically(folder + "/curve.csv", CurveCsv(Records(run.iterations, offset)));
  WriteFileAtomically(folder + "/manifest.json", ManifestJson(CompletedManifest(run)));
}

}  // namespace srl::runtime::batch::testing
