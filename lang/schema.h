// Schemas of the experiment language: every block kind, its keys, their types, units,
// defaults and allowed ranges. schemas.cc defines the language's own blocks; the component
// blocks come from the runtime's catalog through InstallComponentSchemas.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lang/graph_spec.h"
#include "lang/units.h"

namespace srl::lang {

struct FieldSchema {
  std::string name;
  ValueType type = ValueType::kNumber;
  /// Unit dimension of a number, integer or number list; None for plain numbers. A count
  /// dimension (iterations, rollouts, steps) makes the unit optional.
  Dimension dimension;
  /// A dimensionless fraction: accepts `%` (`blur = 20 %` is 0.2).
  bool fraction = false;
  /// nullopt: the key is required (references have no default).
  std::optional<FieldValue> default_value;
  std::string default_text;        // the default as written in docs ("50 ms"); generated if empty
  std::optional<double> min, max;  // in SI; for lists and dims, per element
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::vector<std::string> enum_values;
  /// For references: "world", "world:tactile", "sensor", "encoder", "variant".
  std::vector<std::string> reference_targets;
  bool sweepable = true;  // false for seeds, seed and description
  /// false: at its default the key is left out of the run's configuration hash. For a key added
  /// after records exist whose default reproduces the behaviour from before it existed, so that
  /// adding it leaves those records fresh; any other value enters the hash as usual.
  bool hashed_at_default = true;
  std::string doc;

  bool required() const { return !default_value.has_value(); }
  /// "a time (s)", "an integer", "one of hanging, upright, uniform", ...
  std::string ExpectedText() const;
  /// "> 0", "in [0, 1]", ">= 1", or "" when unbounded; numbers in the preferred unit.
  std::string RangeText() const;
  /// The default in the written form, e.g. "50 ms", "[512]", "none".
  std::string DefaultText() const;
};

struct BlockSchema {
  std::string keyword;  // world, sensor, encoder, learner, experiment, evaluate, table, ...
  std::string type;     // pendulum, camera, vae, ...; empty for keyword-only blocks
  std::vector<FieldSchema> fields;
  std::string doc;
  /// Pairs (a, b) of number keys that must satisfy a < b, e.g. lambda_min < lambda_max.
  std::vector<std::pair<std::string, std::string>> ordered = {};

  const FieldSchema* Find(std::string_view key) const;
  std::vector<std::string> FieldNames() const;
  /// "world pendulum", "sensor camera", "experiment".
  std::string Title() const;
};

/// Every block kind and key of the language, in documentation order: experiment, the
/// installed component blocks, then evaluate, table, figure, claim, variant.
/// @throws std::logic_error before InstallComponentSchemas.
const std::vector<BlockSchema>& Schemas();
/// Installs the component blocks (world, sensor, encoder and learner kinds, in documentation
/// order), replacing an earlier installation; references from Schemas() become invalid.
/// runtime::InstallComponentKinds calls it with the catalog's blocks.
void InstallComponentSchemas(std::vector<BlockSchema> components);
/// The schema of `keyword` with `type` ("" for keyword-only blocks), or nullptr.
const BlockSchema* FindSchema(std::string_view keyword, std::string_view type,
                              const std::vector<BlockSchema>& schemas = Schemas());
/// Block keywords in documentation order: experiment, world, sensor, ..., variant.
std::vector<std::string> BlockKeywords(const std::vector<BlockSchema>& schemas = Schemas());
/// True if blocks of `keyword` have a type (world, sensor, encoder, learner).
bool KeywordHasType(std::string_view keyword, const std::vector<BlockSchema>& schemas = Schemas());
/// The types of `keyword` ("pendulum", "tactile" for world).
std::vector<std::string> TypesOf(std::string_view keyword,
                                 const std::vector<BlockSchema>& schemas = Schemas());

/// The Markdown reference of every block kind and key (the generated part of
/// docs/language.md).
std::string SchemaReferenceMarkdown(const std::vector<BlockSchema>& schemas = Schemas());

}  // namespace srl::lang
