#include "runtime/batch/shard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "runtime/batch/dry_run.h"
#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

Environment Variables(const std::map<std::string, std::string>& variables) {
  return [variables](const char* name) -> const char* {
    const auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  };
}

std::string ShardText(const std::optional<Shard>& shard) {
  return shard ? std::to_string(shard->index) + "/" + std::to_string(shard->count) : "none";
}

TEST(ShardTest, ParsesKOfN) {
  std::string error;
  EXPECT_EQ(ShardText(ParseShard("2/3", &error)), "2/3");
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/2x", ""}) {
    EXPECT_FALSE(ParseShard(bad, &error)) << bad;
  }
  EXPECT_EQ(error, "--shard expects K/N with 1 <= K <= N, or auto; got ''");
}

TEST(ShardTest, SlurmArrayTaskFromCountOrMinMax) {
  std::string error;
  EXPECT_EQ(ShardText(ShardFromEnvironment(Variables({{"SLURM_ARRAY_TASK_ID", "3"},
                                                      {"SLURM_ARRAY_TASK_COUNT", "4"},
                                                      {"SLURM_ARRAY_TASK_MIN", "1"}}),
                                           &error)),
            "3/4");
  // --array=0-5: ids from 0.
  EXPECT_EQ(ShardText(ShardFromEnvironment(Variables({{"SLURM_ARRAY_TASK_ID", "0"},
                                                      {"SLURM_ARRAY_TASK_MIN", "0"},
                                                      {"SLURM_ARRAY_TASK_MAX", "5"}}),
                                           &error)),
            "1/6");
  EXPECT_FALSE(ShardFromEnvironment(Variables({{"SLURM_ARRAY_TASK_ID", "3"}}), &error));
}

TEST(ShardTest, MpiRanksFromOpenMpiOrPmi) {
  std::string error;
  EXPECT_EQ(ShardText(ShardFromEnvironment(
                Variables({{"OMPI_COMM_WORLD_RANK", "0"}, {"OMPI_COMM_WORLD_SIZE", "2"}}), &error)),
            "1/2");
  EXPECT_EQ(
      ShardText(ShardFromEnvironment(Variables({{"PMI_RANK", "4"}, {"PMI_SIZE", "5"}}), &error)),
      "5/5");
  EXPECT_FALSE(ShardFromEnvironment(Variables({{"PMI_RANK", "5"}, {"PMI_SIZE", "5"}}), &error));
  EXPECT_EQ(error, "PMI_RANK/PMI_SIZE gives shard 6 of 5");
  EXPECT_FALSE(ShardFromEnvironment(Variables({}), &error));
}

TEST(ShardTest, SlurmScriptSubmitsAnArrayAndADependentAggregation) {
  const std::string script =
      SlurmScript({"/opt/srl/bin/srl", "experiments/ --out results", "results", 12});
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=1-12\n"), std::string::npos);
  EXPECT_NE(script.find("sbatch --parsable --dependency=afterany:\"${array_job}\""),
            std::string::npos);
  // A preempted task is requeued (resuming its runs) and appends to its log.
  EXPECT_NE(script.find("#SBATCH --requeue\n#SBATCH --open-mode=append\n"), std::string::npos);
  EXPECT_NE(script.find("exec \"$SRL\" batch experiments/ --out results --shard auto --quiet\n"),
            std::string::npos);
  EXPECT_NE(script.find("SRL=\"${SRL:-/opt/srl/bin/srl}\""), std::string::npos);
}

class CostTest : public testing::ScratchTest {};

TEST_F(CostTest, SimulatedStepsCountTrainingAndEvaluationRollouts) {
  const auto& e = Load("a.srl", testing::TwoVariantExperiment("c", 1));
  // Roll-outs of at most 20 steps that end with probability p after each step.
  const double p = e.runs[0].Only("world").Number("reset_probability");
  const double length = (1.0 - std::pow(1.0 - p, 20)) / p;
  EXPECT_NEAR(ExpectedRolloutSteps(e.runs[0]), length, 1e-12);
  // Variant a: 4 initial + 2 x 3 evaluation + 2 updates x (2 + 2 x 3) roll-outs.
  EXPECT_NEAR(SimulatedSteps(e.runs[0]), length * (4 + 6 + 2 * (2 + 6)), 1e-9);
  EXPECT_NEAR(SimulatedSteps(e.runs[1]), length * (4 + 6 + 2 * (3 + 6)), 1e-9);
  EXPECT_GT(EstimatedSeconds(e.runs[1]), EstimatedSeconds(e.runs[0]));
}

}  // namespace
}  // namespace srl::runtime::batch
