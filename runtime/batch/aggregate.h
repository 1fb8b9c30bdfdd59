// The in-process jobs of a batch: an experiment's tables and figures from its run folders,
// and the results index. Drawing goes through a Renderer so the job graph can be tested
// without the figure code.
#pragma once

#include <string>
#include <vector>

#include "lang/graph_spec.h"
#include "runtime/batch/freshness.h"
#include "runtime/batch/plan.h"
#include "runtime/report/diagnostics_figure.h"
#include "runtime/report/figures.h"
#include "runtime/report/goal_table.h"
#include "runtime/report/summary_table.h"

namespace srl::runtime::batch {

/// The runs of one variant (a group) as a figure draws them.
struct GroupCurves {
  std::string label;  // the group without the experiment prefix ("pca/components=2")
  std::vector<std::vector<IterationRecord>> runs;  // completed runs only, in plan order
  int failed = 0;
  int missing = 0;  // not run to completion yet
  /// The curves of failed runs up to their failure (drawn, never tabulated).
  std::vector<std::vector<IterationRecord>> failed_runs;
};

/// The runs of `results` by group, in the order of their first run: labelled by variant (the
/// group without the experiment's name), or by the experiment's description when the group
/// is the experiment itself (no variants); failed runs' curves kept when they have an update.
std::vector<GroupCurves> CurvesOf(const lang::CheckedExperiment& experiment,
                                  const std::vector<RunResult>& results);

/// The learning curves of `groups`, in order, each in its own colour: the stochastic
/// policy's mean ± std over the completed runs, the mean policy dashed beside it, and what
/// failed runs learned before they failed (no bars). Labels count the runs.
LineChart CurvesChart(const std::string& title, const std::vector<GroupCurves>& groups);

/// Writes tables and figures. Every output file is written atomically.
class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Writes `stem`.md, .csv and .tex for `table` (fields metric, title, paper).
  virtual void Table(const lang::CheckedExperiment& experiment, const lang::ComponentSpec& table,
                     const std::vector<SummaryRow>& rows, const std::string& stem) = 0;
  /// Writes `stem`.md, .csv and .tex for a goal table (fields kind = goal, within,
  /// min_steps, title, paper).
  virtual void GoalTable(const lang::CheckedExperiment& experiment,
                         const lang::ComponentSpec& table, const std::vector<GoalRow>& rows,
                         const GoalCriterion& criterion, const std::string& stem) = 0;
  /// Writes `stem`.svg and .png: learning curves of every group and their mean policies.
  virtual void Curves(const lang::ComponentSpec& figure, const std::vector<GroupCurves>& groups,
                      const std::string& stem) = 0;
  /// Writes `stem`.svg and .png from the text of a run's latent.csv.
  virtual void Latent(const lang::ComponentSpec& figure, const std::string& latent_csv,
                      const std::string& stem) = 0;
  /// Writes `stem`.svg and .png: the exploration diagnostics of a variant's chosen seeds, one
  /// run each (field title).
  virtual void Diagnostics(const lang::ComponentSpec& figure,
                           const std::vector<DiagnosticsRun>& runs, const std::string& stem) = 0;
};

/// The renderer of runtime/report (summary tables, line charts, latent scatters, diagnostics).
class ReportRenderer : public Renderer {
 public:
  void Table(const lang::CheckedExperiment& experiment, const lang::ComponentSpec& table,
             const std::vector<SummaryRow>& rows, const std::string& stem) override;
  void GoalTable(const lang::CheckedExperiment& experiment, const lang::ComponentSpec& table,
                 const std::vector<GoalRow>& rows, const GoalCriterion& criterion,
                 const std::string& stem) override;
  void Curves(const lang::ComponentSpec& figure, const std::vector<GroupCurves>& groups,
              const std::string& stem) override;
  void Latent(const lang::ComponentSpec& figure, const std::string& latent_csv,
              const std::string& stem) override;
  void Diagnostics(const lang::ComponentSpec& figure, const std::vector<DiagnosticsRun>& runs,
                   const std::string& stem) override;
};

/// The run results of a job's run inputs, in input order: failed when the run's manifest
/// records a failure, missing when it is not done; the curve of a fresh run, and of a failed
/// one as far as it was written. @throws std::runtime_error when a fresh run's curve.csv
/// does not parse.
std::vector<RunResult> InputResults(const BatchPlan& plan, const Job& job,
                                    const std::vector<JobState>& run_states);

/// Runs a table or figure job: reads its input run folders (a run that is not fresh counts
/// as failed), renders, then writes the key file (atomically, after the outputs).
/// @throws std::exception when an input cannot be read or a renderer fails; the key file is
///         then not written, so the job stays stale.
void ExecuteAggregate(const BatchPlan& plan, const Job& job,
                      const std::vector<JobState>& run_states, const std::string& key,
                      Renderer& renderer);

/// The text of `<out>/README.md`: every experiment with its tables and figures (links,
/// titles and what the paper reported), in plan order. Deterministic: no dates.
std::string IndexText(const BatchPlan& plan, const std::vector<JobState>& run_states);

/// Writes README.md, then its key file.
void ExecuteIndex(const BatchPlan& plan, const Job& job, const std::vector<JobState>& run_states,
                  const std::string& key);

/// A string field of a table or figure block; "" when the block has no such field.
std::string BlockText(const lang::ComponentSpec& block, const std::string& field);

}  // namespace srl::runtime::batch
