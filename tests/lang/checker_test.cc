// The checker on in-memory files: values in SI, defaults, variants, overrides, diagnostics.
#include "lang/checker.h"

#include <gtest/gtest.h>

#include <deque>
#include <numbers>

#include "lang/parser.h"

namespace srl::lang {
namespace {

const char kBase[] = R"(experiment t { seeds = 2 }
world pendulum { }
sensor camera { sees = pendulum }
)";

class CheckerTest : public ::testing::Test {
 protected:
  // Parses `text` as "main.srl" (plus command-line overrides) and checks it.
  std::optional<CheckedExperiment> CheckText(const std::string& text,
                                             const std::vector<std::string>& overrides = {}) {
    std::vector<const ast::File*> files;
    files.push_back(Parse("main.srl", text));
    CheckInput input;
    input.files = files;
    for (const std::string& o : overrides) input.overrides.push_back(Parse("<command line>", o));
    return Check(input, sink_);
  }

  const ast::File* Parse(const std::string& name, const std::string& text) {
    const SourceFile& file = sources_.Add(SourceFile::FromString(name, text));
    std::optional<ast::File> tree = ParseFile(file, sink_);
    EXPECT_TRUE(tree.has_value()) << RenderAll(sink_);
    trees_.push_back(std::move(*tree));
    return &trees_.back();
  }

  std::vector<std::string> Messages() const {
    std::vector<std::string> messages;
    for (const Diagnostic& d : sink_.Sorted()) messages.push_back(d.message);
    return messages;
  }

  SourceSet sources_;
  DiagnosticSink sink_;
  std::deque<ast::File> trees_;
};

TEST_F(CheckerTest, QuantitiesArriveInSiUnits) {
  auto checked = CheckText(std::string(kBase) + R"(
pendulum.dt = 20 ms
pendulum.start_angle_std = 5 deg
camera.blur = 10 %
learner npreps { features = camera }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  const RunSpec& run = checked->runs.at(0);
  const ComponentSpec& world = run.Only("world");
  EXPECT_DOUBLE_EQ(world.Number("dt"), 0.02);
  EXPECT_DOUBLE_EQ(world.Number("start_angle_std"), 5 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(run.Find("camera")->Number("blur"), 0.1);
  EXPECT_FALSE(world.Field("dt").defaulted);
  EXPECT_TRUE(world.Field("length").defaulted);
}

TEST_F(CheckerTest, EveryFieldOfTheSchemaIsFilled) {
  auto checked = CheckText(std::string(kBase) + "learner npreps { features = camera }\n");
  ASSERT_TRUE(checked);
  for (const ComponentSpec& component : checked->runs.at(0).components) {
    const BlockSchema* schema = FindSchema(component.keyword, component.type);
    ASSERT_NE(schema, nullptr);
    EXPECT_EQ(component.fields.size(), schema->fields.size()) << component.name;
  }
  const RunSpec& run = checked->runs.at(0);
  EXPECT_DOUBLE_EQ(run.Only("world").Number("length"), 0.5);
  EXPECT_DOUBLE_EQ(run.Only("world").Number("dt"), 0.05);
  EXPECT_EQ(run.Find("camera")->Dims("resolution"), (std::vector<int64_t>{20, 20}));
  EXPECT_EQ(run.Only("learner").Integer("initial_rollouts"), 30);
  EXPECT_EQ(run.Only("learner").Reference("features"), "camera");
  EXPECT_EQ(run.Only("evaluate").Integer("seed"), 2016);
  EXPECT_EQ(run.iterations, 20);
}

TEST_F(CheckerTest, RunsHoldOnlyTheBlocksTheyUseInAFixedOrder) {
  auto checked = CheckText(std::string(kBase) + R"(
learner npreps { features = vae }
encoder vae { input = camera }
encoder pca { input = camera }
variant v { }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  std::vector<std::string> names;
  for (const ComponentSpec& c : checked->runs.at(0).components) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"pendulum", "camera", "vae", "npreps", "evaluate"}));
  ASSERT_EQ(sink_.diagnostics().size(), 1u);
  EXPECT_EQ(sink_.diagnostics()[0].message, "encoder 'pca' is not used by any run");
  EXPECT_EQ(sink_.diagnostics()[0].severity, Severity::kWarning);
}

TEST_F(CheckerTest, AccessorsThrowOnTheWrongType) {
  auto checked = CheckText(std::string(kBase) + "learner npreps { features = camera }\n");
  ASSERT_TRUE(checked);
  const ComponentSpec& world = checked->runs.at(0).Only("world");
  EXPECT_THROW(world.Integer("dt"), std::logic_error);
  EXPECT_THROW(world.Number("max_steps"), std::logic_error);
  EXPECT_THROW(world.Number("no_such_key"), std::logic_error);
  EXPECT_EQ(world.Symbol("start"), "hanging");
  EXPECT_THROW(checked->runs.at(0).Only("encoder"), std::logic_error);
}

TEST_F(CheckerTest, VariantOverridesByNameOrUniqueKeyword) {
  auto checked = CheckText(std::string(kBase) + R"(
encoder vae { input = camera   latent = 5 }
learner npreps { features = vae }
variant by_keyword { encoder.latent = 3 }
variant by_name { vae.latent = 4   experiment.iterations = 7 }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->runs.size(), 4u);
  EXPECT_EQ(checked->runs[0].Find("vae")->Integer("latent"), 3);
  EXPECT_EQ(checked->runs[2].Find("vae")->Integer("latent"), 4);
  EXPECT_EQ(checked->runs[0].iterations, 20);
  EXPECT_EQ(checked->runs[2].iterations, 7);
  EXPECT_EQ(checked->variants, (std::vector<std::string>{"by_keyword", "by_name"}));
}

TEST_F(CheckerTest, VariantBlocksReplaceByNameOrAdd) {
  auto checked = CheckText(std::string(kBase) + R"(
encoder features : vae { input = camera   latent = 5 }
learner npreps { features = features }
variant pca { encoder features : pca { input = camera   components = 4 } }
variant raw { encoder pixels : raw { input = camera }   npreps.features = pixels }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->runs.size(), 4u);
  EXPECT_EQ(checked->runs[0].Find("features")->type, "pca");
  EXPECT_EQ(checked->runs[0].Find("features")->Integer("components"), 4);
  EXPECT_EQ(checked->runs[2].Find("pixels")->type, "raw");
  EXPECT_EQ(checked->runs[2].Find("features"), nullptr);
}

TEST_F(CheckerTest, CommandLineOverridesWinOverVariants) {
  auto checked = CheckText(std::string(kBase) + R"(
encoder vae { input = camera }
learner npreps { features = vae }
variant v { vae.latent = 3 }
)",
                           {"vae.latent=8", "experiment.seeds=1"});
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->runs.size(), 1u);
  EXPECT_EQ(checked->runs[0].Find("vae")->Integer("latent"), 8);
}

