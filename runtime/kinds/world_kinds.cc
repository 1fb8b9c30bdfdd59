// world pendulum (CVODE) and world tactile (Bullet).
#include "runtime/kinds/kind_tables.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/pendulum.h"
#include "runtime/world/tactile.h"

namespace srl::runtime::kinds {
namespace {

// Estimated CPU seconds of one control step on one core (docs/batch.md, "Cost model").
constexpr double kPendulumStepS = 20e-6;  // CVODE step plus policy and bookkeeping
constexpr double kTactileStepS = 400e-6;  // Bullet control window with substeps

// A tactile world records as many contact samples per window as the sensor reading it needs.
TactileConfig TactileFor(const lang::ComponentSpec& world, const lang::ComponentSpec* sensor) {
  TactileConfig config = ReadConfig<TactileConfig>(world);
  if (sensor != nullptr && sensor->type == "tactile_array") {
    config = config.ForSensorSamples(ReadConfig<TactileArrayConfig>(*sensor).samples);
  }
  return config;
}

KindEntry Pendulum() {
  KindEntry e;
  e.keyword = "world";
  e.type = "pendulum";
  e.doc = "Simulated pendulum swing-up (the paper III-A), integrated by CVODE.";
  e.fields = FieldsOf<PendulumConfig>();
  e.world_ports = [](const lang::ComponentSpec&, const lang::ComponentSpec*) {
    return WorldPorts{runtime::Pendulum::kStateSize, runtime::Pendulum::kActionSize};
  };
  e.make_world = [](const lang::ComponentSpec& world,
                    const lang::ComponentSpec*) -> std::unique_ptr<Environment> {
    const PendulumConfig config = ReadConfig<PendulumConfig>(world);
    ThrowIfInvalid(world, config.Validate());
    return std::make_unique<runtime::Pendulum>(config);
  };
  e.step_seconds = [](const lang::ComponentSpec&) { return kPendulumStepS; };
  return e;
}

KindEntry Tactile() {
  KindEntry e;
  e.keyword = "world";
  e.type = "tactile";
  e.doc = "Simulated tactile pole-balancing platform (the paper III-A).";
  e.fields = FieldsOf<TactileConfig>();
  e.world_ports = [](const lang::ComponentSpec& world, const lang::ComponentSpec* sensor) {
    return WorldPorts{TactileFor(world, sensor).state_size(), TactilePlatform::kActionSize};
  };
  e.make_world = [](const lang::ComponentSpec& world,
                    const lang::ComponentSpec* sensor) -> std::unique_ptr<Environment> {
    const TactileConfig config = TactileFor(world, sensor);
    ThrowIfInvalid(world, config.Validate());
    return std::make_unique<TactilePlatform>(config);
  };
  e.step_seconds = [](const lang::ComponentSpec&) { return kTactileStepS; };
  return e;
}

}  // namespace

void AddWorldKinds(std::vector<KindEntry>& entries) {
  entries.push_back(Pendulum());
  entries.push_back(Tactile());
}

void ThrowIfInvalid(const lang::ComponentSpec& block, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string message = block.keyword + " '" + block.name + "': invalid configuration:";
  for (const std::string& p : problems) message += " " + p + ";";
  throw std::invalid_argument(message);
}

}  // namespace srl::runtime::kinds
