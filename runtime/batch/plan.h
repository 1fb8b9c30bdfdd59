// The plan of `srl batch`: every job that regenerates the results of a set of experiments
// (one per run, table and figure, one per experiment with claims, one for the claims of
// all, and the results index), in a fixed order.
#pragma once

#include <string>
#include <vector>

#include "lang/graph_spec.h"

namespace srl::runtime::batch {

enum class JobKind { kRun, kTable, kFigure, kClaims, kIndex };
/// "run", "table", "figure", "claims", "index".
const char* JobKindName(JobKind kind);

struct Job {
  JobKind kind = JobKind::kRun;
  /// The run name for runs, `<experiment>/<block>` for tables and figures,
  /// `<experiment>/claims` for an experiment's claims, "claims.md" for the claims of all,
  /// "README.md" for the index.
  std::string name;
  /// Index into BatchPlan::experiments; -1 for the jobs over all experiments (the claims of
  /// all and the index), which come last.
  int experiment = -1;
  const lang::RunSpec* run = nullptr;  // runs only; points into the plan's experiments
  /// The table or figure block (a default table when the experiment declares none); for
  /// claims jobs a block `claims` without fields (the claims are the experiment's).
  lang::ComponentSpec block;
  /// Indices of the jobs this one reads, in plan order: runs for tables, figures and an
  /// experiment's claims (the runs of the variants they name), the experiments' claims jobs
  /// for the claims of all, every other aggregate for the index.
  std::vector<int> inputs;
  /// The files the job writes (runs: the run folder).
  std::vector<std::string> outputs;
  /// Runs: the first run job of the plan with the same RunKey (the same resolved
  /// configuration and seed, as when two experiments share a variant), the one computed for
  /// all of them while none is done (runner.h, CopySource); -1 when this run is the first.
  int same_as = -1;
};

struct BatchPlan {
  std::string out;  // the results folder
  /// The experiments, sorted by file name; they must outlive the plan.
  std::vector<const lang::CheckedExperiment*> experiments;
  /// Every run of every experiment first (files sorted, runs in each experiment's order),
  /// then each experiment's tables, figures and claims, then the claims of all (when an
  /// experiment has claims), then the index.
  std::vector<Job> jobs;

  /// Indices of the run jobs, in plan order (the order sharding counts in).
  std::vector<int> RunJobs() const;
};

/// The name of the table an experiment gets when it declares none.
inline constexpr const char* kDefaultTableName = "results";
/// The stem of the claims files, `<out>/<experiment>/claims.*` and `<out>/claims.*`.
inline constexpr const char* kClaimsName = "claims";

/// Builds the plan of `experiments` (sorted here by file name) writing under `out`.
/// @throws std::invalid_argument when two experiments share a name or a figure's
///         `latent_of` or `diagnostics_of` names no variant with runs.
BatchPlan MakePlan(std::vector<const lang::CheckedExperiment*> experiments, const std::string& out);

/// `<out>/runs/<run name>`: the layout `srl run --out <out>/runs` writes.
std::string RunFolder(const std::string& out, const std::string& run_name);
/// `<out>/<experiment>`: where an experiment's tables and figures go.
std::string ExperimentFolder(const std::string& out, const std::string& experiment);
/// `<out>/<experiment>/.keys/<block>.key`: the input key of a table or figure job.
std::string KeyFile(const BatchPlan& plan, const Job& job);
/// `<run folder>/final_policy.csv` of a run job: what goal tables read.
std::string FinalPolicyFile(const Job& run);
/// True for `table { kind = goal }`: a table of the final policy's goal record rather than
/// of the learning curves.
bool IsGoalTable(const lang::ComponentSpec& table);

/// Which run jobs shard `k` of `n` (1-based k) executes: those at position p among the
/// run jobs that are no copy (same_as < 0) with p % n == k - 1. Copies are made by the
/// batch that aggregates.
std::vector<int> ShardRunJobs(const BatchPlan& plan, int k, int n);

}  // namespace srl::runtime::batch
