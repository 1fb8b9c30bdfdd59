#include "runtime/run/run_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "lang/frontend.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/goal_record.h"
#include "runtime/report/manifest.h"
#include "runtime/run/run_folder_lock.h"
#include "runtime/run/run_key.h"
#include "runtime/run/run_outputs.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

// The tiny true-state experiment with `overrides`; its first run.
class RunLoopTest : public ::testing::Test {
 protected:
  lang::RunSpec LoadRun(std::vector<std::string> overrides = {},
                        const std::string& file = "experiments/tiny/pendulum_state.srl") {
    lang::DiagnosticSink sink;
    auto experiment = lang::LoadExperiment(file, overrides, sources_, sink);
    EXPECT_TRUE(experiment) << lang::RenderAll(sink);
    return experiment->runs.front();
  }

  std::string Folder(const std::string& name) {
    const fs::path folder = fs::temp_directory_path() /
                            ("srl-run-loop-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(folder);
    folders_.push_back(folder);
    return folder.string();
  }

  void TearDown() override {
    for (const fs::path& f : folders_) fs::remove_all(f);
  }

  lang::SourceSet sources_;
  std::vector<fs::path> folders_;
};

class NullObserver : public RunObserver {};

// Keeps why runs were not resumed.
class NotResumedObserver : public RunObserver {
 public:
  void OnNotResumed(const std::string& run, const std::string& reason) override {
    reasons.push_back(reason);
  }
  std::vector<std::string> reasons;
};

// The file with one byte flipped, or cut to half its length.
void Damage(const std::string& path, bool truncate) {
  std::string bytes = ReadFile(path);
  if (truncate) {
    bytes.resize(bytes.size() / 2);
  } else {
    bytes[bytes.size() / 3] ^= 0x01;
  }
  WriteFileAtomically(path, bytes);
}

// Stops the run after a given iteration, as a kill would (nothing after it is written).
struct Interrupted {};
class InterruptingObserver : public RunObserver {
 public:
  explicit InterruptingObserver(int after) : after_(after) {}
  void OnIteration(const std::string&, const IterationRecord& record, int) override {
    if (record.iteration == after_) throw Interrupted{};
  }

 private:
  int after_;
};

RunOutcome Execute(const lang::RunSpec& run, const std::string& folder, RunObserver& observer,
                   bool resume = true) {
  RunOptions options;
  options.folder = folder;
  options.resume = resume;
  options.experiment_file = "experiments/tiny/pendulum_state.srl";
  return ExecuteRun(run, options, observer);
}

// A run that cannot be set up leaves the manifest a run starts with, marked failed: the same
// identity, build and configuration fields, no libraries and no iterations.
TEST_F(RunLoopTest, SetupFailureManifestIsTheStartingManifestFailed) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=3"});
  RunOptions options;
  options.folder = Folder("setup-failure");
  options.experiment_file = "experiments/tiny/pendulum_state.srl";
  WriteSetupFailure(run, options, RunFailure{"setup", "no such encoder", -1});
  std::string error;
  const std::optional<Manifest> written =
      ParseManifestJson(ReadFile(options.folder + "/manifest.json"), &error);
  ASSERT_TRUE(written) << error;
  Manifest expected = StartingManifest(run, options);
  EXPECT_EQ(expected.run_name, run.name);
  EXPECT_EQ(expected.iterations_planned, 3);
  EXPECT_EQ(expected.config_hash, lang::HashHex(RunConfigHash(run)));
  expected.started_at = expected.finished_at = written->started_at;
  expected.status = RunStatus::kFailed;
  expected.failure = RunFailure{"setup", "no such encoder", -1};
  EXPECT_EQ(ManifestJson(*written), ManifestJson(expected));
  EXPECT_TRUE(written->libraries.empty());
  EXPECT_EQ(written->failure->stage, "setup");
}

// A folder another process is running in (its lock held: flock locks conflict between open
// files, so holding one here stands for another process) is left alone: nothing is written
// and the error names the folder. Once the lock is released the run goes ahead.
TEST_F(RunLoopTest, AFolderInUseIsNotRunTwice) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=1"});
  NullObserver observer;
  const std::string folder = Folder("busy");
  {
    const RunFolderLock other(folder);
    try {
      Execute(run, folder, observer);
      ADD_FAILURE() << "ran in a folder in use";
    } catch (const std::system_error& e) {
      EXPECT_NE(std::string(e.what()).find(folder + " is being run by another process"),
                std::string::npos)
          << e.what();
    }
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(folder)) {
      files.push_back(entry.path().filename().string());
    }
    EXPECT_EQ(files, std::vector<std::string>{"run.lock"});
  }
  EXPECT_EQ(Execute(run, folder, observer).status, RunStatus::kCompleted);
  // The run released the lock when it ended.
  EXPECT_NO_THROW(RunFolderLock{folder});
}

