// Expansion of variants, sweeps and seeds into runs, on the paper's experiment files and on
// test files.
#include <gtest/gtest.h>

#include <set>

#include "tests/lang/lang_test_util.h"

namespace srl::lang {
namespace {

using testing::RunFrontend;

std::vector<std::string> ExperimentFiles() {
  std::vector<std::string> files = testing::ListFiles("experiments", "", ".srl");
  for (const std::string& f : testing::ListFiles("experiments/tiny", "", ".srl")) {
    files.push_back(f);
  }
  return files;
}

TEST(ExpandTest, EveryExperimentFileChecksCleanly) {
  int experiments = 0;
  for (const std::string& path : ExperimentFiles()) {
    SCOPED_TRACE(path);
    if (!DeclaresExperiment(path)) {
      EXPECT_EQ(path, "experiments/base.srl");  // the one file that exists to be included
      continue;
    }
    ++experiments;
    testing::FrontendResult result = RunFrontend(path);
    EXPECT_EQ(result.diagnostics, "");
    ASSERT_TRUE(result.experiment.has_value());
    EXPECT_FALSE(result.experiment->runs.empty());
  }
  EXPECT_GE(experiments, 9);
}

TEST(ExpandTest, Fig4ExpandsIntoNineVariantsTimesTenSeeds) {
  testing::FrontendResult result = RunFrontend("experiments/fig4_encoders.srl");
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  const CheckedExperiment& fig4 = *result.experiment;
  const std::vector<std::string> variants = {"raw",      "pca5",     "dae10",
                                             "vae3",     "vae5",     "vae3_dyn",
                                             "vae5_dyn", "vae5_retrained", "vae5_dyn_retrained"};
  EXPECT_EQ(fig4.variants, variants);
  ASSERT_EQ(fig4.runs.size(), 90u);
  std::vector<std::string> expected_names;
  for (const std::string& v : variants) {
    for (int k = 0; k < 10; ++k)
      expected_names.push_back("fig4_encoders/" + v + "/seed-" + std::to_string(k));
  }
  std::vector<std::string> names;
  for (const RunSpec& run : fig4.runs) names.push_back(run.name);
  EXPECT_EQ(names, expected_names);
  EXPECT_EQ(fig4.runs[0].Only("learner").Reference("features"), "pixels");
  EXPECT_EQ(fig4.runs[0].Only("encoder").type, "raw");
  EXPECT_EQ(fig4.runs[10].Only("encoder").Integer("components"), 5);
  EXPECT_EQ(fig4.runs[20].Only("encoder").Integer("latent"), 10);
  EXPECT_DOUBLE_EQ(fig4.runs[20].Only("encoder").Number("corruption"), 0.2);
  EXPECT_EQ(fig4.runs[30].Only("encoder").Integer("latent"), 3);
  EXPECT_EQ(fig4.runs[50].Only("encoder").Symbol("dynamics"), "linear");
  EXPECT_EQ(fig4.runs[70].Only("encoder").Symbol("retrain"), "each_iteration");
  EXPECT_FALSE(fig4.runs[70].Only("encoder").Bool("shared"));
  EXPECT_EQ(fig4.runs[80].Only("encoder").Symbol("dynamics"), "linear");
  EXPECT_EQ(fig4.runs[80].Only("encoder").Symbol("retrain"), "each_iteration");
  EXPECT_EQ(fig4.runs[0].iterations, 20);
}

TEST(ExpandTest, SeedsDependOnTheSeedIndexOnly) {
  testing::FrontendResult result = RunFrontend("experiments/fig4_encoders.srl");
  ASSERT_TRUE(result.experiment.has_value());
  const std::vector<RunSpec>& runs = result.experiment->runs;
  std::set<uint64_t> distinct;
  for (int k = 0; k < 10; ++k) {
    distinct.insert(runs[k].seed);
    EXPECT_EQ(runs[k].seed_index, k);
    EXPECT_EQ(runs[k].seed, DeriveRunSeed(1, k));
    EXPECT_EQ(runs[k].seed, runs[10 + k].seed);  // the same streams in every variant
  }
  EXPECT_EQ(distinct.size(), 10u);
  // Same variant: one configuration; different variants: different configurations.
  EXPECT_EQ(runs[0].canonical_config, runs[9].canonical_config);
  EXPECT_NE(runs[0].canonical_config, runs[10].canonical_config);
}

TEST(ExpandTest, SweepsMultiplyInWrittenOrder) {
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/ok_sweeps_and_variants.srl");
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  const std::vector<RunSpec>& runs = result.experiment->runs;
  // learned: latent 2 x hidden 2 x epsilon 3 x 2 seeds; raw reads no encoder: 2 seeds.
  ASSERT_EQ(runs.size(), 26u);
  EXPECT_EQ(runs[0].name, "t/learned/latent=3/hidden=[512]/epsilon=0.25/seed-0");
  EXPECT_EQ(runs[1].name, "t/learned/latent=3/hidden=[512]/epsilon=0.25/seed-1");
  EXPECT_EQ(runs[2].name, "t/learned/latent=3/hidden=[512]/epsilon=0.5/seed-0");
  EXPECT_EQ(runs[6].name, "t/learned/latent=3/hidden=[256,64]/epsilon=0.25/seed-0");
  EXPECT_EQ(runs[12].name, "t/learned/latent=5/hidden=[512]/epsilon=0.25/seed-0");
  EXPECT_EQ(runs[24].name, "t/raw/seed-0");
  EXPECT_EQ(runs[6].sweep,
            (std::vector<std::string>{"latent=3", "hidden=[256,64]", "epsilon=0.25"}));
  EXPECT_EQ(runs[6].Find("vae")->IntegerList("hidden"), (std::vector<int64_t>{256, 64}));
  EXPECT_DOUBLE_EQ(runs[2].Only("learner").Number("epsilon"), 0.5);
  EXPECT_EQ(runs[24].Find("vae"), nullptr);
}

TEST(ExpandTest, SweepOfACommandLineOverride) {
  testing::FrontendResult result =
      RunFrontend("tests/lang/testdata/ok_minimal.srl", {"pendulum.dt=[20 ms, 50 ms]"});
  ASSERT_TRUE(result.experiment.has_value()) << result.diagnostics;
  ASSERT_EQ(result.experiment->runs.size(), 2u);
  EXPECT_EQ(result.experiment->runs[0].name, "t/dt=20ms/seed-0");
  EXPECT_DOUBLE_EQ(result.experiment->runs[1].Only("world").Number("dt"), 0.05);
}

TEST(ExpandTest, HugeExpansionsAreRejectedWithoutExpanding) {
  // 1000 seeds x 10^8 sweep points: an error, computed without building any run.
  std::vector<std::string> overrides = {"experiment.seeds=1000"};
  const char* keys[] = {"pendulum.angle_weight", "pendulum.velocity_weight",
                        "pendulum.action_weight", "pendulum.atol"};
  for (const char* key : keys) {
    overrides.push_back(std::string(key) +
                        "=[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, "
                        "16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, "
                        "29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, "
                        "42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, "
                        "55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, "
                        "68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, "
                        "81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, "
                        "94, 95, 96, 97, 98, 99, 100]");
  }
  testing::FrontendResult result = RunFrontend("tests/lang/testdata/ok_minimal.srl", overrides);
  EXPECT_FALSE(result.experiment.has_value());
  EXPECT_NE(result.diagnostics.find("expands into more than 10000000 runs; the limit is 10000"),
            std::string::npos)
      << result.diagnostics;
}

TEST(ExpandTest, HashHexHasSixteenDigits) {
  EXPECT_EQ(HashHex(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
  EXPECT_EQ(HashHex(1), "0000000000000001");
}

}  // namespace
}  // namespace srl::lang
