// The blocks that are the language's own: experiment, evaluate, table, figure and variant.
// The component blocks (world, sensor, encoder, learner kinds) are declared by their config
// structs and installed by the runtime's catalog (runtime/kinds/catalog.h).
#include <numbers>
#include <stdexcept>

#include "lang/schema.h"

namespace srl::lang {
namespace {

// Small builder so that each key reads as one line: name, type/default, range, doc.
class Key {
 public:
  Key(std::string name, std::string doc) {
    field_.name = std::move(name);
    field_.doc = std::move(doc);
  }
  Key& Number(double default_si, Dimension dimension = Dimension::None(), std::string shown = "") {
    field_.type = ValueType::kNumber;
    field_.dimension = dimension;
    return Default(default_si, std::move(shown));
  }
  Key& Fraction(double default_value, std::string shown = "") {
    field_.type = ValueType::kNumber;
    field_.fraction = true;
    return Default(default_value, std::move(shown));
  }
  Key& Integer(int64_t default_value, Dimension dimension = Dimension::None()) {
    field_.type = ValueType::kInteger;
    field_.dimension = dimension;
    return Default(default_value, "");
  }
  Key& Bool(bool default_value) {
    field_.type = ValueType::kBool;
    return Default(default_value, "");
  }
  Key& Enum(std::vector<std::string> values) {  // the first value is the default
    field_.type = ValueType::kEnum;
    field_.enum_values = std::move(values);
    return Default(field_.enum_values.front(), "");
  }
  Key& String(std::string default_value) {
    field_.type = ValueType::kString;
    return Default(std::move(default_value), "");
  }
  Key& Ref(std::vector<std::string> targets) {  // required: no default
    field_.type = ValueType::kReference;
    field_.reference_targets = std::move(targets);
    return *this;
  }
  Key& OptionalRef(std::vector<std::string> targets) {
    Ref(std::move(targets));
    return Default(lang::Reference{}, "none");
  }
  Key& NumberList(std::vector<double> default_value) {
    field_.type = ValueType::kNumberList;
    return Default(std::move(default_value), "");
  }
  Key& IntegerList(std::vector<int64_t> default_value) {
    field_.type = ValueType::kIntegerList;
    return Default(std::move(default_value), "");
  }
  Key& Dims(std::vector<int64_t> default_value) {
    field_.type = ValueType::kDims;
    return Default(std::move(default_value), "");
  }
  Key& Min(double value, bool inclusive = true) {
    field_.min = value;
    field_.min_inclusive = inclusive;
    return *this;
  }
  Key& Max(double value, bool inclusive = true) {
    field_.max = value;
    field_.max_inclusive = inclusive;
    return *this;
  }
  Key& Positive() { return Min(0.0, false); }
  Key& NonNegative() { return Min(0.0); }
  Key& Unit() { return Min(0.0).Max(1.0); }  // a probability or fraction in [0, 1]
  Key& NoSweep() {
    field_.sweepable = false;
    return *this;
  }
  operator FieldSchema() const { return field_; }

 private:
  Key& Default(FieldValue::Storage value, std::string shown) {
    FieldValue v;
    v.type = field_.type;
    v.value = std::move(value);
    v.defaulted = true;
    field_.default_value = std::move(v);
    field_.default_text = std::move(shown);
    return *this;
  }
  FieldSchema field_;
};

std::vector<FieldSchema> ExperimentKeys() {
  return {
      Key("seeds", "number of independent runs (seeds) of every variant")
          .Integer(5)
          .Min(1)
          .Max(1000)
          .NoSweep(),
      Key("seed", "base seed; run k gets a seed derived from it and k")
          .Integer(1)
          .NonNegative()
          .NoSweep(),
      Key("iterations", "policy updates per run").Integer(20).Min(1).Max(1000),
      Key("description", "one line shown in tables and listings").String("").NoSweep(),
  };
}

std::vector<FieldSchema> EvaluateKeys() {
  return {
      Key("rollouts", "evaluation roll-outs after each update (never used for learning)")
          .Integer(100, Dimension::Rollouts())
          .Min(1),
      Key("seed", "fixed seed of the evaluation roll-outs").Integer(2016).NonNegative(),
      Key("policy", "headline policy: stochastic (with exploration) or mean (both are logged)")
          .Enum({"stochastic", "mean"}),
  };
}

std::vector<BlockSchema> LanguageBlocksBefore() {
  return {{"experiment", "", ExperimentKeys(),
           "The experiment: its name, seeds and number of policy updates. Exactly one per file."}};
}

std::vector<BlockSchema> LanguageBlocksAfter() {
  return {
      {"evaluate", "", EvaluateKeys(), "Evaluation of the policy after every update."},
      {"table",
       "",
       {Key("kind", "learning summary, or how often the final mean policy reaches the goal")
            .Enum({"summary", "goal"}),
        Key("metric", "summary tables: final value, area under the curve, or both")
            .Enum({"both", "final", "auc"}),
        Key("within", "goal tables: goal distance counted as reached")
            .Number(std::numbers::pi / 180.0, Dimension::Angle(), "1 deg")
            .Positive(),
        Key("min_steps", "goal tables: shorter roll-outs are not counted").Integer(10).Min(1),
        Key("title", "table caption").String(""),
        Key("paper", "what the paper reported for it").String("")},
       "A results table: one row per variant, mean and std over seeds."},
      {"figure",
       "",
       {Key("kind", "learning curves or a latent-space view").Enum({"curves", "latent"}),
        Key("title", "figure title").String(""),
        Key("latent_of", "the variant whose latent space is shown (kind latent)")
            .OptionalRef({"variant"}),
        Key("paper", "what the paper reported for it").String("")},
       "A figure of the experiment."},
      {"variant",
       "",
       {},
       "Overrides applied to a copy of the base experiment: dotted entries "
       "(`encoder.latent = 3`) and replacement or added blocks."},
  };
}

std::vector<BlockSchema>& Installed() {
  static std::vector<BlockSchema> schemas;
  return schemas;
}

}  // namespace

void InstallComponentSchemas(std::vector<BlockSchema> components) {
  std::vector<BlockSchema> schemas = LanguageBlocksBefore();
  for (BlockSchema& block : components) schemas.push_back(std::move(block));
  for (BlockSchema& block : LanguageBlocksAfter()) schemas.push_back(std::move(block));
  Installed() = std::move(schemas);
}

const std::vector<BlockSchema>& Schemas() {
  if (Installed().empty()) {
    throw std::logic_error(
        "the component schemas were not installed (runtime::InstallComponentKinds)");
  }
  return Installed();
}

}  // namespace srl::lang