// policy_step came after the records of results/: at its default it must not change the run
// key (the records are the same), or every committed run would read as stale.
TEST_F(RunLoopTest, TheBoundedStepEntersTheRunKeyOnlyWhenSet) {
  const lang::RunSpec plain = LoadRun();
  EXPECT_EQ(plain.canonical_config.find("policy_step"), std::string::npos);
  EXPECT_EQ(LoadRun({"learner.policy_step=free"}).canonical_config, plain.canonical_config);
  const lang::RunSpec bounded = LoadRun({"learner.policy_step=bounded"});
  EXPECT_NE(bounded.canonical_config.find("policy_step = bounded"), std::string::npos);
  EXPECT_NE(RunConfigHash(bounded), RunConfigHash(plain));
}

// cv_search came after the records too: at its default (nelder_mead) the run key is unchanged.
TEST_F(RunLoopTest, TheCvSearchEntersTheRunKeyOnlyWhenSet) {
  const lang::RunSpec plain = LoadRun();
  EXPECT_EQ(plain.canonical_config.find("cv_search"), std::string::npos);
  EXPECT_EQ(LoadRun({"learner.cv_search=nelder_mead"}).canonical_config, plain.canonical_config);
  const lang::RunSpec quasi_newton = LoadRun({"learner.cv_search=quasi_newton"});
  EXPECT_NE(quasi_newton.canonical_config.find("cv_search = quasi_newton"), std::string::npos);
  EXPECT_NE(RunConfigHash(quasi_newton), RunConfigHash(plain));
}

TEST_F(RunLoopTest, SameSeedGivesBitIdenticalCurves) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=3"});
  NullObserver observer;
  const std::string a = Folder("a"), b = Folder("b");
  const RunOutcome first = Execute(run, a, observer);
  const RunOutcome second = Execute(run, b, observer);
  ASSERT_EQ(first.status, RunStatus::kCompleted);
  ASSERT_EQ(first.records.size(), 4u);  // iteration 0 and three updates
  EXPECT_EQ(ReadFile(a + "/curve.csv"), ReadFile(b + "/curve.csv"));
  EXPECT_EQ(first.records.back().rollouts, 4 + 2 * 2);  // N0 + (it - 1) N_it
  EXPECT_GT(first.records.back().samples, 0);
}

TEST_F(RunLoopTest, EveryUpdateRecordsItsExplorationDiagnostics) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=3"});
  NullObserver observer;
  const RunOutcome outcome = Execute(run, Folder("diagnostics"), observer);
  ASSERT_EQ(outcome.status, RunStatus::kCompleted);
  EXPECT_EQ(outcome.records.front().state_lengths, "");  // the initial policy has no update
  for (size_t k = 1; k < outcome.records.size(); ++k) {
    const IterationRecord& r = outcome.records[k];
    EXPECT_GE(r.policy_noise_std, 1e-3 * 30.0);
    EXPECT_LE(r.policy_noise_std, r.policy_std_min + 1e-12);
    EXPECT_LE(r.policy_std_min, r.policy_std_mean);
    EXPECT_LE(r.policy_std_mean, r.policy_std_max);
    EXPECT_GE(r.at_limit, 0.0);
    EXPECT_LE(r.at_limit, 1.0);
    // The KL from the policy that collected the newest roll-outs is finite and positive;
    // REPS bounds a KL of the same kind (the state-action distribution's) by epsilon = 0.5.
    EXPECT_TRUE(std::isfinite(r.policy_kl)) << k;
    EXPECT_GT(r.policy_kl, 0.0);
    // The RFF policy against the exact GP it stands for: close in mean and spread.
    EXPECT_GE(r.gp_mean_gap, 0.0);
    EXPECT_LT(r.gp_mean_gap, 0.5);
    EXPECT_NEAR(r.gp_std_ratio, 1.0, 0.2);
    // cos theta, sin theta and thetadot: one bandwidth each.
    std::istringstream lengths(r.state_lengths);
    double value;
    int count = 0;
    while (lengths >> value) {
      EXPECT_GT(value, 0.0);
      ++count;
    }
    EXPECT_EQ(count, 3) << r.state_lengths;
    // k_sa: the three state dimensions, then the torque.
    std::istringstream embedding(r.embedding_lengths);
    count = 0;
    while (embedding >> value) {
      EXPECT_GT(value, 0.0);
      ++count;
    }
    EXPECT_EQ(count, 4) << r.embedding_lengths;
    EXPECT_GT(r.bellman_rank, 0);
    EXPECT_GE(r.bellman_effective_rank, 1.0);
  }
  // The initial policy N(0, 60^2) draws beyond +-30 Nm with probability P(|z| > 1/2) = 0.617.
  EXPECT_GT(outcome.records[1].at_limit, 0.5);
  EXPECT_LT(outcome.records[1].at_limit, 0.75);
}

