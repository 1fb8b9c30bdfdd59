#include "runtime/batch/aggregate.h"

#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/figures.h"
#include "runtime/report/goal_table.h"
#include "runtime/report/latent_record.h"
#include "srl/build_info.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;

// The block's path without its extension: `<out>/<experiment>/<block>`.
std::string Stem(const BatchPlan& plan, const Job& job) {
  return (fs::path(ExperimentFolder(plan.out, plan.experiments[job.experiment]->name)) /
          job.block.name)
      .string();
}

// How a table counts an input run: failed when its manifest records a failure, missing when
// it is not done (not run to completion by this batch, e.g. with --no-runs).
bool IsFailed(Freshness freshness) { return freshness == Freshness::kFailed; }
bool IsMissing(Freshness freshness) {
  return freshness != Freshness::kFresh && freshness != Freshness::kFailed;
}

}  // namespace

std::vector<RunResult> InputResults(const BatchPlan& plan, const Job& job,
                                    const std::vector<JobState>& run_states) {
  std::vector<RunResult> results;
  for (int input : job.inputs) {
    const Job& run = plan.jobs[input];
    const Freshness freshness = run_states[input].freshness;
    RunResult result{RunGroup(run.name), {}, IsFailed(freshness), IsMissing(freshness)};
    // A failed run's curve up to its failure is still drawn (not tabulated).
    if (freshness == Freshness::kFresh || freshness == Freshness::kFailed) {
      std::string error;
      const std::string path = (fs::path(run.outputs.front()) / "curve.csv").string();
      const bool fresh = freshness == Freshness::kFresh;
      std::string text;
      if (fresh || std::filesystem::exists(path)) text = ReadFile(path);
      auto records = ParseCurveCsv(text, &error);
      if (!records && fresh) throw std::runtime_error(path + ": " + error);
      if (records) result.records = std::move(*records);
    }
    results.push_back(std::move(result));
  }
  return results;
}

namespace {

std::string GroupLabel(const std::string& experiment, const std::string& group) {
  const std::string prefix = experiment + "/";
  if (group.rfind(prefix, 0) == 0) return group.substr(prefix.size());
  return group;
}

}  // namespace

std::vector<GroupCurves> CurvesOf(const lang::CheckedExperiment& experiment,
                                  const std::vector<RunResult>& results) {
  std::vector<GroupCurves> groups;
  std::map<std::string, size_t> index;
  for (const RunResult& result : results) {
    auto [it, added] = index.emplace(result.group, groups.size());
    if (added) {
      // Without variants the one group is the experiment: its description says what it is.
      const bool whole = result.group == experiment.name && !experiment.description.empty();
      groups.push_back({whole ? experiment.description : GroupLabel(experiment.name, result.group),
                        {}, 0, 0, {}});
    }
    GroupCurves& group = groups[it->second];
    if (result.missing) {
      ++group.missing;
    } else if (result.failed) {
      ++group.failed;
      if (result.records.size() > 1) group.failed_runs.push_back(result.records);
    } else {
      group.runs.push_back(result.records);
    }
  }
  return groups;
}

