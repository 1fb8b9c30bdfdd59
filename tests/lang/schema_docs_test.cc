// The key reference in docs/language.md is generated from the schemas; the keys are the
// agreed list (runtime config structs read them by name).
#include <gtest/gtest.h>

#include <map>

#include "lang/schema.h"
#include "tests/lang/lang_test_util.h"

namespace srl::lang {
namespace {

const char kDoc[] = "docs/language.md";
const char kBegin[] = "<!-- BEGIN GENERATED REFERENCE -->\n";
const char kEnd[] = "<!-- END GENERATED REFERENCE -->";

TEST(SchemaDocsTest, LanguageReferenceMatchesTheSchemas) {
  std::string doc = testing::ReadFile(kDoc);
  const size_t begin = doc.find(kBegin);
  const size_t end = doc.find(kEnd);
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const size_t start = begin + std::string(kBegin).size();
  const std::string generated = SchemaReferenceMarkdown();
  if (testing::UpdateGolden()) {
    doc.replace(start, end - start, generated);
    testing::WriteFile(kDoc, doc);
    doc = testing::ReadFile(kDoc);
  }
  EXPECT_EQ(doc.substr(start, end - start), generated)
      << "run with SRL_UPDATE_GOLDEN=1 to regenerate docs/language.md";
}

TEST(SchemaDocsTest, ReferenceShowsUnitsDefaultsAndRanges) {
  const std::string md = SchemaReferenceMarkdown();
  EXPECT_NE(md.find("| `dt` | number | s | `50 ms` | > 0 s |"), std::string::npos);
  EXPECT_NE(md.find("| `input` | reference to a sensor |  | required |"), std::string::npos);
  EXPECT_NE(md.find("| `blur` | number | fraction or % | `20 %` | in (0, 1] |"), std::string::npos);
}

TEST(SchemaDocsTest, KeysAreTheAgreedList) {
  const std::vector<std::string> training = {
      "learning_rate", "epochs",       "batch_size",      "validation", "patience",
      "retrain",       "window",       "retrain_from",    "recency_weights", "shared"};
  auto with_training = [&](std::vector<std::string> keys) {
    keys.insert(keys.end(), training.begin(), training.end());
    return keys;
  };
  const std::map<std::string, std::vector<std::string>> expected = {
      {"experiment", {"seeds", "seed", "iterations", "description"}},
      {"world pendulum",
       {"length", "mass", "friction", "gravity", "max_torque", "dt", "control_noise",
        "clip_noisy_torque", "reset_probability", "max_steps", "start", "start_angle_std", "wrap", "angle_weight",
        "velocity_weight", "action_weight", "method", "rtol", "atol"}},
      {"world tactile",
       {"reset_probability", "control_window", "substep_rate", "max_increment", "initial_tilt",
        "fingertip_diameter", "preload", "pole_height", "spring", "damping", "joint_friction",
        "max_steps"}},
      {"sensor camera",
       {"sees", "resolution", "blur", "difference", "pixel_noise", "rod_length", "supersample",
        "renderer"}},
      {"sensor state", {"sees", "angle_kernel"}},
      {"sensor tactile_array", {"sees", "electrodes", "samples", "noise", "drift"}},
      {"encoder raw", {"input"}},
      {"encoder pca", {"input", "components"}},
      {"encoder dae", with_training({"input", "hidden", "latent", "corruption", "dynamics"})},
      {"encoder vae", with_training({"input", "hidden", "latent", "dynamics", "decoder_sigma"})},
      {"learner npreps",
       {"features", "epsilon", "initial_rollouts", "rollouts", "keep", "representers",
        "state_bandwidth", "state_kernel", "cv_representers", "cv_evaluations", "cv_search",
        "lambda_min", "lambda_max", "ridge",
        "hessian", "rff_features", "policy_fit", "initial_std", "noise_floor",
        "policy_target", "policy_weights", "policy_mean", "policy_prior", "policy",
        "policy_step", "warm_start"}},
      {"evaluate", {"rollouts", "seed", "policy"}},
      {"table", {"kind", "metric", "within", "min_steps", "title", "paper"}},
      {"figure", {"kind", "title", "latent_of", "diagnostics_of", "variants", "seeds", "paper"}},
      {"claim", {"paper", "better", "than", "metric", "after", "title"}},
      {"variant", {}},
  };
  std::map<std::string, std::vector<std::string>> actual;
  for (const BlockSchema& schema : Schemas()) actual[schema.Title()] = schema.FieldNames();
  EXPECT_EQ(actual, expected);
}

TEST(SchemaDocsTest, DefaultsHaveTheirFieldsTypeAndLieInRange) {
  for (const BlockSchema& schema : Schemas()) {
    for (const FieldSchema& field : schema.fields) {
      SCOPED_TRACE(schema.Title() + "." + field.name);
      // Required: references, and a claim's statement of the paper.
      if (field.required()) {
        EXPECT_TRUE(field.type == ValueType::kReference ||
                    field.type == ValueType::kReferenceList ||
                    (schema.keyword == "claim" && field.name == "paper"));
        continue;
      }
      EXPECT_EQ(field.default_value->type, field.type);
      EXPECT_TRUE(field.default_value->defaulted);
      double value = 0;
      if (field.type == ValueType::kNumber) value = std::get<double>(field.default_value->value);
      if (field.type == ValueType::kInteger) value = std::get<int64_t>(field.default_value->value);
      if (field.type != ValueType::kNumber && field.type != ValueType::kInteger) continue;
      if (field.DefaultText() == "none") continue;  // absent unless written (a claim's after)
      if (field.min) {
        EXPECT_TRUE(field.min_inclusive ? value >= *field.min : value > *field.min);
      }
      if (field.max) {
        EXPECT_TRUE(field.max_inclusive ? value <= *field.max : value < *field.max);
      }
    }
  }
}

}  // namespace
}  // namespace srl::lang