TEST_F(RunLoopTest, FinalPolicyRecordHasEveryMeanPolicyEvaluationRollout) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=2", "evaluate.rollouts=7"});
  NullObserver observer;
  const std::string folder = Folder("final");
  const RunOutcome outcome = Execute(run, folder, observer);
  ASSERT_EQ(outcome.status, RunStatus::kCompleted);
  std::string error;
  const auto records = ParseGoalCsv(ReadFile(folder + "/final_policy.csv"), &error);
  ASSERT_TRUE(records) << error;
  ASSERT_EQ(records->size(), 7u);
  double pooled_reward = 0.0;
  long steps = 0;
  for (size_t i = 0; i < records->size(); ++i) {
    const GoalRolloutRecord& r = (*records)[i];
    EXPECT_EQ(r.rollout, static_cast<int>(i));
    EXPECT_GE(r.steps, 1);
    EXPECT_TRUE(r.end == "reset" || r.end == "step_limit") << r.end;
    // The pendulum starts hanging (about 180 degrees from upright, std 0.1 rad).
    EXPECT_NEAR(r.start_deg, 180.0, 30.0);
    EXPECT_LE(r.min_deg, r.start_deg);
    EXPECT_LE(r.min_deg, r.final_deg);
    EXPECT_GE(r.final_deg, 0.0);
    EXPECT_LE(r.final_deg, 180.0);
    pooled_reward += r.reward_per_step * r.steps;
    steps += r.steps;
  }
  // The same roll-outs as the record's mean-policy reward of the last iteration.
  EXPECT_NEAR(pooled_reward / steps, outcome.records.back().eval_mean_policy_reward, 1e-9);
}

TEST_F(RunLoopTest, InterruptedRunResumesToTheSameRecords) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=4"});
  NullObserver observer;
  const std::string whole = Folder("whole"), broken = Folder("broken");
  Execute(run, whole, observer);
  InterruptingObserver interrupt(2);
  EXPECT_THROW(Execute(run, broken, interrupt), Interrupted);
  const RunOutcome resumed = Execute(run, broken, observer);
  EXPECT_EQ(resumed.resumed_at, 2);
  EXPECT_EQ(resumed.status, RunStatus::kCompleted);
  EXPECT_EQ(ReadFile(whole + "/curve.csv"), ReadFile(broken + "/curve.csv"));
  EXPECT_EQ(ReadFile(whole + "/final_policy.csv"), ReadFile(broken + "/final_policy.csv"));
}

// timings.csv's evaluation counts of the two searches, per iteration.
std::vector<std::pair<int, int>> SearchEvaluations(const std::string& folder) {
  std::istringstream lines(ReadFile(folder + "/timings.csv"));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.substr(line.size() - 34), ",cv_evaluations,policy_evaluations");
  std::vector<std::pair<int, int>> counts;
  while (std::getline(lines, line)) {
    const size_t policy = line.rfind(','), cv = line.rfind(',', policy - 1);
    counts.emplace_back(std::stoi(line.substr(cv + 1, policy - cv - 1)),
                        std::stoi(line.substr(policy + 1)));
  }
  return counts;
}

