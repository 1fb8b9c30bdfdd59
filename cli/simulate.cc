// `srl simulate FILE`: watch a world and its sensor under a simple policy.
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "runtime/core/errors.h"
#include "runtime/run/run_setup.h"
#include "runtime/run/simulate.h"
#include "runtime/run/simulate_tactile.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/pendulum.h"
#include "runtime/world/tactile.h"

namespace srl::cli {
namespace {

bool ParseNumberFlag(const ParsedFlags& flags, const std::string& name, double& out,
                     std::string* error) {
  const auto text = flags.Value(name);
  if (!text) return true;
  char* end = nullptr;
  out = std::strtod(text->c_str(), &end);
  if (text->empty() || *end != '\0') {
    *error = "--" + name + " needs a number, got '" + *text + "'";
    return false;
  }
  return true;
}

int SimulateTactileWorld(const Invocation& in, const ParsedFlags& flags,
                         const runtime::SimulateOptions& common, const LoadResult& loaded,
                         const runtime::TactilePlatform& world, const runtime::Sensor& sensor) {
  runtime::TactileSimulateOptions options;
  options.policy = common.policy;
  options.steps = flags.Value("steps") ? common.steps : options.steps;
  options.seed = common.seed;
  options.frequency_hz = common.frequency_hz;
  std::string error;
  if (!ParseNumberFlag(flags, "amplitude", options.amplitude, &error)) {
    in.err << "srl simulate: error: " << error << "\n";
    return kExitBadInput;
  }
  const auto* array = dynamic_cast<const runtime::TactileArray*>(&sensor);
  options.output_dir = flags.Value("out").value_or("simulate/" + loaded.experiment->name);
  try {
    const runtime::SimulateSummary summary = runtime::SimulateTactile(
        world.config(), array ? array->config() : runtime::TactileArrayConfig{}, options);
    in.err << "simulated " << summary.steps << " steps in " << summary.rollouts
           << " roll-out(s) (" << summary.resets << " reset(s)), reward per step "
           << summary.reward_per_step << "\n";
    for (const std::string& file : summary.files)
      if (file.find("/frames") == std::string::npos) in.out << file << "\n";
    in.out << options.output_dir << "/frames/ (" << summary.steps << " frames)\n";
  } catch (const runtime::NumericalError& e) {
    in.err << "srl simulate: error: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::invalid_argument& e) {
    in.err << "srl simulate: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

int RunSimulate(const Invocation& in, const ParsedFlags& flags) {
  std::string error;
  runtime::SimulateOptions options;
  if (auto policy = flags.Value("policy")) {
    const auto parsed = runtime::ParseSimulatePolicy(*policy);
    if (!parsed) {
      in.err << "srl simulate: error: unknown policy '" << *policy
             << "' (zero, constant, random, sine)\n";
      return kExitBadInput;
    }
    options.policy = *parsed;
  }
  for (const auto& [name, field] : {std::pair<const char*, int*>{"steps", &options.steps},
                                    {"upscale", &options.upscale}}) {
    if (auto text = flags.Value(name)) {
      const auto count = ParseCount(*text);
      if (!count || *count < 1 || *count > 1000000) {
        in.err << "srl simulate: error: --" << name << " needs a positive count, got '"
               << *text << "'\n";
        return kExitBadInput;
      }
      *field = static_cast<int>(*count);
    }
  }
  if (auto text = flags.Value("seed")) {
    const auto seed = ParseCount(*text);
    if (!seed) {
      in.err << "srl simulate: error: --seed needs a non-negative integer\n";
      return kExitBadInput;
    }
    options.seed = static_cast<uint64_t>(*seed);
  }
  if (!ParseNumberFlag(flags, "amplitude", options.amplitude_nm, &error) ||
      !ParseNumberFlag(flags, "frequency", options.frequency_hz, &error)) {
    in.err << "srl simulate: error: " << error << "\n";
    return kExitBadInput;
  }
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "simulate", &includes, in.err)) return kExitBadInput;
  lang::SourceSet sources;
  LoadResult loaded =
      LoadAndCompile(flags.positional[0], flags.Values("set"), includes, sources, in.err);
  if (!loaded.experiment) return kExitBadInput;
  // The world and sensor of the first run, built as `srl run` builds them: from the compiled
  // graph, by their kinds' factories. The pictures are those of the world's simulator.
  runtime::RunSetup setup;
  try {
    setup = runtime::BuildRunSetup(loaded.experiment->runs.front());
  } catch (const std::invalid_argument& e) {
    in.err << "srl simulate: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (const auto* tactile = dynamic_cast<const runtime::TactilePlatform*>(setup.world.get())) {
    return SimulateTactileWorld(in, flags, options, loaded, *tactile, *setup.sensor);
  }
  const auto* pendulum = dynamic_cast<const runtime::Pendulum*>(setup.world.get());
  if (pendulum == nullptr) {
    in.err << "srl simulate: error: world '" << setup.world->kind()
           << "' has no simulation pictures in this build\n";
    return kExitRunFailed;
  }
  options.output_dir = flags.Value("out").value_or("simulate/" + loaded.experiment->name);
  // A run that reads the true state is watched through the default camera.
  const auto* camera = dynamic_cast<const runtime::Camera*>(setup.sensor.get());
  const runtime::PendulumConfig& world_config = pendulum->config();
  const runtime::CameraConfig camera_config = camera ? camera->config() : runtime::CameraConfig{};
  try {
    const runtime::SimulateSummary summary =
        runtime::Simulate(world_config, camera_config, options);
    in.err << "simulated " << summary.steps << " steps in " << summary.rollouts
           << " roll-out(s) (" << summary.resets << " reset(s)), reward per step "
           << summary.reward_per_step << "\n";
    for (const std::string& file : summary.files)
      if (file.find("/frames") == std::string::npos) in.out << file << "\n";
    in.out << options.output_dir << "/frames/ and frames-native/ (" << summary.steps
           << " frames each)\n";
  } catch (const runtime::NumericalError& e) {
    in.err << "srl simulate: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace srl::cli
