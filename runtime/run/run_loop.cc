#include "runtime/run/run_loop.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "runtime/core/atomic_file.h"
#include "runtime/core/blas.h"
#include "runtime/core/errors.h"
#include "runtime/encode/nn_serialize.h"
#include "runtime/learn/library_versions.h"
#include "runtime/learn/npreps.h"
#include "runtime/run/feature_stage.h"
#include "runtime/run/final_policy.h"
#include "runtime/run/latent_export.h"
#include "runtime/run/policy_diagnostics.h"
#include "runtime/run/run_folder_lock.h"
#include "runtime/run/run_key.h"
#include "runtime/run/run_outputs.h"
#include "runtime/run/run_state.h"
#include "runtime/run/window_file.h"
#include "runtime/sense/library_versions.h"
#include "runtime/world/library_versions.h"

namespace srl::runtime {
namespace {

// Numbers as FormatDouble writes them, space-separated (the record's list columns).
std::string JoinNumbers(const Eigen::VectorXd& values) {
  std::string out;
  for (Eigen::Index k = 0; k < values.size(); ++k) out.append(k ? " " : "").append(FormatDouble(values[k]));
  return out;
}

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Everything one run needs while it goes: components, state, output paths.
class RunLoop {
 public:
  RunLoop(const lang::RunSpec& spec, const RunOptions& options, RunObserver& observer)
      : spec_(spec),
        options_(options),
        observer_(observer),
        setup_(BuildRunSetup(spec)),
        features_(setup_),
        config_hash_(RunConfigHash(spec)) {}

  RunOutcome Run();

 private:
  std::string Path(const std::string& file) const {
    return (std::filesystem::path(options_.folder) / file).string();
  }
  void StartManifest();
  bool TryResume();
  void InitialIteration();
  void Iteration(int iteration);
  /// Evaluates `policy`; `mean_rollouts`, when given, receives the mean policy's roll-outs.
  IterationRecord Evaluate(const Policy& policy, StageTimes& times,
                           std::vector<Rollout>* mean_rollouts = nullptr) const;
  void CollectTraining(const Policy& policy, int iteration, int count, StageTimes& times);
  /// The roll-outs the update of `iteration` learns from.
  std::vector<const StoredRollout*> Window(int iteration) const;
  /// The window's transitions, with the policy being updated (`iteration` - 1) where it acted.
  learn::SampleBatch WindowBatch(const std::vector<const StoredRollout*>& window,
                                 int iteration) const;
  void Diagnose(const Policy& policy, const learn::SampleBatch& batch,
                IterationRecord& record) const;
  /// The roll-outs of the learner's window after the last iteration.
  std::vector<const Rollout*> LastWindow() const;
  void Commit(const IterationRecord& record, const StageTimes& times);
  void Finish(RunOutcome& outcome);

