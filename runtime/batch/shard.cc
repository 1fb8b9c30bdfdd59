#include "runtime/batch/shard.h"

#include <charconv>
#include <sstream>

namespace srl::runtime::batch {
namespace {

std::optional<long> ParseLong(const std::string& text) {
  long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

std::optional<long> Variable(const Environment& environment, const char* name) {
  const char* value = environment(name);
  if (value == nullptr) return std::nullopt;
  return ParseLong(value);
}

std::optional<Shard> Checked(long index, long count, const std::string& source,
                             std::string* error) {
  if (count < 1 || index < 1 || index > count) {
    *error = source + " gives shard " + std::to_string(index) + " of " + std::to_string(count);
    return std::nullopt;
  }
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

// A rank/size pair of an MPI launcher: shard rank + 1 of size.
std::optional<Shard> FromRank(const Environment& environment, const char* rank_name,
                              const char* size_name, bool* found, std::string* error) {
  const std::optional<long> rank = Variable(environment, rank_name);
  const std::optional<long> size = Variable(environment, size_name);
  *found = rank && size;
  if (!*found) return std::nullopt;
  return Checked(*rank + 1, *size, std::string(rank_name) + "/" + size_name, error);
}

// `word` as one word of bash: in single quotes, each quote in it written as '\''.
std::string ShellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (const char c : word) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

}  // namespace

std::optional<Shard> ParseShard(const std::string& text, std::string* error) {
  const size_t slash = text.find('/');
  std::optional<long> k, n;
  if (slash != std::string::npos) {
    k = ParseLong(text.substr(0, slash));
    n = ParseLong(text.substr(slash + 1));
  }
  if (!k || !n || *n < 1 || *k < 1 || *k > *n) {
    *error = "--shard expects K/N with 1 <= K <= N, or auto; got '" + text + "'";
    return std::nullopt;
  }
  return Shard{static_cast<int>(*k), static_cast<int>(*n)};
}

std::optional<Shard> ShardFromEnvironment(const Environment& environment, std::string* error) {
  bool found = false;
  // srun -n N: task SLURM_PROCID of SLURM_NTASKS (1 of 1 in a plain batch script).
  std::optional<Shard> task =
      FromRank(environment, "SLURM_PROCID", "SLURM_NTASKS", &found, error);
  if (found && !task) return std::nullopt;
  if (const std::optional<long> id = Variable(environment, "SLURM_ARRAY_TASK_ID")) {
    const long min = Variable(environment, "SLURM_ARRAY_TASK_MIN").value_or(1);
    std::optional<long> count = Variable(environment, "SLURM_ARRAY_TASK_COUNT");
    if (!count) {
      const std::optional<long> max = Variable(environment, "SLURM_ARRAY_TASK_MAX");
      if (max) count = *max - min + 1;
    }
    if (!count) {
      *error =
          "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor "
          "SLURM_ARRAY_TASK_MAX";
      return std::nullopt;
    }
    const std::optional<Shard> array = Checked(*id - min + 1, *count, "SLURM_ARRAY_TASK_ID", error);
    if (!array || !task) return array;
    // Array task K of N running T tasks: shard (K - 1) T + task of N T.
    return Shard{(array->index - 1) * task->count + task->index, array->count * task->count};
  }
  std::optional<Shard> shard =
      FromRank(environment, "OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", &found, error);
  if (found) return shard;
  shard = FromRank(environment, "PMI_RANK", "PMI_SIZE", &found, error);
  if (found) return shard;
  if (task) return task;
  *error =
      "--shard auto: none of SLURM_ARRAY_TASK_ID, OMPI_COMM_WORLD_RANK, PMI_RANK, SLURM_PROCID "
      "is set";
  return std::nullopt;
}

std::string SlurmScript(const SlurmScriptOptions& options) {
  std::ostringstream out;
  std::string arguments;
  for (const std::string& argument : options.arguments) {
    arguments.append(arguments.empty() ? "" : " ").append(ShellQuoted(argument));
  }
  // --requeue: a preempted or requeued task starts again and resumes its run from the
  // checkpoint; --open-mode=append: its log keeps the lines of the earlier attempt. Paths go
  // on sbatch's command line, where the shell's quoting holds, not in #SBATCH lines.
  out << "#!/bin/bash\n"
      << "# Regenerates results with a Slurm job array: `bash` this file to submit it.\n"
      << "# Each array task runs one shard of the runs into the shared folder " << options.out
      << ";\n# a last job, started after every task has ended, aggregates tables and figures.\n"
      << "#SBATCH --job-name=srl-batch\n"
      << "#SBATCH --array=1-" << options.tasks << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=1\n"
      << "#SBATCH --requeue\n"
      << "#SBATCH --open-mode=append\n"
      << "set -euo pipefail\n"
      << "default_srl=" << ShellQuoted(options.srl) << "\n"
      << "SRL=\"${SRL:-$default_srl}\"\n"
      << "out=" << ShellQuoted(options.out) << "\n"
      << "args=(" << arguments << ")\n"
      << "if [ -z \"${SLURM_ARRAY_TASK_ID:-}\" ]; then\n"
      << "  mkdir -p \"$out/slurm\"\n"
      << "  array_job=$(sbatch --parsable --output=\"$out/slurm/%A_%a.log\" \"$0\")\n"
      << "  array_job=${array_job%%;*}  # --parsable prints ID or ID;CLUSTER\n"
      << "  aggregate_job=$(sbatch --parsable --dependency=afterany:\"${array_job}\" \\\n"
      << "    --job-name=srl-aggregate \\\n"
      << "    --output=\"$out/slurm/aggregate-%j.log\" \\\n"
      << "    --wrap \"$(printf '%q ' \"$SRL\" batch \"${args[@]}\")\")\n"
      << "  echo \"submitted job array ${array_job} and its aggregation, job "
         "${aggregate_job%%;*}\"\n"
      << "  exit 0\n"
      << "fi\n"
      << "exec \"$SRL\" batch \"${args[@]}\" --shard auto --quiet\n";
  return out.str();
}

}  // namespace srl::runtime::batch