TEST_F(CheckerTest, AnErrorSeenByEveryVariantIsReportedOnce) {
  auto checked = CheckText(std::string(kBase) + R"(
learner npreps { features = camra }
variant a { }
variant b { }
variant c { }
)");
  EXPECT_FALSE(checked);
  EXPECT_EQ(Messages(), (std::vector<std::string>{"no block named 'camra'"}));
}

TEST_F(CheckerTest, CanonicalConfigIgnoresKeyOrderAndExcludesTheSeed) {
  auto a = CheckText(
      "experiment t { seed = 1 }\nworld pendulum { dt = 20 ms  mass = 2 kg }\n"
      "sensor s : state { sees = pendulum }\nlearner npreps { features = s }\n");
  auto b = CheckText(
      "learner npreps { features = s }\nsensor s : state { sees = pendulum }\n"
      "world pendulum { mass = 2000 g  dt = 0.02 s }\nexperiment u { seed = 9 }\n");
  ASSERT_TRUE(a && b) << RenderAll(sink_);
  EXPECT_EQ(a->runs[0].canonical_config, b->runs[0].canonical_config);
  EXPECT_NE(a->runs[0].seed, b->runs[0].seed);
  EXPECT_NE(a->runs[0].canonical_config.find("  dt = 0.02\n"), std::string::npos);
  // The evaluation seed is configuration; the run's own seed is not.
  EXPECT_NE(a->runs[0].canonical_config.find("  seed = 2016\n"), std::string::npos);
  EXPECT_EQ(a->runs[0].canonical_config.find("seed = 1\n"), std::string::npos);
  EXPECT_EQ(a->runs[0].canonical_config.find("seeds"), std::string::npos);
}

TEST_F(CheckerTest, TablesAndFiguresAreChecked) {
  auto checked = CheckText(std::string(kBase) + R"(
encoder vae { input = camera   latent = 3 }
learner npreps { features = vae }
variant v3 { }
table results { metric = final   title = "Results" }
figure space { kind = latent   latent_of = v3 }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->tables.size(), 1u);
  EXPECT_EQ(checked->tables[0].Symbol("metric"), "final");
  EXPECT_EQ(checked->tables[0].Symbol("title"), "Results");
  ASSERT_EQ(checked->figures.size(), 1u);
  EXPECT_EQ(checked->figures[0].Reference("latent_of"), "v3");
}

