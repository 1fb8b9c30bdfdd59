// The checked experiment: what the language hands to the runtime. Plain data only (no parser
// types); every value is typed, in SI units, with defaults filled and sweeps expanded.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "lang/hash.h"
#include "lang/source.h"

namespace srl::lang {

/// The type of a field, as declared by its schema.
enum class ValueType {
  kNumber,         // double, SI units
  kInteger,        // int64_t
  kBool,           // bool
  kEnum,           // std::string, one of the schema's values
  kString,         // std::string
  kReference,      // Reference, the name of another block
  kNumberList,     // std::vector<double>
  kIntegerList,    // std::vector<int64_t>, e.g. hidden layer sizes
  kDims,           // std::vector<int64_t>, e.g. `20 x 20`
  kReferenceList,  // std::vector<std::string>, names of blocks (a claim's `than`)
};
/// "number", "integer", "bool", "enum", "string", "reference", "number list", ...
const char* ValueTypeName(ValueType type);

/// The name of a block referenced by a field (`input = camera`); empty when unset.
struct Reference {
  std::string name;
  bool operator==(const Reference&) const = default;
};

struct FieldValue {
  using Storage = std::variant<double, int64_t, bool, std::string, Reference, std::vector<double>,
                               std::vector<int64_t>, std::vector<std::string>>;
  ValueType type = ValueType::kNumber;
  Storage value;
  /// Where the value was written (invalid when defaulted); points into the SourceSet the
  /// experiment was loaded with, so it is valid only while that set lives.
  SourceRange range;
  bool defaulted = false;  // true when the schema's default was used

  /// Canonical text: shortest round-trip numbers in SI, `[1, 2]` lists, `20x20` dims,
  /// quoted strings, bare enum values and reference names.
  std::string CanonicalText() const;
  bool operator==(const FieldValue& other) const {
    return type == other.type && value == other.value;
  }
};

/// One configured block: a world, sensor, encoder, learner, evaluate, table, figure or claim.
/// `fields` holds EVERY field of the block's schema (defaults filled), keyed by name.
/// Accessors throw std::logic_error if the key is missing or holds another type.
struct ComponentSpec {
  std::string keyword;  // "world", "sensor", "encoder", "learner", "evaluate", ...
  std::string type;     // "pendulum", "camera", "vae", ...; empty for evaluate/table/figure
  std::string name;     // block name ("camera", "vae"); the keyword for evaluate
  std::map<std::string, FieldValue> fields;
  SourceRange range;  // the block that defined it (invalid for a defaulted evaluate)

  const FieldValue& Field(std::string_view key) const;
  double Number(std::string_view key) const;
  int64_t Integer(std::string_view key) const;
  bool Bool(std::string_view key) const;
  /// An enum value or a string.
  const std::string& Symbol(std::string_view key) const;
  /// The referenced block's name.
  const std::string& Reference(std::string_view key) const;
  const std::vector<double>& NumberList(std::string_view key) const;
  /// An integer list (`hidden = [512]`).
  const std::vector<int64_t>& IntegerList(std::string_view key) const;
  const std::vector<int64_t>& Dims(std::string_view key) const;
  /// The names of a reference list (`than = [raw, pca5]`).
  const std::vector<std::string>& ReferenceList(std::string_view key) const;
};

/// One concrete run: a variant, one point of its sweeps, one seed.
struct RunSpec {
  /// `<experiment>[/<variant>][/<key>=<value>...]/seed-<k>`, stable across invocations.
  std::string name;
  std::string experiment;
  std::string variant;             // empty when the experiment has no variants
  std::vector<std::string> sweep;  // "latent=3", in sweep order
  int seed_index = 0;              // k, from 0
  uint64_t seed = 0;               // DeriveRunSeed(experiment seed, k)
  int iterations = 0;              // policy updates
  /// The world, sensors, encoders, learner and evaluate used by the run, in that order
  /// (blocks of one keyword sorted by name); blocks the run does not use are left out.
  std::vector<ComponentSpec> components;
  /// Order-independent rendering of every resolved value except the seed; hash it with
  /// Fnv1a64 for caching. Identical configurations give identical text.
  std::string canonical_config;

  /// The component with this block name, or nullptr.
  const ComponentSpec* Find(std::string_view name) const;
  /// The one component of `keyword` ("world", "learner", "evaluate"); throws
  /// std::logic_error if there is not exactly one.
  const ComponentSpec& Only(std::string_view keyword) const;
};

struct CheckedExperiment {
  std::string name;
  std::string file;  // path of the main file, as given
  std::string description;
  std::vector<std::string> variants;  // in order of definition; empty without variants
  std::vector<RunSpec> runs;          // variant order, then sweep points, then seeds
  std::vector<ComponentSpec> tables;
  std::vector<ComponentSpec> figures;
  /// `claim` blocks: fields paper, better, than, metric, after, title.
  std::vector<ComponentSpec> claims;
};

/// 16 lower-case hex digits (of Fnv1a64, lang/hash.h).
std::string HashHex(uint64_t hash);
/// The seed of run k: SplitMix64 of the experiment seed mixed with k.
uint64_t DeriveRunSeed(uint64_t experiment_seed, int k);

}  // namespace srl::lang
