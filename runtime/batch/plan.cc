#include "runtime/batch/plan.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "runtime/run/run_key.h"

namespace srl::runtime::batch {
namespace {

namespace fs = std::filesystem;

lang::FieldValue TextField(lang::ValueType type, const std::string& text) {
  lang::FieldValue value;
  value.type = type;
  value.value = text;
  value.defaulted = true;
  return value;
}

// The table an experiment without `table` blocks gets: both metrics, its description as title.
lang::ComponentSpec DefaultTable(const lang::CheckedExperiment& experiment) {
  lang::ComponentSpec table;
  table.keyword = "table";
  table.name = kDefaultTableName;
  table.fields["metric"] = TextField(lang::ValueType::kEnum, "both");
  table.fields["title"] = TextField(lang::ValueType::kString, experiment.description);
  table.fields["paper"] = TextField(lang::ValueType::kString, "");
  return table;
}

// The variant a figure names in `key` (latent_of, diagnostics_of); "" when it names none.
std::string VariantOf(const lang::ComponentSpec& figure, const std::string& key) {
  const auto it = figure.fields.find(key);
  if (it == figure.fields.end()) return "";
  if (const auto* reference = std::get_if<lang::Reference>(&it->second.value))
    return reference->name;
  return "";
}

std::invalid_argument NoRunOf(const lang::CheckedExperiment& experiment,
                              const lang::ComponentSpec& figure, const std::string& variant) {
  return std::invalid_argument("figure '" + figure.name + "' of experiment '" + experiment.name +
                               "': no run of variant '" + variant + "'");
}

// The runs of `diagnostics_of` at its first sweep point whose seed index is in `seeds` (all
// seeds when the list is empty), in plan order. The checker has checked the list against the
// seed count of the files; where a command line cut the seeds (`--quick`), the listed seeds
// beyond it are left out, and when none is left, every seed there is is shown.
std::vector<int> DiagnosticsInputs(const lang::CheckedExperiment& experiment,
                                   const lang::ComponentSpec& figure,
                                   const std::vector<int>& runs) {
  const std::string variant = VariantOf(figure, "diagnostics_of");
  std::vector<int64_t> seeds;
  if (const auto it = figure.fields.find("seeds"); it != figure.fields.end()) {
    if (const auto* list = std::get_if<std::vector<int64_t>>(&it->second.value)) seeds = *list;
  }
  const lang::RunSpec* first = nullptr;
  std::vector<int> all, listed;
  for (size_t i = 0; i < experiment.runs.size(); ++i) {
    const lang::RunSpec& run = experiment.runs[i];
    if (run.variant != variant) continue;
    if (!first) first = &run;
    if (run.sweep != first->sweep) continue;
    all.push_back(runs[i]);
    if (std::find(seeds.begin(), seeds.end(), run.seed_index) != seeds.end())
      listed.push_back(runs[i]);
  }
  if (all.empty()) throw NoRunOf(experiment, figure, variant);
  return listed.empty() ? all : listed;
}

// The run jobs a figure reads: every run for curves (those of `variants` when it names some); the first run of `latent_of` (or of the
// experiment, without variants) for a latent view; the chosen seeds of `diagnostics_of` for
// diagnostics.
std::vector<int> FigureInputs(const lang::CheckedExperiment& experiment,
                              const lang::ComponentSpec& figure, const std::vector<int>& runs) {
  const std::string& kind = figure.Symbol("kind");
  if (kind == "diagnostics") return DiagnosticsInputs(experiment, figure, runs);
  if (kind != "latent") {
    const auto it = figure.fields.find("variants");
    const auto* chosen =
        it == figure.fields.end() ? nullptr : std::get_if<std::vector<std::string>>(&it->second.value);
    if (!chosen || chosen->empty()) return runs;
    // The chosen variants' runs, variant by variant in the list's order.
    std::vector<int> inputs;
    for (const std::string& variant : *chosen) {
      const size_t before = inputs.size();
      for (size_t i = 0; i < experiment.runs.size(); ++i) {
        if (experiment.runs[i].variant == variant) inputs.push_back(runs[i]);
      }
      if (inputs.size() == before) throw NoRunOf(experiment, figure, variant);
    }
    return inputs;
  }
  const std::string variant = VariantOf(figure, "latent_of");
  for (size_t i = 0; i < experiment.runs.size(); ++i) {
    if (variant.empty() || experiment.runs[i].variant == variant) return {runs[i]};
  }
  throw NoRunOf(experiment, figure, variant);
}

// A claims job writing `stem`.md and .csv; its block has no fields (the claims are the
// experiment's).
Job ClaimsJob(std::string name, int experiment, std::vector<int> inputs, const std::string& stem) {
  Job job;
  job.kind = JobKind::kClaims;
  job.name = std::move(name);
  job.experiment = experiment;
  job.block.keyword = job.block.name = kClaimsName;
  job.inputs = std::move(inputs);
  job.outputs = {stem + ".md", stem + ".csv"};
  return job;
}

// The runs an experiment's claims read: those of the variants the claims name.
std::vector<int> ClaimInputs(const lang::CheckedExperiment& experiment,
                             const std::vector<int>& runs) {
  std::set<std::string> named;
  for (const lang::ComponentSpec& claim : experiment.claims) {
    named.insert(claim.Reference("better"));
    for (const std::string& other : claim.ReferenceList("than")) named.insert(other);
  }
  std::vector<int> inputs;
  for (size_t i = 0; i < experiment.runs.size(); ++i)
    if (named.count(experiment.runs[i].variant)) inputs.push_back(runs[i]);
  return inputs;
}

// The claims of all experiments: one job over the experiments' claims jobs, if any.
void AddClaimsOfAll(BatchPlan& plan, std::vector<int>& aggregates) {
  std::vector<int> inputs;
  for (int j : aggregates)
    if (plan.jobs[j].kind == JobKind::kClaims) inputs.push_back(j);
  if (inputs.empty()) return;
  const std::string stem = (fs::path(plan.out) / kClaimsName).string();
  aggregates.push_back(static_cast<int>(plan.jobs.size()));
  plan.jobs.push_back(ClaimsJob(std::string(kClaimsName) + ".md", -1, inputs, stem));
}

void AddExperimentJobs(BatchPlan& plan, int e, const std::vector<int>& runs) {
  const lang::CheckedExperiment& experiment = *plan.experiments[e];
  const std::string folder = ExperimentFolder(plan.out, experiment.name);
  std::vector<lang::ComponentSpec> tables = experiment.tables;
  if (tables.empty()) tables.push_back(DefaultTable(experiment));
  for (const lang::ComponentSpec& table : tables) {
    Job job{JobKind::kTable, experiment.name + "/" + table.name, e, nullptr, table, runs, {}};
    for (const char* extension : {".md", ".csv", ".tex"})
      job.outputs.push_back((fs::path(folder) / (table.name + extension)).string());
    plan.jobs.push_back(std::move(job));
  }
  for (const lang::ComponentSpec& figure : experiment.figures) {
    Job job{JobKind::kFigure, experiment.name + "/" + figure.name,    e, nullptr,
            figure,           FigureInputs(experiment, figure, runs), {}};
    for (const char* extension : {".svg", ".png"})
      job.outputs.push_back((fs::path(folder) / (figure.name + extension)).string());
    plan.jobs.push_back(std::move(job));
  }
  if (experiment.claims.empty()) return;
  const std::string stem = (fs::path(folder) / kClaimsName).string();
  plan.jobs.push_back(
      ClaimsJob(experiment.name + "/" + kClaimsName, e, ClaimInputs(experiment, runs), stem));
}

}  // namespace

const char* JobKindName(JobKind kind) {
  switch (kind) {
    case JobKind::kRun:
      return "run";
    case JobKind::kTable:
      return "table";
    case JobKind::kFigure:
      return "figure";
    case JobKind::kClaims:
      return "claims";
    case JobKind::kIndex:
      return "index";
  }
  return "?";
}

std::vector<int> BatchPlan::RunJobs() const {
  std::vector<int> runs;
  for (size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].kind == JobKind::kRun) runs.push_back(static_cast<int>(i));
  return runs;
}

