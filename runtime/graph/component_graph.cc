#include "runtime/graph/component_graph.h"

#include <string>

#include "runtime/kinds/catalog.h"

namespace srl::runtime {
namespace {

class GraphBuilder {
 public:
  GraphBuilder(const lang::RunSpec& run, lang::DiagnosticSink& sink) : run_(run), sink_(sink) {
    graph_.run_name = run.name;
    graph_.seed = run.seed;
    graph_.iterations = run.iterations;
  }

  std::optional<ComponentGraph> Build() {
    const lang::ComponentSpec& world = run_.Only("world");
    const lang::ComponentSpec& learner = run_.Only("learner");
    const int world_index = AddWorld(world);
    if (world_index < 0) return std::nullopt;
    const int features = AddFeatureChain(learner.Reference("features"));
    if (features < 0 || sink_.error_count() > errors_before_) return std::nullopt;
    const int action = graph_.nodes[world_index].inputs[0].size;
    const int learner_index = AddNode(learner, {{"features", features}, {"reward", 1}},
                                      {{"action", action}, {"policy", features}});
    Connect(ChainEnd(), "features", learner_index, "features", features);
    Connect(world_index, "reward", learner_index, "reward", 1);
    Connect(learner_index, "action", world_index, "action", action);
    if (const lang::ComponentSpec* evaluate = FindKeyword("evaluate")) {
      const int eval_index = AddNode(*evaluate, {{"policy", features}}, {});
      Connect(learner_index, "policy", eval_index, "policy", features);
    }
    return graph_;
  }

 private:
  int AddNode(const lang::ComponentSpec& spec, std::vector<Port> inputs,
              std::vector<Port> outputs) {
    graph_.nodes.push_back({spec.name, spec.keyword, spec.type, std::move(inputs),
                            std::move(outputs), spec.range, spec});
    return static_cast<int>(graph_.nodes.size()) - 1;
  }

  void Connect(int from, const std::string& from_port, int to, const std::string& to_port,
               int size) {
    graph_.edges.push_back({from, from_port, to, to_port, size});
  }

  const lang::ComponentSpec* FindKeyword(const std::string& keyword) const {
    for (const lang::ComponentSpec& c : run_.components)
      if (c.keyword == keyword) return &c;
    return nullptr;
  }

  // The sensor the learner's features come from, directly or through an encoder.
  const lang::ComponentSpec* FeatureSensor() const {
    const lang::ComponentSpec* features = run_.Find(run_.Only("learner").Reference("features"));
    if (features != nullptr && features->keyword == "encoder") {
      features = run_.Find(features->Reference("input"));
    }
    return features != nullptr && features->keyword == "sensor" ? features : nullptr;
  }

  int AddWorld(const lang::ComponentSpec& world) {
    const KindEntry* kind = FindKind(world.keyword, world.type);
    if (kind == nullptr || !kind->world_ports) {
      sink_.Error(world.range, "world type '" + world.type + "' has no simulator");
      return -1;
    }
    world_ports_ = kind->world_ports(world, FeatureSensor());
    return AddNode(world, {{"action", world_ports_.action}},
                   {{"state", world_ports_.state}, {"reward", 1}});
  }

  // Adds the sensor (and encoder) that produce the learner's features; returns their size.
  int AddFeatureChain(const std::string& name) {
    const lang::ComponentSpec* spec = run_.Find(name);
    if (spec == nullptr) {
      sink_.Error(run_.Only("learner").Field("features").range,
                  "features '" + name + "' are not defined in run '" + run_.name + "'");
      return -1;
    }
    if (spec->keyword == "sensor") return AddSensor(*spec);
    const lang::ComponentSpec* input = run_.Find(spec->Reference("input"));
    if (input == nullptr || input->keyword != "sensor") {
      sink_.Error(spec->Field("input").range, "encoder input must be a sensor");
      return -1;
    }
    const int observation = AddSensor(*input);
    if (observation < 0) return -1;
    const int sensor_index = chain_end_;
    const int features = EncoderOutputSize(*spec, *input, observation);
    if (features < 0) return -1;
    chain_end_ = AddNode(*spec, {{"observation", observation}}, {{"features", features}});
    Connect(sensor_index, "observation", chain_end_, "observation", observation);
    return features;
  }

  int AddSensor(const lang::ComponentSpec& sensor) {
    const int size = SensorOutputSize(sensor);
    if (size < 0) return -1;
    chain_end_ = AddNode(sensor, {{"state", world_ports_.state}},
                         {{"observation", size}, {"features", size}});
    Connect(0, "state", chain_end_, "state", world_ports_.state);
    return size;
  }

  int SensorOutputSize(const lang::ComponentSpec& sensor) {
    const std::string& world_name = sensor.Reference("sees");
    const lang::ComponentSpec& world = run_.Only("world");
    if (world_name != world.name) {
      sink_.Error(sensor.Field("sees").range, "sensor '" + sensor.name + "' sees '" + world_name +
                                                  "', but the run's world is '" + world.name + "'");
      return -1;
    }
    const KindEntry& kind = KindOf(sensor);
    if (world.type != kind.world_type) {
      lang::Diagnostic& d = sink_.Error(sensor.Field("sees").range,
                                        "sensor '" + sensor.name + "' (" + sensor.type +
                                            ") needs a " + kind.world_type + " world, but world '" +
                                            world.name + "' is a " + world.type + " world");
      d.notes.push_back({world.range, "world '" + world.name + "' is defined here"});
      return -1;
    }
    return kind.observation_size(sensor);
  }

  int EncoderOutputSize(const lang::ComponentSpec& encoder, const lang::ComponentSpec& input,
                        int observation) {
    const KindEntry& kind = KindOf(encoder);
    const int size = kind.feature_size(encoder, observation);
    if (size > observation) {
      lang::Diagnostic& d = sink_.Error(
          encoder.Field(kind.size_key).range,
          "encoder '" + encoder.name + "' output 'features' (size " + std::to_string(size) +
              ") is larger than its input: " + "sensor '" + input.name +
              "' output 'observation' (size " + std::to_string(observation) + ")");
      d.notes.push_back({input.range, "sensor '" + input.name + "' is defined here"});
      return -1;
    }
    return size;
  }

  int ChainEnd() const { return chain_end_; }

  const lang::RunSpec& run_;
  lang::DiagnosticSink& sink_;
  const int errors_before_ = sink_.error_count();
  ComponentGraph graph_;
  WorldPorts world_ports_;
  int chain_end_ = -1;
};

}  // namespace

int ComponentGraph::Find(const std::string& name) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

const GraphNode* ComponentGraph::FindKeyword(const std::string& keyword) const {
  for (const GraphNode& node : nodes)
    if (node.keyword == keyword) return &node;
  return nullptr;
}

int ComponentGraph::OutputSize(const std::string& name, const std::string& port) const {
  const int index = Find(name);
  if (index < 0) return -1;
  for (const Port& p : nodes[index].outputs)
    if (p.name == port) return p.size;
  return -1;
}

std::optional<ComponentGraph> CompileGraph(const lang::RunSpec& run, lang::DiagnosticSink& sink) {
  return GraphBuilder(run, sink).Build();
}

}  // namespace srl::runtime
