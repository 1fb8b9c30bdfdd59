#include "runtime/batch/dry_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "runtime/kinds/catalog.h"

namespace srl::runtime::batch {
namespace {

// Cost model constants (docs/batch.md, "Cost model"): rough figures of one core of the
// development machine; a world's and a sensor's cost per step are their kinds' (catalog).
// One NP-REPS update on a window of 1500 samples (docs/learner.md, "Measurements"); the
// dense linear algebra grows with the cube of the window.
constexpr double kUpdateAt1500S = 28.0;
constexpr double kEncoderMacS = 1e-9;  // one multiply-add of a training pass, forward + back

int64_t IntegerOr(const lang::ComponentSpec& block, const char* key, int64_t fallback) {
  const auto it = block.fields.find(key);
  if (it == block.fields.end()) return fallback;
  if (const auto* value = std::get_if<int64_t>(&it->second.value)) return *value;
  return fallback;
}

double NumberOr(const lang::ComponentSpec& block, const char* key, double fallback) {
  const auto it = block.fields.find(key);
  if (it == block.fields.end()) return fallback;
  if (const auto* value = std::get_if<double>(&it->second.value)) return *value;
  return fallback;
}

// CPU seconds of one control step: the world's and every sensor's, by their kinds.
double StepSeconds(const lang::RunSpec& run) {
  double seconds = 0.0;
  for (const lang::ComponentSpec& c : run.components) {
    if (c.keyword != "world" && c.keyword != "sensor") continue;
    seconds += KindOf(c).step_seconds(c);
  }
  return seconds;
}

// The length of one observation, the input of an encoder.
double ObservationSize(const lang::RunSpec& run) {
  double size = 0.0;
  for (const lang::ComponentSpec& c : run.components)
    if (c.keyword == "sensor") size += KindOf(c).observation_size(c);
  return size;
}

// Multiply-adds of training the encoders on one sample: epochs x input x hidden widths.
double EncoderMacsPerSample(const lang::RunSpec& run) {
  double macs = 0.0;
  for (const lang::ComponentSpec& c : run.components)
    if (c.keyword == "encoder") macs += KindOf(c).training_macs(c, ObservationSize(run));
  return macs;
}

std::string Approximate(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(text, sizeof(text), "~%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(text, sizeof(text), "~%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof(text), "~%lds", std::max(s, 1L));
  return text;
}

std::string StateText(const JobState& state) {
  std::string text = FreshnessName(state.freshness);
  if (!state.reason.empty()) text += " (" + state.reason + ")";
  return text;
}

}  // namespace

double ExpectedRolloutSteps(const lang::RunSpec& run) {
  const lang::ComponentSpec& world = run.Only("world");
  const double max_steps = static_cast<double>(world.Integer("max_steps"));
  const double p = NumberOr(world, "reset_probability", 0.0);
  if (p <= 0.0) return max_steps;
  return (1.0 - std::pow(1.0 - p, max_steps)) / p;
}

double SimulatedSteps(const lang::RunSpec& run) {
  const lang::ComponentSpec& learner = run.Only("learner");
  const double eval = 2.0 * static_cast<double>(run.Only("evaluate").Integer("rollouts"));
  const double initial = static_cast<double>(learner.Integer("initial_rollouts"));
  const double per_update = static_cast<double>(learner.Integer("rollouts"));
  return ExpectedRolloutSteps(run) * (initial + eval + run.iterations * (per_update + eval));
}

double EstimatedSeconds(const lang::RunSpec& run) {
  const lang::ComponentSpec& learner = run.Only("learner");
  const double step_s = StepSeconds(run);
  // Samples in the data window of an update: the kept iterations' roll-outs.
  const double window =
      ExpectedRolloutSteps(run) *
      static_cast<double>(std::max(learner.Integer("initial_rollouts"),
                                   learner.Integer("rollouts") * IntegerOr(learner, "keep", 1)));
  const double update_s = kUpdateAt1500S * std::pow(window / 1500.0, 3) +
                          window * EncoderMacsPerSample(run) * kEncoderMacS;
  return SimulatedSteps(run) * step_s + run.iterations * update_s;
}

std::string DryRunText(const BatchPlan& plan, const BatchOptions& options) {
  const std::vector<JobState> states = PredictStates(plan, options);
  std::ostringstream out;
  int to_execute = 0, runs_to_execute = 0, copies = 0;
  double total_s = 0.0;
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    const bool execute = WillExecute(plan, static_cast<int>(j), states, options);
    const int source = CopySource(plan, static_cast<int>(j), states, options);
    const bool selected = job.kind != JobKind::kRun || source >= 0 ||
                          std::find(options.selected_runs.begin(), options.selected_runs.end(),
                                    static_cast<int>(j)) != options.selected_runs.end();
    if (!selected || (job.kind != JobKind::kRun && !options.aggregate)) continue;
    out << (execute ? "* " : "  ") << JobKindName(job.kind) << " " << job.name << "  "
        << StateText(states[j]);
    if (source >= 0) {
      out << "  copy of " << plan.jobs[source].name;
      if (execute) ++copies;
    } else if (job.kind == JobKind::kRun) {
      const double cost = EstimatedSeconds(*job.run);
      out << "  " << Approximate(cost);
      if (execute) total_s += cost, ++runs_to_execute;
    }
    out << "\n";
    if (execute) ++to_execute;
  }
  out << to_execute << " of " << plan.jobs.size() << " jobs to execute (" << runs_to_execute
      << " runs, " << (runs_to_execute > 0 ? Approximate(total_s) : std::string("~0s"))
      << " of one core" << (copies > 0 ? "; " + std::to_string(copies) + " copied" : "")
      << ")\n";
  return out.str();
}

}  // namespace srl::runtime::batch
