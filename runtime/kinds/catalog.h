// The component catalog: every kind of world, sensor, encoder and learner, one entry each,
// with its keyword and type, its language keys (declared by its config struct), the sizes of
// its ports (computed by the component) and the factory that builds it from a checked block.
// The language's schemas of these blocks, the graph compiler and the run all read this one
// table; adding a kind is adding an entry (docs/catalog.md).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lang/graph_spec.h"
#include "lang/schema.h"
#include "runtime/core/component.h"
#include "runtime/encode/encoder.h"
#include "runtime/encode/schedule.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/npreps.h"

namespace srl::runtime {

/// An encoder as the run needs it: its settings, when it is retrained, and whether the seeds of
/// an experiment share it.
struct EncoderSetup {
  encode::EncoderConfig config;
  encode::ScheduleConfig schedule;
  /// Trained once on exploration data that depends only on the encoder's configuration, so
  /// every seed of an experiment gets the same encoder (as the paper shared one per type).
  bool shared = true;
  /// Seed of the shared training data and initial weights (a hash of world, sensor, encoder).
  uint64_t shared_seed = 0;
};

/// A sensor as the run needs it.
struct SensorParts {
  std::unique_ptr<Sensor> sensor;
  /// Bandwidth groups of its output when the learner reads it directly (raw images: image and
  /// difference; the true state with a periodic angle kernel: (cos, sin) and thetadot).
  learn::FeatureLayout layout;
  /// The image at the start of each observation (rows x cols), 0 x 0 when it is not one.
  int image_rows = 0, image_cols = 0;
};

struct WorldPorts {
  int state = 0;
  int action = 0;
};

/// One kind of component. Only the members of its keyword are set.
struct KindEntry {
  std::string keyword;  // world, sensor, encoder, learner
  std::string type;     // pendulum, tactile, camera, state, tactile_array, raw, pca, ...
  std::string doc;      // one line for docs/language.md
  /// The language keys, references (sees, input, features) first; see FieldsOf.
  std::vector<lang::FieldSchema> fields;
  /// Number keys (a, b) with a < b.
  std::vector<std::pair<std::string, std::string>> ordered;

  // world: ports (given the sensor that reads it, which may set its samples), the simulator,
  // and the estimated CPU seconds of one control step (srl batch --dry-run).
  std::function<WorldPorts(const lang::ComponentSpec& world, const lang::ComponentSpec* sensor)>
      world_ports;
  std::function<std::unique_ptr<Environment>(const lang::ComponentSpec& world,
                                             const lang::ComponentSpec* sensor)>
      make_world;

  // sensor: the world type it reads, its observation size, the sensor itself.
  std::string world_type;
  std::function<int(const lang::ComponentSpec& sensor)> observation_size;
  std::function<SensorParts(const lang::ComponentSpec& sensor)> make_sensor;

  // encoder: the key that sets its output size ("" when it is its input's), that size, and its
  // settings (nullopt: the learner reads the sensor's output unchanged).
  std::string size_key;
  std::function<int(const lang::ComponentSpec& encoder, int observation)> feature_size;
  std::function<std::optional<EncoderSetup>(const lang::ComponentSpec& encoder, int input_size,
                                            int action_size)>
      make_encoder;

  // learner
  std::function<learn::NpRepsConfig(const lang::ComponentSpec& learner)> make_learner;

  // world and sensor: estimated CPU seconds per control step (srl batch --dry-run).
  std::function<double(const lang::ComponentSpec& block)> step_seconds;
  // encoder: estimated multiply-adds of training on one sample (srl batch --dry-run).
  std::function<double(const lang::ComponentSpec& encoder, double input_size)> training_macs;

  /// The block's schema for the language.
  lang::BlockSchema Schema() const;
};

/// Every kind, in documentation order.
const std::vector<KindEntry>& Catalog();
/// The entry of `keyword` `type`, or nullptr.
const KindEntry* FindKind(const std::string& keyword, const std::string& type);
/// The entry of a checked block; @throws std::logic_error when the catalog has none (the
/// checker accepts only kinds it has).
const KindEntry& KindOf(const lang::ComponentSpec& block);

/// Hands the catalog's block schemas to the language (lang::InstallComponentSchemas). Every
/// program that checks experiment files calls it first; calling it again is harmless.
void InstallComponentKinds();

/// Adds `entry` to the catalog and installs the schemas again. For tests of the catalog
/// itself (a test-only kind); RemoveKind takes it out.
void AddKind(KindEntry entry);
void RemoveKind(const std::string& keyword, const std::string& type);

/// A reference key (sees, input, features): required, to blocks of `targets`.
lang::FieldSchema ReferenceKey(std::string name, std::string doc, std::vector<std::string> targets);

}  // namespace srl::runtime
