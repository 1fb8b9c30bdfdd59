// Cutting a batch into shards for clusters: `--shard K/N`, `--shard auto` from the variables
// of Slurm job arrays, Open MPI and PMI launchers, and a Slurm job-array script.
#pragma once

#include <functional>
#include <optional>
#include <string>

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
/// SLURM_ARRAY_TASK_COUNT (or SLURM_ARRAY_TASK_MIN/MAX), OMPI_COMM_WORLD_RANK/SIZE,
/// PMI_RANK/PMI_SIZE. nullopt with *error when none is set or the values do not fit.
std::optional<Shard> ShardFromEnvironment(const Environment& environment, std::string* error);

struct SlurmScriptOptions {
  std::string srl;        // the srl executable, absolute
  std::string arguments;  // the experiment files or folder and --out, as typed
  std::string out;        // the results folder (logs go to <out>/slurm/)
  int tasks = 1;          // array size: one task per shard
};

/// A bash script that, run with `bash`, submits itself as a job array of `tasks` shards
/// (`#SBATCH --array=1-N`) and then a final `srl batch` that aggregates once every task has
/// ended; each array task runs `srl batch ... --shard auto --quiet`.
std::string SlurmScript(const SlurmScriptOptions& options);

}  // namespace srl::runtime::batch
