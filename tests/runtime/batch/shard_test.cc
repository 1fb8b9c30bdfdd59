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
      SlurmScript({"/opt/srl/bin/srl", {"experiments/", "--out", "results"}, "results", 12});
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=1-12\n"), std::string::npos);
  EXPECT_NE(script.find("sbatch --parsable --dependency=afterany:\"${array_job}\""),
            std::string::npos);
  // A preempted task is requeued (resuming its runs) and appends to its log.
  EXPECT_NE(script.find("#SBATCH --requeue\n#SBATCH --open-mode=append\n"), std::string::npos);
  EXPECT_NE(script.find("args=('experiments/' '--out' 'results')\n"), std::string::npos);
  EXPECT_NE(script.find("exec \"$SRL\" batch \"${args[@]}\" --shard auto --quiet\n"),
            std::string::npos);
  EXPECT_NE(script.find("default_srl='/opt/srl/bin/srl'\nSRL=\"${SRL:-$default_srl}\""),
            std::string::npos);
}

// Paths with spaces and quotes stay one word each (the real-Slurm test submits such a one).
TEST(ShardTest, SlurmScriptQuotesEveryPath) {
  const std::string script = SlurmScript(
      {"/opt/my srl/srl", {"my experiments/", "--out", "it's results"}, "it's results", 2});
  EXPECT_NE(script.find("default_srl='/opt/my srl/srl'\n"), std::string::npos);
  EXPECT_NE(script.find("out='it'\\''s results'\n"), std::string::npos);
  EXPECT_NE(script.find("args=('my experiments/' '--out' 'it'\\''s results')\n"),
            std::string::npos);
  EXPECT_NE(script.find("--output=\"$out/slurm/%A_%a.log\" \"$0\""), std::string::npos);
  EXPECT_EQ(script.find("#SBATCH --output"), std::string::npos);
}

TEST(ShardTest, SrunTasksAndArrayTasksTimesSrunTasks) {
  std::string error;
  // srun -n 4: task 2 of 4 is shard 3/4.
  EXPECT_EQ(ShardText(ShardFromEnvironment(
                Variables({{"SLURM_PROCID", "2"}, {"SLURM_NTASKS", "4"}}), &error)),
            "3/4");
  // An array task alone (its batch step is task 0 of 1) keeps the array's shard.
  EXPECT_EQ(ShardText(ShardFromEnvironment(Variables({{"SLURM_ARRAY_TASK_ID", "2"},
                                                      {"SLURM_ARRAY_TASK_COUNT", "3"},
                                                      {"SLURM_PROCID", "0"},
                                                      {"SLURM_NTASKS", "1"}}),
                                           &error)),
            "2/3");
  // Array task 2 of 3 running srun -n 2: its task 1 is shard 4 of 6.
  EXPECT_EQ(ShardText(ShardFromEnvironment(Variables({{"SLURM_ARRAY_TASK_ID", "2"},
                                                      {"SLURM_ARRAY_TASK_COUNT", "3"},
                                                      {"SLURM_PROCID", "1"},
                                                      {"SLURM_NTASKS", "2"}}),
                                           &error)),
            "4/6");
  // mpirun inside a Slurm job: the MPI ranks win over the job's inherited task variables.
  EXPECT_EQ(ShardText(ShardFromEnvironment(Variables({{"SLURM_PROCID", "0"},
                                                      {"SLURM_NTASKS", "1"},
                                                      {"OMPI_COMM_WORLD_RANK", "1"},
                                                      {"OMPI_COMM_WORLD_SIZE", "2"}}),
                                           &error)),
            "2/2");
  EXPECT_FALSE(ShardFromEnvironment(
      Variables({{"SLURM_PROCID", "4"}, {"SLURM_NTASKS", "4"}}), &error));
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
