// A checked run compiled into its graph of components with typed ports of known sizes:
// world -> sensor -> encoder -> learner -> action back to the world, plus evaluation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/graph_spec.h"

namespace srl::runtime {

struct Port {
  std::string name;  // "state", "observation", "features", "action", "reward", "policy"
  int size = 0;      // number of values carried per step
};

struct GraphNode {
  std::string name;     // the block name, e.g. "camera"
  std::string keyword;  // "world", "sensor", "encoder", "learner", "evaluate"
  std::string type;     // "pendulum", "camera", "vae", ...
  std::vector<Port> inputs;
  std::vector<Port> outputs;
  lang::SourceRange range;
  /// The checked block the node was compiled from: what the run builds the component from.
  lang::ComponentSpec spec;
};

struct GraphEdge {
  int from = 0;  // node index
  std::string from_port;
  int to = 0;
  std::string to_port;
  int size = 0;
};

struct ComponentGraph {
  std::string run_name;
  uint64_t seed = 0;    // of the run
  int iterations = 0;   // policy updates of the run
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;

  /// Index of the node named `name`, or -1.
  int Find(const std::string& name) const;
  /// The first node of `keyword`, or nullptr.
  const GraphNode* FindKeyword(const std::string& keyword) const;
  /// Size of the named output port of node `name`; -1 when absent.
  int OutputSize(const std::string& name, const std::string& port) const;
};

/// Builds the graph of one run from the component catalog (runtime/kinds/catalog.h): each
/// block's ports are the sizes its kind computes. Size mismatches (e.g. a PCA with more components than its
/// input has values, a camera watching a world it cannot render) are diagnostics naming both
/// ends; returns nullopt when any was reported.
std::optional<ComponentGraph> CompileGraph(const lang::RunSpec& run, lang::DiagnosticSink& sink);

/// Graphviz DOT, one record-shaped node per component with its ports and sizes.
std::string GraphToDot(const ComponentGraph& graph);

}  // namespace srl::runtime
