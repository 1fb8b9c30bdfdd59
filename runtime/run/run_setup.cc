#include "runtime/run/run_setup.h"

#include <stdexcept>

#include "runtime/core/random.h"

namespace srl::runtime {
namespace {

LoopSettings ReadLoopSettings(const ComponentGraph& graph, const learn::NpRepsConfig& learner,
                              const lang::ComponentSpec& evaluate) {
  LoopSettings loop;
  loop.iterations = graph.iterations;
  loop.initial_rollouts = learner.initial_rollouts;
  loop.rollouts_per_iteration = learner.rollouts;
  loop.keep_iterations = learner.keep;
  loop.eval_rollouts = static_cast<int>(evaluate.Integer("rollouts"));
  loop.eval_seed = static_cast<uint64_t>(evaluate.Integer("seed"));
  loop.headline_mean_policy = evaluate.Symbol("policy") == "mean";
  return loop;
}

const GraphNode& Node(const ComponentGraph& graph, const std::string& keyword) {
  const GraphNode* node = graph.FindKeyword(keyword);
  if (node == nullptr) {
    throw std::invalid_argument("run '" + graph.run_name + "' has no " + keyword);
  }
  return *node;
}

}  // namespace

std::string ComponentCanonicalText(const lang::ComponentSpec& spec) {
  std::string text = spec.keyword + " " + spec.name + " : " + spec.type + "\n";
  for (const auto& [key, value] : spec.fields) text += key + " = " + value.CanonicalText() + "\n";
  return text;
}

RunSetup BuildRunSetup(const ComponentGraph& graph) {
  RunSetup setup;
  setup.graph = graph;
  setup.name = graph.run_name;
  setup.seed = graph.seed;
  const lang::ComponentSpec& world = Node(graph, "world").spec;
  const lang::ComponentSpec& sensor = Node(graph, "sensor").spec;
  const lang::ComponentSpec& learner = Node(graph, "learner").spec;
  const GraphNode* encoder = graph.FindKeyword("encoder");

  setup.world = KindOf(world).make_world(world, &sensor);
  setup.learner = KindOf(learner).make_learner(learner);
  setup.loop = ReadLoopSettings(graph, setup.learner, Node(graph, "evaluate").spec);
  SensorParts sensor_parts = KindOf(sensor).make_sensor(sensor);
  setup.sensor = std::move(sensor_parts.sensor);
  setup.layout = sensor_parts.layout;
  setup.observation_image_rows = sensor_parts.image_rows;
  setup.observation_image_cols = sensor_parts.image_cols;
  if (encoder != nullptr) {
    setup.encoder = KindOf(encoder->spec)
                        .make_encoder(encoder->spec, setup.sensor->observation_size(),
                                      setup.world->action_size());
    if (setup.encoder) {
      setup.encoder->shared_seed =
          Fnv1a64(ComponentCanonicalText(world) + ComponentCanonicalText(sensor) +
                  ComponentCanonicalText(encoder->spec));
      setup.layout = {};  // latent features: one bandwidth per standardised dimension
    }
  }
  return setup;
}

RunSetup BuildRunSetup(const lang::RunSpec& run) {
  lang::DiagnosticSink sink;
  const std::optional<ComponentGraph> graph = CompileGraph(run, sink);
  if (!graph) {
    std::string message = "run '" + run.name + "' does not compile:";
    for (const lang::Diagnostic& d : sink.diagnostics()) message += " " + d.message + ";";
    throw std::invalid_argument(message);
  }
  return BuildRunSetup(*graph);
}

}  // namespace srl::runtime
