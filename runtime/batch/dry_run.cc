#include "runtime/batch/dry_run.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace srl::runtime::batch {
namespace {

// Cost model constants, seconds (rough figures of one core of the development machine;
// docs/batch.md lists them).
constexpr double kPendulumStepS = 20e-6;   // CVODE step plus policy and bookkeeping
constexpr double kTactileStepS = 400e-6;   // Bullet control window with substeps
constexpr double kRenderedPixelS = 4e-9;   // drawing, blurring and resizing one pixel
constexpr double kKernelPairS = 30e-9;     // kernel entries, embedding and dual per pair
constexpr double kEncoderMacS = 2e-9;      // one multiply-add of a training pass

int64_t IntegerOr(const lang::ComponentSpec& block, const char* key, int64_t fallback) {
  const auto it = block.fields.find(key);
  if (it == block.fields.end()) return fallback;
  if (const auto* value = std::get_if<int64_t>(&it->second.value)) return *value;
  return fallback;
}

// Pixels the camera draws per observation (resolution x supersample squared), 0 without one.
double RenderedPixels(const lang::RunSpec& run) {
  double pixels = 0.0;
  for (const lang::ComponentSpec& c : run.components) {
    if (c.keyword != "sensor" || c.type != "camera") continue;
    const std::vector<int64_t>& dims = c.Dims("resolution");
    const double supersample = static_cast<double>(IntegerOr(c, "supersample", 1));
    double size = supersample * supersample;
    for (int64_t d : dims) size *= static_cast<double>(d);
    pixels += size;
  }
  return pixels;
}

// Inputs x weights of the encoders' first layers: a stand-in for one sample's training cost.
double EncoderMacsPerSample(const lang::RunSpec& run, double observation_size) {
  double macs = 0.0;
  for (const lang::ComponentSpec& c : run.components) {
    if (c.keyword != "encoder" || c.fields.find("epochs") == c.fields.end()) continue;
    double width = 0.0;
    if (c.fields.count("hidden"))
      for (int64_t h : c.IntegerList("hidden")) width += static_cast<double>(h);
    macs += static_cast<double>(c.Integer("epochs")) * observation_size * std::max(width, 1.0);
  }
  return macs;
}

std::string Approximate(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(text, sizeof(text), "~%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(text, sizeof(text), "~%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof(text), "~%lds", std::max(s, 1L));
  return text;
}

std::string StateText(const JobState& state) {
  std::string text = FreshnessName(state.freshness);
  if (!state.reason.empty()) text += " (" + state.reason + ")";
  return text;
}

}  // namespace

double SimulatedSteps(const lang::RunSpec& run) {
  const lang::ComponentSpec& learner = run.Only("learner");
  const double max_steps = static_cast<double>(run.Only("world").Integer("max_steps"));
  const double eval = 2.0 * static_cast<double>(run.Only("evaluate").Integer("rollouts"));
  const double initial = static_cast<double>(learner.Integer("initial_rollouts"));
  const double per_update = static_cast<double>(learner.Integer("rollouts"));
  return max_steps * (initial + eval + run.iterations * (per_update + eval));
}

double EstimatedSeconds(const lang::RunSpec& run) {
  const lang::ComponentSpec& learner = run.Only("learner");
  const bool tactile = run.Only("world").type == "tactile";
  const double pixels = RenderedPixels(run);
  const double step_s = (tactile ? kTactileStepS : kPendulumStepS) + pixels * kRenderedPixelS;
  const double max_steps = static_cast<double>(run.Only("world").Integer("max_steps"));
  // Samples in the data window of an update: the kept iterations' roll-outs, at most
  // max_steps each (episodes end earlier when the world resets, so this is an upper bound).
  const double window = max_steps * std::max<double>(
      static_cast<double>(learner.Integer("initial_rollouts")),
      static_cast<double>(learner.Integer("rollouts") * IntegerOr(learner, "keep", 1)));
  const double observation = pixels > 0 ? pixels : 1.0;
  const double update_s = window * window * kKernelPairS +
                          window * EncoderMacsPerSample(run, observation) * kEncoderMacS;
  return SimulatedSteps(run) * step_s + run.iterations * update_s;
}

std::string DryRunText(const BatchPlan& plan, const BatchOptions& options) {
  const std::vector<JobState> states = PredictStates(plan, options);
  std::ostringstream out;
  int to_execute = 0, runs_to_execute = 0;
  double total_s = 0.0;
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    const bool execute = WillExecute(plan, static_cast<int>(j), states[j], options);
    const bool selected = job.kind != JobKind::kRun ||
                          std::find(options.selected_runs.begin(), options.selected_runs.end(),
                                    static_cast<int>(j)) != options.selected_runs.end();
    if (!selected || (job.kind != JobKind::kRun && !options.aggregate)) continue;
    out << (execute ? "* " : "  ") << JobKindName(job.kind) << " " << job.name << "  "
        << StateText(states[j]);
    if (job.kind == JobKind::kRun) {
      const double cost = EstimatedSeconds(*job.run);
      out << "  " << Approximate(cost);
      if (execute) total_s += cost, ++runs_to_execute;
    }
    out << "\n";
    if (execute) ++to_execute;
  }
  out << to_execute << " of " << plan.jobs.size() << " jobs to execute (" << runs_to_execute
      << " runs, " << (runs_to_execute > 0 ? Approximate(total_s) : std::string("~0s"))
      << " of one core)\n";
  return out.str();
}

}  // namespace srl::runtime::batch
