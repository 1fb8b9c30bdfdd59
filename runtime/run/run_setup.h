// One run assembled from its checked specification: the world, the sensor the learner reads
// (through an encoder or directly), the learner's settings and the loop's schedule.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "lang/graph_spec.h"
#include "runtime/core/component.h"
#include "runtime/encode/encoder.h"
#include "runtime/encode/schedule.h"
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

struct EncoderSetup {
  encode::EncoderConfig config;
  encode::ScheduleConfig schedule;
  /// Trained once on exploration data that depends only on the encoder's configuration, so
  /// every seed of an experiment gets the same encoder (as the paper shared one per type).
  bool shared = true;
  /// Seed of the shared training data and initial weights (a hash of world, sensor, encoder).
  uint64_t shared_seed = 0;
};

struct RunSetup {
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

/// Builds the components of `run`.
/// @throws std::invalid_argument when a configuration is invalid for its component or the
///         component has no implementation in this build (message names block and reason).
RunSetup BuildRunSetup(const lang::RunSpec& run);

/// Canonical text of one component's resolved fields (`key = value` lines, sorted by key).
std::string ComponentCanonicalText(const lang::ComponentSpec& spec);

}  // namespace srl::runtime
