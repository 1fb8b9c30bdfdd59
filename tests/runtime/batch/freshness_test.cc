#include "runtime/batch/freshness.h"

#include <gtest/gtest.h>

#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

using testing::CompletedManifest;
using testing::ScratchTest;
using testing::TwoVariantExperiment;
using testing::WriteCompletedRun;

class FreshnessTest : public ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    experiment_ = &Load("a.srl", TwoVariantExperiment("f", 1));
    run_ = &experiment_->runs.front();
    folder_ = (scratch_ / "run").string();
  }
  void WriteManifest(const Manifest& manifest) {
    WriteFileAtomically(folder_ + "/manifest.json", ManifestJson(manifest));
  }
  JobState State() const { return RunJobState(*run_, folder_); }

  const lang::CheckedExperiment* experiment_ = nullptr;
  const lang::RunSpec* run_ = nullptr;
  std::string folder_;
};

TEST_F(FreshnessTest, CompletedRunWithItsKeyIsFresh) {
  WriteCompletedRun(*run_, folder_);
  const JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kFresh) << state.reason;
  EXPECT_EQ(state.iterations_done, 2);
  EXPECT_FALSE(state.resumable);
}

TEST_F(FreshnessTest, EmptyFolderIsMissing) { EXPECT_EQ(State().freshness, Freshness::kMissing); }

TEST_F(FreshnessTest, HalfWrittenManifestIsCorrupt) {
  WriteCompletedRun(*run_, folder_);
  const std::string text = ManifestJson(CompletedManifest(*run_));
  WriteFileAtomically(folder_ + "/manifest.json", text.substr(0, text.size() / 2));
  const JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kStale);
  EXPECT_EQ(state.reason.rfind("corrupt manifest.json: ", 0), 0u) << state.reason;
}

// A manifest whose value was altered but still parses as JSON: its own checksum names it, and
// the run is computed again instead of being trusted.
TEST_F(FreshnessTest, AlteredManifestIsCorrupt) {
  WriteCompletedRun(*run_, folder_);
  std::string text = ReadFile(folder_ + "/manifest.json");
  const size_t at = text.find("\"iterations_completed\": ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::string("\"iterations_completed\": ").size(), "1");
  WriteFileAtomically(folder_ + "/manifest.json", text);
  const JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kStale);
  EXPECT_TRUE(state.damaged);
  EXPECT_EQ(state.reason.rfind("corrupt manifest.json: checksum mismatch", 0), 0u) << state.reason;
}

TEST_F(FreshnessTest, TruncatedCurveIsCorrupt) {
  WriteCompletedRun(*run_, folder_);
  const std::string curve = ReadFile(folder_ + "/curve.csv");
  WriteFileAtomically(folder_ + "/curve.csv", curve.substr(0, curve.size() - 7));
  const JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kStale);
  EXPECT_EQ(state.reason.rfind("corrupt curve.csv: ", 0), 0u) << state.reason;
}

TEST_F(FreshnessTest, CurveWithoutItsLastRowIsCorrupt) {
  WriteCompletedRun(*run_, folder_);
  WriteFileAtomically(folder_ + "/curve.csv", CurveCsv(testing::Records(1, 0.0)));
  EXPECT_EQ(State().reason, "corrupt curve.csv: 2 rows, expected 3");
}

TEST_F(FreshnessTest, MissingCurveIsStale) {
  WriteManifest(CompletedManifest(*run_));
  EXPECT_EQ(State().reason, "missing curve.csv");
}

TEST_F(FreshnessTest, InterruptedRunIsIncomplete) {
  Manifest manifest = CompletedManifest(*run_);
  manifest.status = RunStatus::kRunning;
  manifest.iterations_completed = 1;
  WriteManifest(manifest);
  JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kStale);
  EXPECT_EQ(state.reason, "incomplete (1 of 2 iterations)");
  EXPECT_TRUE(state.resumable);
  WriteFileAtomically(folder_ + "/curve.csv", CurveCsv(testing::Records(1, 0.0)));
  EXPECT_TRUE(State().resumable);
  // Killed after the last iteration's curve and checkpoint but before its manifest: the
  // checkpoint holds a finished run, which starts afresh rather than resuming.
  WriteFileAtomically(folder_ + "/curve.csv", CurveCsv(testing::Records(2, 0.0)));
  EXPECT_FALSE(State().resumable);
}

