// `srl simulate FILE`: watch a world and its camera under a simple policy.
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "runtime/core/errors.h"
#include "runtime/run/simulate.h"
#include "runtime/run/simulate_tactile.h"
#include "runtime/kinds/field_visitors.h"
#include "runtime/sense/camera_config.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/pendulum_config.h"
#include "runtime/world/tactile_config.h"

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
                         const lang::RunSpec& run) {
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
  const lang::ComponentSpec* sensor = nullptr;
  for (const lang::ComponentSpec& c : run.components)
    if (c.keyword == "sensor" && c.type == "tactile_array") sensor = &c;
  options.output_dir = flags.Value("out").value_or("simulate/" + loaded.experiment->name);
  try {
    const runtime::SimulateSummary summary = runtime::SimulateTactile(
        runtime::kinds::ReadConfig<runtime::TactileConfig>(run.Only("world")),
        sensor ? runtime::kinds::ReadConfig<runtime::TactileArrayConfig>(*sensor)
               : runtime::TactileArrayConfig{},
        options);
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
  const lang::RunSpec& run = loaded.experiment->runs.front();
  const lang::ComponentSpec& world = run.Only("world");
  const lang::ComponentSpec* camera = nullptr;
  for (const lang::ComponentSpec& c : run.components)
    if (c.keyword == "sensor" && c.type == "camera") camera = &c;
  if (world.type == "tactile") return SimulateTactileWorld(in, flags, options, loaded, run);
  if (world.type != "pendulum") {
    in.err << "srl simulate: error: world type '" << world.type
           << "' cannot be simulated by this build yet\n";
    return kExitRunFailed;
  }
  options.output_dir = flags.Value("out").value_or("simulate/" + loaded.experiment->name);
  const runtime::PendulumConfig world_config = runtime::kinds::ReadConfig<runtime::PendulumConfig>(world);
  const runtime::CameraConfig camera_config =
      camera ? runtime::kinds::ReadConfig<runtime::CameraConfig>(*camera) : runtime::CameraConfig{};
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
