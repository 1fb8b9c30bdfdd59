// The blocks that are the language's own: experiment, evaluate, table, figure, claim and
// variant.
// The component blocks (world, sensor, encoder, learner kinds) are declared by their config
// structs and installed by the runtime's catalog (runtime/kinds/catalog.h).
#include <numbers>
#include <stdexcept>

#include "lang/key_decl.h"
#include "lang/schema.h"

namespace srl::lang {
namespace {

// A key of the language's own blocks: its declaration (name, doc, unit, range) with its type
// and default, which component keys take from their config struct's members instead.
FieldSchema Typed(const KeyDecl& key, ValueType type, FieldValue::Storage default_value) {
  FieldSchema field = key.partial_schema();
  field.type = type;
  FieldValue v;
  v.type = type;
  v.value = std::move(default_value);
  v.defaulted = true;
  field.default_value = std::move(v);
  return field;
}
FieldSchema Integer(const KeyDecl& key, int64_t value) {
  return Typed(key, ValueType::kInteger, value);
}
FieldSchema Number(const KeyDecl& key, double value) {
  return Typed(key, ValueType::kNumber, value);
}
FieldSchema String(const KeyDecl& key, std::string value = "") {
  return Typed(key, ValueType::kString, std::move(value));
}
FieldSchema Enum(const KeyDecl& key, std::vector<std::string> values) {  // the first: default
  FieldSchema field = Typed(key, ValueType::kEnum, values.front());
  field.enum_values = std::move(values);
  return field;
}
FieldSchema OptionalRef(const KeyDecl& key, std::vector<std::string> targets) {
  FieldSchema field = Typed(key, ValueType::kReference, Reference{});
  field.reference_targets = std::move(targets);
  field.default_text = "none";
  return field;
}
FieldSchema Required(FieldSchema field) {
  field.default_value.reset();
  return field;
}
FieldSchema RequiredRef(const KeyDecl& key, std::vector<std::string> targets) {
  FieldSchema field = Required(Typed(key, ValueType::kReference, Reference{}));
  field.reference_targets = std::move(targets);
  return field;
}
FieldSchema RequiredRefList(const KeyDecl& key, std::vector<std::string> targets) {
  FieldSchema field = Required(Typed(key, ValueType::kReferenceList, std::vector<std::string>{}));
  field.reference_targets = std::move(targets);
  return field;
}
// A list of references that is empty unless written; docs show `absent_text` as its default.
FieldSchema OptionalRefList(const KeyDecl& key, std::vector<std::string> targets,
                            std::string absent_text) {
  FieldSchema field = Typed(key, ValueType::kReferenceList, std::vector<std::string>{});
  field.reference_targets = std::move(targets);
  field.default_text = std::move(absent_text);
  return field;
}
// An integer key that is absent unless written (docs show its default as "none").
FieldSchema OptionalInteger(const KeyDecl& key) {
  FieldSchema field = Typed(key, ValueType::kInteger, int64_t{0});
  field.default_text = "none";
  return field;
}
FieldSchema OptionalIntegerList(const KeyDecl& key, std::string absent_text) {
  FieldSchema field = Typed(key, ValueType::kIntegerList, std::vector<int64_t>{});
  field.default_text = std::move(absent_text);
  return field;
}

std::vector<FieldSchema> ExperimentKeys() {
  return {
      Integer(KeyDecl("seeds", "number of independent runs (seeds) of every variant")
                  .Min(1)
                  .Max(1000)
                  .NoSweep(),
              5),
      Integer(KeyDecl("seed", "base seed; run k gets a seed derived from it and k")
                  .NonNegative()
                  .NoSweep(),
              1),
      Integer(KeyDecl("iterations", "policy updates per run").Min(1).Max(1000), 20),
      String(KeyDecl("description", "one line shown in tables and listings").NoSweep()),
  };
}

std::vector<FieldSchema> EvaluateKeys() {
  return {
      Integer(
          KeyDecl("rollouts", "evaluation roll-outs after each update (never used for learning)")
              .In(Dimension::Rollouts())
              .Min(1),
          100),
      Integer(KeyDecl("seed", "fixed seed of the evaluation roll-outs").NonNegative(), 2016),
      Enum(KeyDecl("policy",
                   "headline policy: stochastic (with exploration) or mean (both are logged)"),
           {"stochastic", "mean"}),
  };
}

// A claim of the paper, tested on the experiment's runs (docs/batch.md, "Claims").
std::vector<FieldSchema> ClaimKeys() {
  return {
      Required(String(KeyDecl("paper", "the claim as the paper states it, with its section"))),
      RequiredRef(KeyDecl("better", "the variant the paper finds better"), {"variant"}),
      RequiredRefList(KeyDecl("than", "the variants it is found better than"), {"variant"}),
      Enum(KeyDecl("metric",
                   "compared per seed: the final evaluation, the area under the curve, or the "
                   "evaluation after `after` roll-outs"),
           {"final", "area", "after"}),
      OptionalInteger(KeyDecl("after", "metric after: the roll-outs at which the curves are read")
                          .In(Dimension::Rollouts())
                          .Min(1)),
      String(KeyDecl("title", "short name of the claim in claims.md")),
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
       {Enum(KeyDecl("kind",
                     "learning summary, or how often the final mean policy reaches the goal"),
             {"summary", "goal"}),
        Enum(KeyDecl("metric", "summary tables: final value, area under the curve, or both"),
             {"both", "final", "auc"}),
        Number(KeyDecl("within", "goal tables: goal distance counted as reached")
                   .In(Dimension::Angle())
                   .Shown("1 deg")
                   .Positive(),
               std::numbers::pi / 180.0),
        Integer(KeyDecl("min_steps", "goal tables: shorter roll-outs are not counted").Min(1), 10),
        String(KeyDecl("title", "table caption")),
        String(KeyDecl("paper", "what the paper reported for it"))},
       "A results table: one row per variant, mean and std over seeds."},
      {"figure",
       "",
       {Enum(KeyDecl("kind",
                     "learning curves, a latent-space view, or the exploration diagnostics of "
                     "one variant's seeds"),
             {"curves", "latent", "diagnostics"}),
        String(KeyDecl("title", "figure title")),
        OptionalRef(KeyDecl("latent_of", "the variant whose latent space is shown (kind latent)"),
                    {"variant"}),
        OptionalRef(
            KeyDecl("diagnostics_of",
                    "the variant whose runs are shown (kind diagnostics; without variants, the "
                    "experiment's runs)"),
            {"variant"}),
        OptionalRefList(KeyDecl("variants",
                                "the variants drawn, in this order (kind curves; at most 3, so "
                                "that a panel has at most 6 series)"),
                        {"variant"}, "all"),
        OptionalIntegerList(
            KeyDecl("seeds", "the seed indices shown, counted from 0 (kind diagnostics)")
                .NonNegative(),
            "all"),
        String(KeyDecl("paper", "what the paper reported for it"))},
       "A figure of the experiment."},
      {"claim", "", ClaimKeys(),
       "A claim of the paper that the experiment tests: per seed, the difference of `metric` "
       "between `better` and each variant of `than`, with a paired t-test and a Wilcoxon "
       "signed-rank test."},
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
