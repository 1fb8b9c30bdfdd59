#include "runtime/run/run_setup.h"

#include <stdexcept>

#include "runtime/core/random.h"
#include "runtime/run/spec_reader.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/state_sensor.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/pendulum.h"
#include "runtime/world/tactile.h"

namespace srl::runtime {
namespace {

[[noreturn]] void Unsupported(const lang::ComponentSpec& spec, const std::string& why) {
  throw std::invalid_argument(spec.keyword + " '" + spec.name + "': " + why);
}

void ThrowIfInvalid(const lang::ComponentSpec& spec, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string message = "invalid configuration:";
  for (const std::string& p : problems) message += " " + p + ";";
  Unsupported(spec, message);
}

std::unique_ptr<Environment> MakeWorld(const lang::ComponentSpec& spec,
                                       const lang::ComponentSpec* sensor) {
  if (spec.type == "tactile") {
    TactileConfig config = ReadConfig<TactileConfig>(spec);
    // Every reading of a tactile_array averages a whole group of contact samples.
    if (sensor != nullptr && sensor->type == "tactile_array") {
      config = config.ForSensorSamples(static_cast<int>(sensor->Integer("samples")));
    }
    ThrowIfInvalid(spec, config.Validate());
    return std::make_unique<TactilePlatform>(config);
  }
  if (spec.type != "pendulum") {
    Unsupported(spec, "world type '" + spec.type + "' has no simulator in this build yet");
  }
  const PendulumConfig config = ReadConfig<PendulumConfig>(spec);
  ThrowIfInvalid(spec, config.Validate());
  return std::make_unique<Pendulum>(config);
}

std::unique_ptr<Sensor> MakeSensor(const lang::ComponentSpec& spec, learn::FeatureLayout* layout,
                                   RunSetup* setup) {
  if (spec.type == "camera") {
    const CameraConfig config = ReadConfig<CameraConfig>(spec);
    ThrowIfInvalid(spec, config.Validate());
    setup->observation_image_rows = config.resolution_rows;
    setup->observation_image_cols = config.resolution_cols;
    const int pixels = config.resolution_rows * config.resolution_cols;
    // Raw images: one shared bandwidth per 400-pixel block (docs/algorithms.md 2.3).
    layout->block_sizes = config.difference ? std::vector<int>{pixels, pixels}
                                            : std::vector<int>{pixels};
    return std::make_unique<Camera>(config);
  }
  if (spec.type == "state") {
    // One bandwidth for (cos theta, sin theta) makes every Gaussian kernel on them
    // exp(-2 sin^2((theta - theta') / 2) / l^2): periodic in theta (docs/learner.md).
    if (spec.Symbol("angle_kernel") == "periodic") layout->block_sizes = {2, 1};
    return std::make_unique<StateSensor>();
  }
  if (spec.type == "tactile_array") {
    const TactileArrayConfig config = ReadConfig<TactileArrayConfig>(spec);
    ThrowIfInvalid(spec, config.Validate());
    layout->block_sizes = {config.samples * config.electrodes};  // one bandwidth for all
    setup->observation_image_rows = config.samples;  // a window: samples x electrodes
    setup->observation_image_cols = config.electrodes;
    return std::make_unique<TactileArray>(config);
  }
  Unsupported(spec, "sensor type '" + spec.type + "' has no implementation in this build yet");
}

EncoderSetup MakeEncoderSetup(const lang::ComponentSpec& spec, int input_size, int action_size,
                              uint64_t shared_seed) {
  EncoderSetup setup;
  encode::EncoderConfig& c = setup.config;
  c.kind = *encode::ParseEncoderKind(spec.type);
  c.input_size = input_size;
  c.action_size = action_size;
  if (spec.type == "pca") c.components = static_cast<int>(spec.Integer("components"));
  if (spec.type == "dae" || spec.type == "vae") {
    for (int64_t width : spec.IntegerList("hidden")) c.hidden.push_back(static_cast<int>(width));
    c.latent = static_cast<int>(spec.Integer("latent"));
    c.dynamics = *encode::ParseLatentDynamics(spec.Symbol("dynamics"));
    if (spec.type == "dae") c.corruption = spec.Number("corruption");
    if (spec.type == "vae") {
      c.decoder_sigma = *encode::ParseDecoderSigma(spec.Symbol("decoder_sigma"));
    }
    c.training.learning_rate = spec.Number("learning_rate");
    c.training.epochs = static_cast<int>(spec.Integer("epochs"));
    c.training.batch_size = static_cast<int>(spec.Integer("batch_size"));
    c.training.validation_fraction = spec.Number("validation");
    c.training.patience = static_cast<int>(spec.Integer("patience"));
    c.training.from_scratch = spec.Symbol("retrain_from") == "scratch";
    setup.schedule.schedule = *encode::ParseRetrainSchedule(spec.Symbol("retrain"));
    setup.schedule.window_iterations = static_cast<int>(spec.Integer("window"));
    setup.schedule.recency_weights = spec.NumberList("recency_weights");
    setup.shared = spec.Bool("shared");
  }
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    Unsupported(spec, e.what());
  }
  setup.shared_seed = shared_seed;
  return setup;
}

LoopSettings ReadLoopSettings(const lang::RunSpec& run) {
  const lang::ComponentSpec& learner = run.Only("learner");
  const lang::ComponentSpec& evaluate = run.Only("evaluate");
  LoopSettings loop;
  loop.iterations = run.iterations;
  loop.initial_rollouts = static_cast<int>(learner.Integer("initial_rollouts"));
  loop.rollouts_per_iteration = static_cast<int>(learner.Integer("rollouts"));
  loop.keep_iterations = static_cast<int>(learner.Integer("keep"));
  loop.eval_rollouts = static_cast<int>(evaluate.Integer("rollouts"));
  loop.eval_seed = static_cast<uint64_t>(evaluate.Integer("seed"));
  loop.headline_mean_policy = evaluate.Symbol("policy") == "mean";
  return loop;
}

}  // namespace

