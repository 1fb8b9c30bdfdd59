// Cutting a batch into shards for clusters: `--shard K/N`, `--shard auto` from the variables
// of Slurm job arrays, Open MPI and PMI launchers, and a Slurm job-array script.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace srl::runtime::batch {

struct Shard {
  int index = 1;  // K, from 1
  int count = 1;  // N
};

/// Parses "K/N" with 1 <= K <= N; nullopt with *error otherwise.
std::optional<Shard> ParseShard(const std::string& text, std::string* error);

/// Looks a variable up; returns nullptr when unset (std::getenv's contract).
using Environment = std::function<const char*(const char*)>;

/// The shard of this process from, in order: SLURM_ARRAY_TASK_ID with
/// SLURM_ARRAY_TASK_COUNT (or SLURM_ARRAY_TASK_MIN/MAX), each array task cut again by
/// SLURM_PROCID/SLURM_NTASKS when it runs several tasks; OMPI_COMM_WORLD_RANK/SIZE;
/// PMI_RANK/PMI_SIZE; SLURM_PROCID/SLURM_NTASKS (`srun -n N`). MPI launchers come before
/// Slurm's task variables because an `mpirun` inside a Slurm job inherits the job's.
/// nullopt with *error when none is set or the values do not fit.
std::optional<Shard> ShardFromEnvironment(const Environment& environment, std::string* error);

struct SlurmScriptOptions {
  std::string srl;                     // the srl executable, absolute
  std::vector<std::string> arguments;  // the experiment files or folders and --out, as typed
  std::string out;                     // the results folder (logs go to <out>/slurm/)
  int tasks = 1;          // array size: one task per shard
};

/// A bash script that, run with `bash`, submits itself as a job array of `tasks` shards
/// (`#SBATCH --array=1-N`) and then a final `srl batch` that aggregates once every task has
/// ended; each array task runs `srl batch ... --shard auto --quiet`. Every path is quoted, so
/// folders with spaces or quotes in their names work.
std::string SlurmScript(const SlurmScriptOptions& options);

}  // namespace srl::runtime::batch