std::string RunFolder(const std::string& out, const std::string& run_name) {
  return (fs::path(out) / "runs" / run_name).string();
}

std::string ExperimentFolder(const std::string& out, const std::string& experiment) {
  return (fs::path(out) / experiment).string();
}

std::string KeyFile(const BatchPlan& plan, const Job& job) {
  if (job.experiment < 0) return (fs::path(plan.out) / ".keys" / (job.name + ".key")).string();
  return (fs::path(ExperimentFolder(plan.out, plan.experiments[job.experiment]->name)) / ".keys" /
          (job.block.name + ".key"))
      .string();
}

std::string FinalPolicyFile(const Job& run) {
  return (fs::path(run.outputs.front()) / "final_policy.csv").string();
}

bool IsGoalTable(const lang::ComponentSpec& table) {
  const auto it = table.fields.find("kind");
  if (it == table.fields.end()) return false;
  const auto* text = std::get_if<std::string>(&it->second.value);
  return text && *text == "goal";
}

BatchPlan MakePlan(std::vector<const lang::CheckedExperiment*> experiments,
                   const std::string& out) {
  std::stable_sort(experiments.begin(), experiments.end(),
                   [](const auto* a, const auto* b) { return a->file < b->file; });
  BatchPlan plan;
  plan.out = out;
  plan.experiments = experiments;
  std::set<std::string> names;
  std::map<std::string, int> first_with_key;
  std::vector<std::vector<int>> runs_of(experiments.size());
  for (size_t e = 0; e < experiments.size(); ++e) {
    const lang::CheckedExperiment& experiment = *experiments[e];
    if (!names.insert(experiment.name).second) {
      throw std::invalid_argument("experiment '" + experiment.name + "' is declared by two files");
    }
    for (const lang::RunSpec& run : experiment.runs) {
      const int j = static_cast<int>(plan.jobs.size());
      runs_of[e].push_back(j);
      plan.jobs.push_back(
          {JobKind::kRun, run.name, static_cast<int>(e), &run, {}, {}, {RunFolder(out, run.name)}});
      const auto [first, inserted] = first_with_key.emplace(RunKey(run), j);
      if (!inserted) plan.jobs.back().same_as = first->second;
    }
  }
  std::vector<int> aggregates;
  for (size_t e = 0; e < experiments.size(); ++e) {
    const size_t first = plan.jobs.size();
    AddExperimentJobs(plan, static_cast<int>(e), runs_of[e]);
    for (size_t j = first; j < plan.jobs.size(); ++j) aggregates.push_back(static_cast<int>(j));
  }
  AddClaimsOfAll(plan, aggregates);
  Job index{JobKind::kIndex,
            "README.md",
            -1,
            nullptr,
            {},
            aggregates,
            {(fs::path(out) / "README.md").string()}};
  plan.jobs.push_back(std::move(index));
  return plan;
}

std::vector<int> ShardRunJobs(const BatchPlan& plan, int k, int n) {
  std::vector<int> selected, runs;
  for (int j : plan.RunJobs())
    if (plan.jobs[j].same_as < 0) runs.push_back(j);
  for (size_t p = 0; p < runs.size(); ++p)
    if (static_cast<int>(p % n) == k - 1) selected.push_back(runs[p]);
  return selected;
}

}  // namespace srl::runtime::batch