std::string ComponentCanonicalText(const lang::ComponentSpec& spec) {
  std::string text = spec.keyword + " " + spec.name + " : " + spec.type + "\n";
  for (const auto& [key, value] : spec.fields) text += key + " = " + value.CanonicalText() + "\n";
  return text;
}

RunSetup BuildRunSetup(const lang::RunSpec& run) {
  RunSetup setup;
  setup.name = run.name;
  setup.seed = run.seed;
  setup.loop = ReadLoopSettings(run);
  const lang::ComponentSpec& world_spec = run.Only("world");
  const lang::ComponentSpec& learner_spec = run.Only("learner");
  const lang::ComponentSpec* features = run.Find(learner_spec.Reference("features"));
  if (features == nullptr) Unsupported(learner_spec, "features block not found");
  const lang::ComponentSpec* sensor_spec = features;
  if (features->keyword == "encoder") sensor_spec = run.Find(features->Reference("input"));
  if (sensor_spec == nullptr) Unsupported(*features, "input block not found");

  setup.world = MakeWorld(world_spec, sensor_spec);
  setup.learner = ReadConfig<learn::NpRepsConfig>(learner_spec);
  ThrowIfInvalid(learner_spec, setup.learner.Validate());
  setup.sensor = MakeSensor(*sensor_spec, &setup.layout, &setup);
  if (features->keyword == "encoder" && features->type != "raw") {
    const uint64_t shared_seed =
        Fnv1a64(ComponentCanonicalText(world_spec) + ComponentCanonicalText(*sensor_spec) +
                ComponentCanonicalText(*features));
    setup.encoder = MakeEncoderSetup(*features, setup.sensor->observation_size(),
                                     setup.world->action_size(), shared_seed);
    setup.layout = {};  // latent features: one bandwidth per standardised dimension
  }
  return setup;
}

}  // namespace srl::runtime