namespace {

// The runs of a diagnostics figure, labelled by seed: a failed run is drawn up to its failure,
// a run not done yet is a legend entry without a line.
std::vector<DiagnosticsRun> DiagnosticsOf(const BatchPlan& plan, const Job& job,
                                          std::vector<RunResult> results) {
  std::vector<DiagnosticsRun> runs;
  for (size_t i = 0; i < results.size(); ++i) {
    RunResult& result = results[i];
    std::string label = "seed " + std::to_string(plan.jobs[job.inputs[i]].run->seed_index);
    if (result.missing) {
      label += " (not run yet)";
    } else if (result.failed && result.records.empty()) {
      label += " (failed)";
    } else if (result.failed) {
      const size_t updates = result.records.size() - 1;
      label +=
          " (failed after " + std::to_string(updates) + (updates == 1 ? " update)" : " updates)");
    }
    runs.push_back({label, std::move(result.records)});
  }
  return runs;
}

// The goal records of a goal table's inputs: a completed run without final_policy.csv has
// none (it predates the record); a damaged one is an error.
std::vector<GoalRunResult> GoalInputs(const BatchPlan& plan, const Job& job,
                                      const std::vector<JobState>& run_states) {
  std::vector<GoalRunResult> results;
  for (int input : job.inputs) {
    const Job& run = plan.jobs[input];
    const Freshness freshness = run_states[input].freshness;
    GoalRunResult result{RunGroup(run.name), IsFailed(freshness), IsMissing(freshness), {}};
    if (freshness == Freshness::kFresh) {
      const std::string path = FinalPolicyFile(run);
      if (fs::exists(path)) {
        std::string error;
        auto records = ParseGoalCsv(ReadFile(path), &error);
        if (!records) throw std::runtime_error(path + ": " + error);
        result.rollouts = std::move(*records);
      }
    }
    results.push_back(std::move(result));
  }
  return results;
}

GoalCriterion CriterionOf(const lang::ComponentSpec& table) {
  GoalCriterion criterion;
  criterion.within_deg = table.Number("within") * 180.0 / std::numbers::pi;
  criterion.min_steps = static_cast<int>(table.Integer("min_steps"));
  return criterion;
}

void WriteKey(const BatchPlan& plan, const Job& job, const std::string& key) {
  WriteFileAtomically(KeyFile(plan, job), key + "\n");
}

SummaryMetric MetricOf(const lang::ComponentSpec& table) {
  const std::optional<SummaryMetric> metric = ParseSummaryMetric(BlockText(table, "metric"));
  return metric.value_or(SummaryMetric::kBoth);
}

}  // namespace

std::string BlockText(const lang::ComponentSpec& block, const std::string& field) {
  const auto it = block.fields.find(field);
  if (it == block.fields.end()) return "";
  if (const auto* text = std::get_if<std::string>(&it->second.value)) return *text;
  return "";
}

void ReportRenderer::Table(const lang::CheckedExperiment& experiment,
                           const lang::ComponentSpec& table, const std::vector<SummaryRow>& rows,
                           const std::string& stem) {
  const SummaryMetric metric = MetricOf(table);
  const std::string title = BlockText(table, "title");
  std::ostringstream md;
  if (!title.empty()) md << "# " << title << "\n\n";
  md << "Experiment `" << experiment.name << "` (" << experiment.file << "), srl "
     << build_info::kVersion << "; mean ± sample std over seeds.\n\n"
     << SummaryMarkdown(rows, metric);
  const std::string paper = BlockText(table, "paper");
  if (!paper.empty()) md << "\nPaper: " << paper << "\n";
  WriteFileAtomically(stem + ".md", md.str());
  WriteFileAtomically(stem + ".csv", SummaryCsv(rows, metric));
  WriteFileAtomically(stem + ".tex", "% " + experiment.name + " (" + experiment.file + "), srl " +
                                         build_info::kVersion + "\n" +
                                         SummaryLatex(rows, title, metric));
}

void ReportRenderer::GoalTable(const lang::CheckedExperiment& experiment,
                               const lang::ComponentSpec& table,
                               const std::vector<GoalRow>& rows, const GoalCriterion& criterion,
                               const std::string& stem) {
  const std::string title = BlockText(table, "title");
  std::ostringstream md;
  if (!title.empty()) md << "# " << title << "\n\n";
  md << "Experiment `" << experiment.name << "` (" << experiment.file << "), srl "
     << build_info::kVersion
     << "; the final mean policy's evaluation roll-outs (final_policy.csv of each run), "
        "percentages per run, mean ± sample std over seeds.\n\n"
     << GoalTableMarkdown(rows, criterion);
  const std::string paper = BlockText(table, "paper");
  if (!paper.empty()) md << "\nPaper: " << paper << "\n";
  WriteFileAtomically(stem + ".md", md.str());
  WriteFileAtomically(stem + ".csv", GoalTableCsv(rows));
  WriteFileAtomically(stem + ".tex", "% " + experiment.name + " (" + experiment.file + "), srl " +
                                         build_info::kVersion + "\n" +
                                         GoalTableLatex(rows, criterion, title));
}