  const lang::RunSpec& spec_;
  const RunOptions& options_;
  RunObserver& observer_;
  RunSetup setup_;
  FeatureStage features_;
  const uint64_t config_hash_;
  RunState state_;
  Manifest manifest_;
  Clock::time_point started_ = Clock::now();
};

void RunLoop::StartManifest() {
  manifest_ = StartingManifest(spec_, options_);
  manifest_.libraries = {{"eigen", EigenVersion()},     {"ipopt", IpoptVersion()},
                         {"sundials", SundialsVersion()}, {"opencv", OpenCvVersion()},
                         {"bullet", BulletVersion()}, {"blas", LoadedBlas()}};
  WriteFileAtomically(Path("manifest.json"), ManifestJson(manifest_));
}

bool RunLoop::TryResume() {
  const std::string path = Path("checkpoint.bin");
  if (!options_.resume || !std::filesystem::exists(path)) return false;
  std::string error;
  RunState loaded;
  if (!DeserializeRunState(ReadFile(path), config_hash_, *setup_.sensor, &loaded, &error)) {
    // Another configuration or a damaged file: never trusted, the run starts afresh.
    observer_.OnNotResumed(spec_.name, "'" + path + "': " + error);
    return false;
  }
  try {
    features_.Load(loaded.encoder_file.empty() ? "" : Path(loaded.encoder_file));
  } catch (const encode::WeightFileError& e) {
    // Load changes nothing when it fails, so the fresh start is the uninterrupted run.
    observer_.OnNotResumed(spec_.name, e.what());
    return false;
  }
  state_ = std::move(loaded);
  return true;
}

IterationRecord RunLoop::Evaluate(const Policy& policy, StageTimes& times,
                                  std::vector<Rollout>* mean_rollouts) const {
  const Clock::time_point start = Clock::now();
  RolloutOptions options;
  options.seed = setup_.loop.eval_seed;
  options.count = setup_.loop.eval_rollouts;
  options.max_steps = spec_.Only("world").Integer("max_steps");
  options.explore = true;
  const std::vector<Rollout> stochastic = CollectRollouts(
      *setup_.world, *setup_.sensor, features_.featurizer(), policy, options);
  options.explore = false;
  std::vector<Rollout> mean = CollectRollouts(*setup_.world, *setup_.sensor,
                                                    features_.featurizer(), policy, options);
  IterationRecord record;
  record.eval_reward = RewardPerStep(stochastic);
  record.eval_mean_policy_reward = RewardPerStep(mean);
  record.eval_mean_steps = static_cast<double>(TotalSteps(stochastic)) / stochastic.size();
  // Spread of the per-roll-out averages (sample std).
  const double average = MeanRolloutAverageReward(stochastic);
  double sum_squares = 0.0;
  for (const Rollout& r : stochastic) {
    const double d = r.rewards.mean() - average;
    sum_squares += d * d;
  }
  record.eval_reward_std =
      stochastic.size() > 1 ? std::sqrt(sum_squares / (stochastic.size() - 1)) : 0.0;
  if (setup_.loop.headline_mean_policy) {
    std::swap(record.eval_reward, record.eval_mean_policy_reward);
  }
  times.evaluate_s = SecondsSince(start);
  if (mean_rollouts) *mean_rollouts = std::move(mean);
  return record;
}

void RunLoop::CollectTraining(const Policy& policy, int iteration, int count, StageTimes& times) {
  const Clock::time_point start = Clock::now();
  RolloutOptions options;
  options.seed = DeriveSeed(setup_.seed, "collect");
  options.first_index = state_.rollouts.size();
  options.count = count;
  options.explore = true;
  options.max_steps = spec_.Only("world").Integer("max_steps");
  options.record_distribution = true;
  std::vector<Rollout> rollouts =
      CollectRollouts(*setup_.world, *setup_.sensor, features_.featurizer(), policy, options);
  for (Rollout& r : rollouts) state_.rollouts.push_back({std::move(r), iteration, options.seed});
  times.collect_s = SecondsSince(start);
}

std::vector<const Rollout*> RunLoop::LastWindow() const {
  std::vector<const Rollout*> rollouts;
  for (const StoredRollout* r : Window(state_.completed_iterations + 1)) {
    rollouts.push_back(&r->data);
  }
  return rollouts;
}

std::vector<const StoredRollout*> RunLoop::Window(int iteration) const {
  const int total = static_cast<int>(state_.rollouts.size());
  const int window = iteration == 1 ? total : std::min(total, setup_.loop.window_rollouts());
  std::vector<const StoredRollout*> rollouts;
  for (int i = total - window; i < total; ++i) rollouts.push_back(&state_.rollouts[i]);
  return rollouts;
}

learn::SampleBatch RunLoop::WindowBatch(const std::vector<const StoredRollout*>& window,
                                        int iteration) const {
  std::vector<const Rollout*> rollouts;
  for (const StoredRollout* r : window) rollouts.push_back(&r->data);
  const encode::TransitionData transitions = TransitionsOf(rollouts);
  learn::SampleBatch batch;
  batch.x = features_.Features(transitions.obs);
  batch.x_next = features_.Features(transitions.next_obs);
  batch.actions = transitions.actions;
  batch.sampled_actions.resize(batch.actions.rows(), batch.actions.cols());
  batch.rewards.resize(transitions.obs.rows());
  long row = 0;
  for (size_t r = 0; r < rollouts.size(); ++r) {
    const int steps = rollouts[r]->steps();
    batch.rewards.segment(row, steps) = rollouts[r]->rewards;
    batch.sampled_actions.middleRows(row, steps) = rollouts[r]->sampled_actions;
    batch.rollout_id.insert(batch.rollout_id.end(), steps, static_cast<int>(r));
    row += steps;
  }
  batch.gamma = 1.0 - setup_.world->reset_probability();
  batch.layout = setup_.layout;

  // The states the previous policy visited: its roll-outs are the window's newest, and each
  // records the distribution it drew from (empty when one does not).
  long rows = 0;
  for (const StoredRollout* r : window) rows += r->iteration == iteration - 1 ? r->data.steps() : 0;
  const Eigen::Index actions = batch.actions.cols();
  learn::PolicyAnchor& previous = batch.previous;
  previous.x.resize(rows, batch.x.cols());
  previous.mean.resize(rows, actions);
  previous.std.resize(rows, actions);
  long out = 0;
  bool described = true;
  row = 0;
  for (const StoredRollout* r : window) {
    const int steps = r->data.steps();
    if (r->iteration == iteration - 1) {
      described = described && r->data.policy_mean.rows() == steps &&
                  r->data.policy_std.rows() == steps;
      if (described) {
        previous.x.middleRows(out, steps) = batch.x.middleRows(row, steps);
        previous.mean.middleRows(out, steps) = r->data.policy_mean;
        previous.std.middleRows(out, steps) = r->data.policy_std;
      }
      out += steps;
    }
    row += steps;
  }
  if (!described) previous = learn::PolicyAnchor{};
  return batch;
}

void RunLoop::Diagnose(const Policy& policy, const learn::SampleBatch& batch,
                       IterationRecord& record) const {
  const PolicyDiagnostics d = DiagnosePolicy(policy, batch.x, batch.sampled_actions,
                                             setup_.world->action_limit(), batch.previous);
  record.policy_std_mean = d.std_mean;
  record.policy_std_min = d.std_min;
  record.policy_std_max = d.std_max;
  record.at_limit = d.at_limit;
  record.policy_kl = d.kl_from_previous;
}

void RunLoop::Commit(const IterationRecord& record, const StageTimes& times) {
  state_.records.push_back(record);
  state_.times.push_back(times);
  state_.completed_iterations = record.iteration;
  // Encoder weights first, under a new name; the checkpoint then names them.
  const std::string previous = state_.encoder_file;
  if (features_.has_encoder()) {
    state_.encoder_file = "encoder-" + std::to_string(record.iteration) + ".weights";
    features_.Save(Path(state_.encoder_file));
  }
  WriteFileAtomically(Path("curve.csv"), CurveCsv(state_.records));
  WriteFileAtomically(Path("timings.csv"), TimingsCsv(state_.times));
  WriteFileAtomically(Path("checkpoint.bin"), SerializeRunState(state_, config_hash_));
  if (!previous.empty() && previous != state_.encoder_file) {
    std::filesystem::remove(Path(previous));
  }
  manifest_.iterations_completed = record.iteration;
  manifest_.wall_seconds = SecondsSince(started_);
  WriteFileAtomically(Path("manifest.json"), ManifestJson(manifest_));
  observer_.OnIteration(spec_.name, record, setup_.loop.iterations);
}

void RunLoop::InitialIteration() {
  StageTimes times;
  const learn::GaussianInitialPolicy initial(setup_.world->action_limit(),
                                             setup_.learner.initial_std_fraction);
  CollectTraining(initial, 0, setup_.loop.initial_rollouts, times);
  IterationRecord record = Evaluate(initial, times);
  record.iteration = 0;
  record.rollouts = 0;
  Commit(record, times);
}

void RunLoop::Iteration(int iteration) {
  StageTimes times;
  times.iteration = iteration;
  const Clock::time_point encoder_start = Clock::now();
  const std::optional<encode::TrainSummary> fit = features_.Refit(state_, iteration);
  times.encoder_s = SecondsSince(encoder_start);
  const std::vector<const StoredRollout*> window = Window(iteration);
  const learn::SampleBatch batch = WindowBatch(window, iteration);
  if (options_.save_windows) {
    WriteFileAtomically(Path("window-" + std::to_string(iteration) + ".csv"), WindowCsv(batch));
  }
  learn::UpdateResult update =
      learn::NpRepsUpdate(setup_.learner, batch, setup_.world->action_limit(),
                          DeriveSeed(setup_.seed, "learner"),
                          learn::SearchOptimum{state_.cv_theta, state_.policy_theta});
  const learn::UpdateReport& report = update.report;
  // Carried in the checkpoint, so that a resumed run warm-starts as the uninterrupted one.
  state_.cv_theta = report.optimum.cv_theta;
  state_.policy_theta = report.optimum.policy_theta;
  times.cv_evaluations = report.cv_evaluations;
  times.policy_evaluations = report.policy.evaluations;
  times.kernels_s = report.seconds.kernels;
  times.cv_s = report.seconds.cv;
  times.embedding_s = report.seconds.embedding;
  times.dual_s = report.seconds.dual;
  times.policy_s = report.seconds.policy;
  const bool last = iteration == setup_.loop.iterations;
  std::vector<Rollout> mean_rollouts;
  IterationRecord record = Evaluate(*update.policy, times, last ? &mean_rollouts : nullptr);
  if (last) {
    // Before the last commit: a run killed in between redoes the iteration and this file.
    WriteFileAtomically(Path("final_policy.csv"),
                        GoalCsv(GoalRecordsOf(*setup_.world, mean_rollouts)));
  }
  record.iteration = iteration;
  record.rollouts = setup_.loop.initial_rollouts + (iteration - 1) * setup_.loop.rollouts_per_iteration;
  record.samples = report.n;
  record.kl = report.kl;
  record.eta = report.eta;
  record.ess = report.ess;
  record.feature_violation = report.max_feature_violation;
  record.dual_value = report.dual_value;
  record.solver_status = report.solver_status;
  record.solver_iterations = report.solver_iterations;
  record.lambda = report.lambda;
  record.policy_noise_std = report.policy.noise_std;
  record.policy_prior_std = report.policy.prior_std;
  record.gp_mean_gap = report.gp_mean_gap;
  record.gp_std_ratio = report.gp_std_ratio;
  record.state_lengths = JoinNumbers(report.state_kernel_lengths);
  const std::string action_lengths = JoinNumbers(report.embedding_action_lengths);
  record.embedding_lengths = JoinNumbers(report.embedding_state_lengths);
  if (!action_lengths.empty()) {
    record.embedding_lengths += (record.embedding_lengths.empty() ? "" : " ") + action_lengths;
  }
  record.bellman_rank = report.bellman_rank;
  record.bellman_effective_rank = report.bellman_effective_rank;
  Diagnose(*update.policy, batch, record);
  if (fit) {
    record.encoder_loss = fit->training_loss;
    record.encoder_reconstruction = fit->reconstruction_error;
  }
  if (iteration < setup_.loop.iterations) {
    CollectTraining(*update.policy, iteration, setup_.loop.rollouts_per_iteration, times);
  }
  Commit(record, times);
}

void RunLoop::Finish(RunOutcome& outcome) {
  outcome.records = state_.records;
  manifest_.status = outcome.status;
  manifest_.failure = outcome.failure;
  manifest_.finished_at = UtcNowIso8601();
  manifest_.wall_seconds = SecondsSince(started_);
  if (!state_.records.empty() && outcome.status == RunStatus::kCompleted) {
    manifest_.final_reward = state_.records.back().eval_reward;
    manifest_.checksums = ChecksumRunFiles(options_.folder);
  }
  WriteFileAtomically(Path("manifest.json"), ManifestJson(manifest_));
}

RunOutcome RunLoop::Run() {
  RunOutcome outcome;
  StartManifest();
  if (TryResume()) {
    outcome.resumed_at = state_.completed_iterations;
    // The folder's other files may be older or damaged: they are restored from the
    // checkpoint, so that even a resumed finished run leaves a consistent folder.
    WriteFileAtomically(Path("curve.csv"), CurveCsv(state_.records));
    WriteFileAtomically(Path("timings.csv"), TimingsCsv(state_.times));
    manifest_.iterations_completed = state_.completed_iterations;
    WriteFileAtomically(Path("manifest.json"), ManifestJson(manifest_));
  }
  observer_.OnStart(spec_.name, setup_.loop.iterations, outcome.resumed_at);
  int iteration = state_.completed_iterations + 1;
  try {
    if (iteration == 0) InitialIteration(), ++iteration;
    for (; iteration <= setup_.loop.iterations; ++iteration) Iteration(iteration);
    WriteLatentOutputs(setup_, features_, LastWindow(), options_.folder);
    outcome.status = RunStatus::kCompleted;
  } catch (const NumericalError& e) {
    // A numerical fault ends this run only; the record says where.
    outcome.status = RunStatus::kFailed;
    outcome.failure = RunFailure{e.stage(), e.what(), iteration};
  }
  Finish(outcome);
  return outcome;
}

}  // namespace

Manifest StartingManifest(const lang::RunSpec& run, const RunOptions& options) {
  Manifest manifest;
  manifest.run_name = run.name;
  manifest.experiment = run.experiment;
  manifest.experiment_file = options.experiment_file;
  manifest.variant = run.variant;
  manifest.seed_index = run.seed_index;
  manifest.seed = run.seed;
  manifest.config_hash = lang::HashHex(RunConfigHash(run));
  manifest.canonical_config = run.canonical_config;
  manifest.iterations_planned = run.iterations;
  FillBuildInfo(manifest);
  // Built, then moved in: assigning the literal trips GCC 12's -Wrestrict false positive
  // (PR 105329) in the portable build.
  manifest.algorithm_version = std::string(kAlgorithmVersion);
  manifest.host = HostName();
  manifest.started_at = UtcNowIso8601();
  return manifest;
}

void WriteSetupFailure(const lang::RunSpec& run, const RunOptions& options,
                       const RunFailure& failure) {
  Manifest manifest = StartingManifest(run, options);
  manifest.finished_at = manifest.started_at;
  manifest.status = RunStatus::kFailed;
  manifest.failure = failure;
  WriteFileAtomically((std::filesystem::path(options.folder) / "manifest.json").string(),
                      ManifestJson(manifest));
}

RunOutcome ExecuteRun(const lang::RunSpec& run, const RunOptions& options,
                      RunObserver& observer) {
  const RunFolderLock lock(options.folder);
  RunLoop loop(run, options, observer);
  return loop.Run();
}

}  // namespace srl::runtime
