// One run assembled from its checked specification: the world, the sensor the learner reads
// (through an encoder or directly), the learner's settings and the loop's schedule.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "lang/graph_spec.h"
#include "runtime/core/component.h"
#include "runtime/graph/component_graph.h"
#include "runtime/kinds/catalog.h"
#include "runtime/learn/npreps.h"

namespace srl::runtime {

/// The iteration loop of docs/algorithms.md 6 and the evaluation of 7.
struct LoopSettings {
  int iterations = 20;
  int initial_rollouts = 30;
  int rollouts_per_iteration = 10;
  int keep_iterations = 3;  // the window holds keep_iterations * rollouts_per_iteration
  int eval_rollouts = 100;
  uint64_t eval_seed = 2016;
  bool headline_mean_policy = false;  // evaluate.policy = mean

  int window_rollouts() const { return keep_iterations * rollouts_per_iteration; }
};

struct RunSetup {
  /// The compiled graph the components were built from (what `srl graph` draws).
  ComponentGraph graph;
  std::string name;
  uint64_t seed = 0;
  LoopSettings loop;
  std::unique_ptr<Environment> world;
  std::unique_ptr<Sensor> sensor;
  /// nullopt: the learner reads the sensor's output (raw features).
  std::optional<EncoderSetup> encoder;
  learn::NpRepsConfig learner;
  /// Bandwidth groups of the learner's features (raw camera images: image and difference).
  learn::FeatureLayout layout;
  /// The image at the start of each observation (camera: rows x cols of the current frame),
  /// 0 x 0 when observations are not images.
  int observation_image_rows = 0, observation_image_cols = 0;
};

/// Builds the components of a compiled graph, each by its kind's factory (the catalog).
/// @throws std::invalid_argument when a configuration is invalid for its component (the
///         message names block and reason).
RunSetup BuildRunSetup(const ComponentGraph& graph);
/// Compiles `run` (CompileGraph, as `srl check` does) and builds it.
/// @throws std::invalid_argument with the compiler's diagnostics when the graph does not
///         compile, or as above.
RunSetup BuildRunSetup(const lang::RunSpec& run);

/// Canonical text of one component's resolved fields (`key = value` lines, sorted by key).
std::string ComponentCanonicalText(const lang::ComponentSpec& spec);

}  // namespace srl::runtime