TEST_F(FreshnessTest, FailedRunWithItsKeyIsDoneAndFailed) {
  Manifest manifest = CompletedManifest(*run_);
  manifest.status = RunStatus::kFailed;
  manifest.iterations_completed = 1;
  manifest.failure = RunFailure{"learn.dual", "no convergence", 2};
  WriteManifest(manifest);
  const JobState state = State();
  EXPECT_EQ(state.freshness, Freshness::kFailed);
  EXPECT_EQ(state.reason, "failed in learn.dual at iteration 2: no convergence");
  EXPECT_EQ(RunResultStatus(state), "failed");
}

TEST_F(FreshnessTest, OtherAlgorithmVersionIsStaleWithThatReason) {
  WriteCompletedRun(*run_, folder_);
  Manifest manifest = CompletedManifest(*run_);
  manifest.algorithm_version = "1";
  WriteManifest(manifest);
  EXPECT_EQ(State().reason,
            std::string("algorithm version changed (1 -> ") + kAlgorithmVersion + ")");
  manifest.algorithm_version = "";
  WriteManifest(manifest);
  EXPECT_EQ(State().reason,
            std::string("algorithm version changed (none -> ") + kAlgorithmVersion + ")");
}

TEST_F(FreshnessTest, OtherSrlVersionIsStale) {
  WriteCompletedRun(*run_, folder_);
  Manifest manifest = CompletedManifest(*run_);
  manifest.srl_version = "0.0.1";
  WriteManifest(manifest);
  EXPECT_EQ(State().reason.rfind("srl version changed (0.0.1 -> ", 0), 0u) << State().reason;
}

TEST_F(FreshnessTest, OtherConfigurationIsStale) {
  WriteCompletedRun(experiment_->runs[1], folder_);  // variant b's run in a's folder
  EXPECT_EQ(State().freshness, Freshness::kStale);
  EXPECT_EQ(State().reason, "config changed");
}

class AggregateKeyTest : public ScratchTest {};

TEST_F(AggregateKeyTest, KeyFollowsBlockFieldsAndInputStatuses) {
  const auto& e = Load("a.srl", TwoVariantExperiment("k", 1, "table t {\n  metric = final\n}\n"));
  const auto& edited =
      Load("b.srl", TwoVariantExperiment("k", 1, "table t {\n  metric = auc\n}\n"));
  const BatchPlan plan = MakePlan({&e}, (scratch_ / "out").string());
  const BatchPlan edited_plan = MakePlan({&edited}, (scratch_ / "out").string());
  std::vector<JobState> states(plan.jobs.size(), JobState{Freshness::kFresh, "", 2});
  const Job& table = plan.jobs[2];
  const std::string key = AggregateKey(plan, table, states);
  EXPECT_EQ(key, AggregateKey(plan, table, states));
  EXPECT_NE(key, AggregateKey(edited_plan, edited_plan.jobs[2], states));
  std::vector<JobState> failed = states;
  failed[1].freshness = Freshness::kFailed;
  EXPECT_NE(key, AggregateKey(plan, table, failed));
  // The index covers its inputs' keys.
  const Job& index = plan.jobs.back();
  EXPECT_NE(AggregateKey(plan, index, states), AggregateKey(plan, index, failed));
}

TEST_F(AggregateKeyTest, FreshOnlyWithMatchingKeyFileAndEveryOutput) {
  const auto& e = Load("a.srl", TwoVariantExperiment("k", 1));
  const BatchPlan plan = MakePlan({&e}, (scratch_ / "out").string());
  const Job& table = plan.jobs[2];
  EXPECT_EQ(AggregateJobState(plan, table, "abc").freshness, Freshness::kMissing);
  for (const std::string& output : table.outputs) WriteFileAtomically(output, "x");
  EXPECT_EQ(AggregateJobState(plan, table, "abc").reason, "no key file");
  WriteFileAtomically(KeyFile(plan, table), "abc\n");
  EXPECT_EQ(AggregateJobState(plan, table, "abc").freshness, Freshness::kFresh);
  EXPECT_EQ(AggregateJobState(plan, table, "abd").reason, "inputs changed");
  std::filesystem::remove(table.outputs[1]);
  EXPECT_EQ(AggregateJobState(plan, table, "abc").reason, "output missing");
}

}  // namespace
}  // namespace srl::runtime::batch