// warm_start = on: the first update is the cold one; the later ones start both searches from
// the previous update's optima, within the warm budget; a run interrupted and resumed starts
// them from the same optima, read back from the checkpoint, so its records are the same.
TEST_F(RunLoopTest, WarmStartedRunResumesToTheSameRecords) {
  const std::vector<std::string> base = {"experiment.iterations=4", "npreps.cv_evaluations=150"};
  std::vector<std::string> settings = base, warm_settings = base;
  settings.push_back("npreps.warm_start=off");
  warm_settings.push_back("npreps.warm_start=on");
  const lang::RunSpec cold = LoadRun(settings), warm = LoadRun(warm_settings);
  NullObserver observer;
  const std::string cold_folder = Folder("cold"), whole = Folder("warm-whole"),
                    broken = Folder("warm-broken");
  const RunOutcome cold_outcome = Execute(cold, cold_folder, observer);
  const RunOutcome warm_outcome = Execute(warm, whole, observer);
  ASSERT_EQ(warm_outcome.status, RunStatus::kCompleted);
  InterruptingObserver interrupt(2);
  EXPECT_THROW(Execute(warm, broken, interrupt), Interrupted);
  const RunOutcome resumed = Execute(warm, broken, observer);
  EXPECT_EQ(resumed.resumed_at, 2);
  EXPECT_EQ(ReadFile(whole + "/curve.csv"), ReadFile(broken + "/curve.csv"));
  EXPECT_EQ(ReadFile(whole + "/final_policy.csv"), ReadFile(broken + "/final_policy.csv"));
  EXPECT_EQ(SearchEvaluations(whole), SearchEvaluations(broken));

  ASSERT_EQ(cold_outcome.records.size(), 5u);
  ASSERT_EQ(warm_outcome.records.size(), 5u);
  EXPECT_EQ(warm_outcome.records[1].lambda, cold_outcome.records[1].lambda);
  EXPECT_EQ(warm_outcome.records[1].eval_reward, cold_outcome.records[1].eval_reward);
  EXPECT_NE(warm_outcome.records[2].lambda, cold_outcome.records[2].lambda);
  const auto cold_counts = SearchEvaluations(cold_folder), warm_counts = SearchEvaluations(whole);
  ASSERT_EQ(warm_counts.size(), 5u);
  EXPECT_EQ(warm_counts[0], std::make_pair(0, 0));  // the initial policy: no update
  EXPECT_EQ(warm_counts[1], cold_counts[1]);
  int cold_total = 0, warm_total = 0;
  for (size_t k = 2; k < warm_counts.size(); ++k) {
    EXPECT_LE(warm_counts[k].first, 45) << k;
    EXPECT_LE(warm_counts[k].second, 45) << k;
    cold_total += cold_counts[k].first + cold_counts[k].second;
    warm_total += warm_counts[k].first + warm_counts[k].second;
  }
  EXPECT_LT(warm_total, cold_total);
}

TEST_F(RunLoopTest, ResumingAFinishedRunRestoresItsFolder) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=2"});
  NullObserver observer;
  const std::string folder = Folder("finished");
  Execute(run, folder, observer);
  const std::string curve = ReadFile(folder + "/curve.csv");
  WriteFileAtomically(folder + "/curve.csv", curve.substr(0, curve.size() / 2));
  const RunOutcome again = Execute(run, folder, observer);
  EXPECT_EQ(again.resumed_at, 2);
  EXPECT_EQ(again.status, RunStatus::kCompleted);
  EXPECT_EQ(ReadFile(folder + "/curve.csv"), curve);
  std::string error;
  const auto manifest = ParseManifestJson(ReadFile(folder + "/manifest.json"), &error);
  ASSERT_TRUE(manifest) << error;
  EXPECT_EQ(manifest->iterations_completed, 2);
  EXPECT_EQ(manifest->status, RunStatus::kCompleted);
}

TEST_F(RunLoopTest, CheckpointOfAnotherConfigurationIsIgnored) {
  NullObserver observer;
  const std::string folder = Folder("other");
  Execute(LoadRun({"experiment.iterations=2"}), folder, observer);
  const RunOutcome changed = Execute(LoadRun({"experiment.iterations=2", "npreps.epsilon=0.3"}),
                                     folder, observer);
  EXPECT_EQ(changed.resumed_at, -1);
  EXPECT_EQ(changed.status, RunStatus::kCompleted);
}

TEST_F(RunLoopTest, DamagedCheckpointIsNamedAndTheRunStartsAfresh) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=2"});
  NullObserver observer;
  const std::string reference = Folder("reference");
  Execute(run, reference, observer);
  for (const bool truncate : {false, true}) {
    const std::string folder = Folder(truncate ? "truncated" : "flipped");
    InterruptingObserver interrupt(1);
    EXPECT_THROW(Execute(run, folder, interrupt), Interrupted);
    Damage(folder + "/checkpoint.bin", truncate);
    NotResumedObserver told;
    const RunOutcome again = Execute(run, folder, told);
    EXPECT_EQ(again.resumed_at, -1);
    EXPECT_EQ(again.status, RunStatus::kCompleted);
    EXPECT_EQ(told.reasons,
              std::vector<std::string>{"'" + folder +
                                       "/checkpoint.bin': checksum mismatch (corrupt or "
                                       "half-written checkpoint)"});
    EXPECT_EQ(ReadFile(folder + "/curve.csv"), ReadFile(reference + "/curve.csv"));
    EXPECT_EQ(ReadFile(folder + "/final_policy.csv"), ReadFile(reference + "/final_policy.csv"));
  }
}