TEST_F(CheckerTest, DiagnosticsFigureNamesAVariantAndItsSeeds) {
  auto checked = CheckText(std::string(kBase) + R"(
learner npreps { features = camera }
variant wide { npreps.epsilon = 1 }
figure all { kind = diagnostics   diagnostics_of = wide }
figure two { kind = diagnostics   diagnostics_of = wide   seeds = [1, 0] }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->figures.size(), 2u);
  EXPECT_EQ(checked->figures[0].Symbol("kind"), "diagnostics");
  EXPECT_EQ(checked->figures[0].Reference("diagnostics_of"), "wide");
  EXPECT_TRUE(checked->figures[0].IntegerList("seeds").empty());  // all seeds
  EXPECT_EQ(checked->figures[1].IntegerList("seeds"), (std::vector<int64_t>{1, 0}));
}

TEST_F(CheckerTest, DiagnosticsFigureSeedsAreCheckedAgainstTheFilesSeedCount) {
  const std::string text = std::string(kBase) + R"(
learner npreps { features = camera }
variant wide { npreps.epsilon = 1 }
figure f { kind = diagnostics   diagnostics_of = wide   seeds = [1] }
)";
  // A command line with fewer seeds (srl batch --quick) leaves seed 1 out of the figure.
  auto checked = CheckText(text, {"experiment.seeds=1"});
  ASSERT_TRUE(checked) << RenderAll(sink_);
  EXPECT_EQ(checked->runs.size(), 1u);
  // One with more does not make seed 2 a seed of the files.
  std::string more = text;
  more.replace(more.find("[1]"), 3, "[2]");
  EXPECT_FALSE(CheckText(more, {"experiment.seeds=3"}));
  EXPECT_EQ(
      Messages(),
      (std::vector<std::string>{"seed 2 is out of range: variant 'wide' has 2 seeds (0 to 1)"}));
}

TEST_F(CheckerTest, DiagnosticsFigureSeedsCannotBeSwept) {
  CheckText(std::string(kBase) + R"(
learner npreps { features = camera }
variant wide { npreps.epsilon = 1 }
figure f { kind = diagnostics   diagnostics_of = wide   seeds = [[0], [1]] }
figure g { kind = diagnostics   diagnostics_of = wide   seeds = [-1] }
)");
  EXPECT_EQ(Messages(), (std::vector<std::string>{"a figure cannot sweep 'seeds'",
                                                  "'seeds' must be >= 0, got -1"}));
}

TEST_F(CheckerTest, DiagnosticsComeSortedByPlace) {
  CheckText(R"(experiment t { seeds = 0 }
world pendulum { dt = 1 kg }
sensor camera { sees = pendulum   blur = 2 }
learner npreps { features = camera   epsilon = 0 }
)");
  EXPECT_EQ(Messages(), (std::vector<std::string>{
                            "'seeds' must be in [1, 1000], got 0",
                            "'dt' expects a time (s), not a mass (kg)",
                            "'blur' must be in (0, 1], got 2",
                            "'epsilon' must be > 0, got 0",
                        }));
}

TEST_F(CheckerTest, IncludedBlocksAreNotReportedUnused) {
  std::vector<const ast::File*> files = {
      Parse("lib.srl", "world pendulum { }\nsensor camera { sees = pendulum }\n"),
      Parse("main.srl",
            "experiment t { }\nsensor s : state { sees = pendulum }\n"
            "learner npreps { features = s }\n")};
  CheckInput input;
  input.files = files;
  EXPECT_TRUE(Check(input, sink_));
  EXPECT_TRUE(sink_.diagnostics().empty()) << RenderAll(sink_);
}

TEST_F(CheckerTest, CommandLineOverrideOfABlockSomeVariantsHave) {
  const std::string text = std::string(kBase) + R"(
encoder vae { input = camera }
learner npreps { features = vae }
variant vae { }
variant dae { encoder dae : dae { input = camera }   npreps.features = dae }
)";
  auto checked = CheckText(text, {"dae.latent=7"});
  ASSERT_TRUE(checked) << RenderAll(sink_);
  EXPECT_EQ(checked->runs.at(2).Find("dae")->Integer("latent"), 7);
  EXPECT_FALSE(CheckText(text, {"pca.latent=7"}));
  EXPECT_EQ(Messages(), (std::vector<std::string>{"no block named 'pca' to override"}));
}

TEST_F(CheckerTest, SweepOverAReference) {
  auto checked = CheckText(std::string(kBase) + R"(
encoder vae { input = camera }
encoder pca { input = camera }
learner npreps { features = [vae, pca] }
)");
  ASSERT_TRUE(checked) << RenderAll(sink_);
  ASSERT_EQ(checked->runs.size(), 4u);
  EXPECT_EQ(checked->runs[0].name, "t/features=vae/seed-0");
  EXPECT_NE(checked->runs[0].Find("vae"), nullptr);
  EXPECT_EQ(checked->runs[0].Find("pca"), nullptr);
  EXPECT_EQ(checked->runs[2].name, "t/features=pca/seed-0");
  EXPECT_NE(checked->runs[2].Find("pca"), nullptr);
  EXPECT_TRUE(sink_.diagnostics().empty()) << RenderAll(sink_);
}

}  // namespace
}  // namespace srl::lang
