#include "runtime/batch/dry_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "runtime/kinds/catalog.h"
#include "runtime/report/manifest.h"

namespace srl::runtime::batch {
namespace {

// Cost model constants (docs/batch.md, "Cost model"): rough figures of one core of the
// development machine; a world's and a sensor's cost per step are their kinds' (catalog).
// One NP-REPS update on a window of 1500 samples; the dense linear algebra grows with the
// cube of the window. Calibrated on the records of results/: a run on raw images (1500
// samples a window) takes a median 147 s for 20 updates and 16,000 simulated steps.
constexpr double kUpdateAt1500S = 5.0;
// One multiply-add of an encoder's training pass, forward and back: the VAE 5 retrained at
// each update takes about 100 s more than the one trained once (results/runs/fig4_encoders).
constexpr double kEncoderMacS = 8e-11;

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

// Whether an encoder of the run is trained again at every update.
bool Retrained(const lang::RunSpec& run) {
  for (const lang::ComponentSpec& c : run.components) {
    if (c.keyword != "encoder") continue;
    const auto it = c.fields.find("retrain");
    if (it == c.fields.end()) continue;
    if (const auto* schedule = std::get_if<std::string>(&it->second.value)) {
      if (*schedule != "once") return true;  // each_iteration, all_data
    }
  }
  return false;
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

// The wall seconds of the completed runs of each configuration (its canonical text), from
// their manifests, copies left out: once some seeds of a configuration have run, they
// estimate the others better than the model does.
std::map<std::string, std::vector<double>> RecordedSeconds(const BatchPlan& plan,
                                                           const std::vector<JobState>& states) {
  std::map<std::string, std::vector<double>> recorded;
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    if (job.kind != JobKind::kRun || states[j].freshness != Freshness::kFresh) continue;
    std::ifstream in(std::filesystem::path(job.outputs.front()) / "manifest.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string error;
    const std::optional<Manifest> manifest = ParseManifestJson(text, &error);
    if (!manifest || !manifest->copied_from.empty() || manifest->wall_seconds <= 0) continue;
    recorded[job.run->canonical_config].push_back(manifest->wall_seconds);
  }
  return recorded;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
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
  // An encoder is trained once on the initial roll-outs, and again at each update only when
  // it is retrained.
  const double encoder_s = window * EncoderMacsPerSample(run) * kEncoderMacS;
  const double trainings = Retrained(run) ? run.iterations + 1.0 : 1.0;
  return SimulatedSteps(run) * step_s +
         run.iterations * kUpdateAt1500S * std::pow(window / 1500.0, 3) + trainings * encoder_s;
}

std::string DryRunText(const BatchPlan& plan, const BatchOptions& options) {
  const std::vector<JobState> states = PredictStates(plan, options);
  std::ostringstream out;
  int to_execute = 0, runs_to_execute = 0, copies = 0;
  double total_s = 0.0;
  const std::map<std::string, std::vector<double>> recorded = RecordedSeconds(plan, states);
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
      const auto measured = recorded.find(job.run->canonical_config);
      const double cost =
          measured == recorded.end() ? EstimatedSeconds(*job.run) : Median(measured->second);
      out << "  " << Approximate(cost);
      if (measured != recorded.end()) {
        const size_t n = measured->second.size();
        out << " (median of " << n << " recorded run" << (n == 1 ? "" : "s") << ")";
      }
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