TEST_F(RunLoopTest, DamagedEncoderWeightsAreNamedAndTheRunStartsAfresh) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=2"}, "experiments/tiny/vae.srl");
  NullObserver observer;
  const std::string reference = Folder("vae-reference");
  Execute(run, reference, observer);
  for (const bool truncate : {false, true}) {
    const std::string folder = Folder(truncate ? "vae-truncated" : "vae-flipped");
    InterruptingObserver interrupt(1);
    EXPECT_THROW(Execute(run, folder, interrupt), Interrupted);
    // The checkpoint after iteration 1 names these weights; a flipped weight that were
    // trusted would change every later iteration.
    const std::string weights = folder + "/encoder-1.weights";
    ASSERT_TRUE(fs::exists(weights));
    Damage(weights, truncate);
    NotResumedObserver told;
    const RunOutcome again = Execute(run, folder, told);
    EXPECT_EQ(again.resumed_at, -1);
    EXPECT_EQ(again.status, RunStatus::kCompleted);
    ASSERT_EQ(told.reasons.size(), 1u);
    EXPECT_EQ(told.reasons[0].rfind(weights + ": corrupt weight file: ", 0), 0u) << told.reasons[0];
    for (const char* file : {"curve.csv", "final_policy.csv", "latent.csv"})
      EXPECT_EQ(ReadFile(folder + "/" + file), ReadFile(reference + "/" + file)) << file;
  }
}

TEST_F(RunLoopTest, CompletedRunsManifestRecordsTheChecksumsOfItsRecords) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=1"}, "experiments/tiny/vae.srl");
  NullObserver observer;
  const std::string folder = Folder("checksums");
  Execute(run, folder, observer);
  std::string error;
  const auto manifest = ParseManifestJson(ReadFile(folder + "/manifest.json"), &error);
  ASSERT_TRUE(manifest) << error;
  std::map<std::string, std::string> expected;
  for (const char* file : {"curve.csv", "final_policy.csv", "latent.csv"})
    expected[file] = FileChecksum(ReadFile(folder + "/" + file));
  EXPECT_EQ(manifest->checksums, expected);
  EXPECT_EQ(VerifyRunFiles(folder, manifest->checksums), "");
}

TEST_F(RunLoopTest, NonFiniteRewardFailsTheRunNamingStageAndIteration) {
  // A reward weight this large overflows to -inf for any angle away from zero.
  const lang::RunSpec run = LoadRun({"experiment.iterations=2", "pendulum.angle_weight=1e308",
                                     "pendulum.velocity_weight=1e308"});
  NullObserver observer;
  const std::string folder = Folder("nan");
  const RunOutcome outcome = Execute(run, folder, observer);
  ASSERT_EQ(outcome.status, RunStatus::kFailed);
  ASSERT_TRUE(outcome.failure);
  EXPECT_EQ(outcome.failure->iteration, 1);
  EXPECT_EQ(outcome.failure->stage.rfind("learn.", 0), 0u) << outcome.failure->stage;
  std::string error;
  const auto manifest = ParseManifestJson(ReadFile(folder + "/manifest.json"), &error);
  ASSERT_TRUE(manifest) << error;
  EXPECT_EQ(manifest->status, RunStatus::kFailed);
  ASSERT_TRUE(manifest->failure);
  EXPECT_EQ(manifest->failure->stage, outcome.failure->stage);
  EXPECT_EQ(manifest->failure->iteration, 1);
}

TEST_F(RunLoopTest, ManifestRecordsConfigurationAndLibraries) {
  const lang::RunSpec run = LoadRun({"experiment.iterations=1"});
  NullObserver observer;
  const std::string folder = Folder("manifest");
  Execute(run, folder, observer);
  std::string error;
  const auto manifest = ParseManifestJson(ReadFile(folder + "/manifest.json"), &error);
  ASSERT_TRUE(manifest) << error;
  EXPECT_EQ(manifest->status, RunStatus::kCompleted);
  EXPECT_EQ(manifest->run_name, run.name);
  EXPECT_EQ(manifest->seed, run.seed);
  EXPECT_EQ(manifest->canonical_config, run.canonical_config);
  EXPECT_EQ(manifest->iterations_completed, 1);
  EXPECT_EQ(manifest->libraries.at("ipopt"), "3.11.9");
  EXPECT_FALSE(manifest->libraries.at("sundials").empty());
  ASSERT_TRUE(manifest->final_reward);
}

}  // namespace
}  // namespace srl::runtime