LineChart CurvesChart(const std::string& title, const std::vector<GroupCurves>& groups) {
  LineChart chart;
  chart.title = title;
  // Each variant's mean policy in its own colour, dashed and without bars, beside it.
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupCurves& group = groups[g];
    if (!group.failed_runs.empty()) {
      // What the failed runs learned before they failed, in the group's colour, no bars.
      const size_t failed = group.failed_runs.size();
      CurveSeries partial = SeriesFromRuns(
          group.label + " (" + std::to_string(failed) +
              (failed == 1 ? " failed run, until it failed)" : " failed runs, until they failed)"),
          group.failed_runs);
      partial.style = {static_cast<int>(g), false, false};
      chart.series.push_back(std::move(partial));
    }
    if (group.runs.empty()) continue;  // nothing completed: no curve, the colour stays its own
    const int planned = static_cast<int>(group.runs.size()) + group.failed + group.missing;
    const std::string runs =
        std::to_string(group.runs.size()) +
        (group.runs.size() == static_cast<size_t>(planned) ? "" : " of " + std::to_string(planned)) +
        (planned == 1 ? " run" : " runs") +
        (group.failed ? ", " + std::to_string(group.failed) + " failed" : "");
    CurveSeries stochastic = SeriesFromRuns(group.label + " (" + runs + ")", group.runs);
    stochastic.style.colour_index = static_cast<int>(g);
    CurveSeries mean = MeanPolicySeriesFromRuns(
        group.label + ", mean policy (dashed: no exploration)", group.runs);
    mean.style = {static_cast<int>(g), true, false};
    chart.series.push_back(std::move(stochastic));
    chart.series.push_back(std::move(mean));
  }
  return chart;
}

void ReportRenderer::Curves(const lang::ComponentSpec& figure,
                            const std::vector<GroupCurves>& groups, const std::string& stem) {
  WriteLineChart(CurvesChart(BlockText(figure, "title"), groups), stem);
}

void ReportRenderer::Latent(const lang::ComponentSpec& figure, const std::string& latent_csv,
                            const std::string& stem) {
  std::string error;
  const std::optional<LatentRecord> record = ParseLatentCsv(latent_csv, &error);
  if (!record) throw std::runtime_error("latent.csv: " + error);
  WriteLatentScatter(ScatterFromLatent(BlockText(figure, "title"), *record), stem);
}

void ReportRenderer::Diagnostics(const lang::ComponentSpec& figure,
                                 const std::vector<DiagnosticsRun>& runs, const std::string& stem) {
  WriteDiagnosticsFigure({BlockText(figure, "title"), runs}, stem);
}

void ExecuteAggregate(const BatchPlan& plan, const Job& job,
                      const std::vector<JobState>& run_states, const std::string& key,
                      Renderer& renderer) {
  const lang::CheckedExperiment& experiment = *plan.experiments[job.experiment];
  const std::string stem = Stem(plan, job);
  if (job.kind == JobKind::kTable && IsGoalTable(job.block)) {
    const GoalCriterion criterion = CriterionOf(job.block);
    renderer.GoalTable(experiment, job.block,
                       SummarizeGoal(GoalInputs(plan, job, run_states), criterion), criterion,
                       stem);
  } else if (job.kind == JobKind::kTable) {
    renderer.Table(experiment, job.block, Summarize(InputResults(plan, job, run_states)), stem);
  } else if (job.block.Symbol("kind") == "latent") {
    const Job& run = plan.jobs[job.inputs.front()];
    const std::string path = (fs::path(run.outputs.front()) / "latent.csv").string();
    if (run_states[job.inputs.front()].freshness != Freshness::kFresh || !fs::exists(path)) {
      throw std::runtime_error("no latent.csv of a completed run " + run.name);
    }
    renderer.Latent(job.block, ReadFile(path), stem);
  } else if (job.block.Symbol("kind") == "diagnostics") {
    renderer.Diagnostics(job.block, DiagnosticsOf(plan, job, InputResults(plan, job, run_states)),
                         stem);
  } else {
    renderer.Curves(job.block, CurvesOf(experiment, InputResults(plan, job, run_states)),
                    stem);
  }
  WriteKey(plan, job, key);
}

}  // namespace srl::runtime::batch
