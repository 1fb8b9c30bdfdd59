// The front end: includes, command-line overrides, listings, files that only get included.
#include "lang/frontend.h"

#include <gtest/gtest.h>

#include "tests/lang/lang_test_util.h"

namespace srl::lang {
namespace {

using testing::RunFrontend;

TEST(FrontendTest, FileIncludedTwiceIsReadOnce) {
  // Both sides of the diamond include the world; reading it twice would duplicate it.
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/ok_include_diamond.srl");
  EXPECT_EQ(result.diagnostics, "");
  ASSERT_TRUE(result.experiment.has_value());
  EXPECT_EQ(result.experiment->runs.at(0).Only("evaluate").Integer("rollouts"), 10);
}

TEST(FrontendTest, IncludesResolveRelativeToTheIncludingFile) {
  testing::FrontendResult result = RunFrontend("experiments/tiny/vae.srl");
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  const ComponentSpec* camera = result.experiment->runs.at(0).Find("camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(camera->Dims("resolution"), (std::vector<int64_t>{8, 8}));  // top-level override
  EXPECT_EQ(camera->range.file->name(), "experiments/base.srl");
}

TEST(FrontendTest, IncludeCycleIsNamed) {
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/fail_include_cycle.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(
      result.diagnostics.find(
          "error: include cycle: tests/lang/testdata/fail_include_cycle.srl -> "
          "tests/lang/testdata/inc_cycle_b.srl -> tests/lang/testdata/fail_include_cycle.srl"),
      std::string::npos)
      << result.diagnostics;
}

TEST(FrontendTest, MissingMainFileIsAnError) {
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/no_such_file.srl");
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_TRUE(result.has_errors);
  EXPECT_NE(result.diagnostics.find("no such file or directory"), std::string::npos);
}

TEST(FrontendTest, OverrideErrorsPointIntoTheCommandLine) {
  testing::FrontendResult result =
      RunFrontend("tests/lang/testdata/ok_minimal.srl", {"npreps.epsilon=0.5 m"});
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_EQ(result.diagnostics,
            "<command line>:1:20: error: 'epsilon' is a plain number and takes no unit\n"
            "  npreps.epsilon=0.5 m\n"
            "                     ^\n");
}

TEST(FrontendTest, OverrideSyntaxErrorsAreReported) {
  testing::FrontendResult result =
      RunFrontend("tests/lang/testdata/ok_minimal.srl", {"npreps.epsilon="});
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_EQ(result.diagnostics.rfind("<command line>:1:", 0), 0u) << result.diagnostics;
}

TEST(FrontendTest, OverrideMustBeAnEntry) {
  testing::FrontendResult result =
      RunFrontend("tests/lang/testdata/ok_minimal.srl", {"evaluate { rollouts = 3 }"});
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(result.diagnostics.find("error: an override is written 'block.key=value'"),
            std::string::npos)
      << result.diagnostics;
}

TEST(FrontendTest, RunListHasOneLinePerRun) {
  testing::FrontendResult result =
      RunFrontend("tests/lang/testdata/ok_minimal.srl", {"experiment.seeds=2"});
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  EXPECT_EQ(RenderRunList(*result.experiment), "t/seed-0 " + std::to_string(DeriveRunSeed(1, 0)) +
                                                   "\n" + "t/seed-1 " +
                                                   std::to_string(DeriveRunSeed(1, 1)) + "\n");
}

TEST(FrontendTest, RunConfigShowsNameSeedAndHash) {
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/ok_minimal.srl");
  ASSERT_TRUE(result.experiment.has_value());
  const RunSpec& run = result.experiment->runs.at(0);
  const std::string text = RenderRunConfig(run);
  EXPECT_EQ(text, "# run t/seed-0\n# seed " + std::to_string(run.seed) + "\n# config " +
                      HashHex(Fnv1a64(run.canonical_config)) + "\n" + run.canonical_config);
  EXPECT_NE(text.find("world pendulum : pendulum\n  action_weight = 0.001\n"), std::string::npos);
}

TEST(FrontendTest, BaseFileDeclaresNoExperiment) {
  EXPECT_FALSE(DeclaresExperiment("experiments/base.srl"));
  EXPECT_TRUE(DeclaresExperiment("experiments/pendulum.srl"));
  EXPECT_FALSE(DeclaresExperiment("experiments/no_such_file.srl"));
}

}  // namespace
}  // namespace srl::lang
