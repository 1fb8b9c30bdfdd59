#include "cli/command.h"

#include <ostream>

#include "cli/load.h"

namespace srl::cli {
namespace {

std::vector<FlagSpec> RunFlags() {
  return {
      {"set", "KEY=VALUE", "override a value, checked like the file's own (repeatable)"},
      {"out", "DIR", "output folder (default: runs)"},
      {"only", "TEXT", "run only the runs whose name contains TEXT (repeatable)"},
      {"run", "NAME", "run only the run named exactly NAME (repeatable)"},
      {"fresh", "", "ignore checkpoints and start every run from the beginning"},
      {"save-windows", "", "also write each update's data window, window-<iteration>.csv"},
      {"quiet", "", "print only the summary table and failures"},
      {"jobs", "N", "run up to N runs at once, each in its own process (default: the cores)", 'j'},
      IncludeDirFlag(),
      {"status-fd", "N", "report to file descriptor N what stopped a run (used by srl batch)"},
      {"run-key", "KEY", "with one --run: run it only if its key is KEY (used by srl batch)"},
  };
}

constexpr const char* kRunHelp =
    "usage: srl run FILE [--set KEY=VALUE]... [--out DIR] [--only TEXT]... [--run NAME]...\n"
    "               [--fresh] [--save-windows] [--quiet] [--include-dir DIR]... [-j N]\n\n"
    "Trains and evaluates every run of the experiment (variants x sweep points x seeds), up to\n"
    "N at a time in worker processes (-j, default the number of cores; each run's records are\n"
    "the same as when it runs alone), writing DIR/<run name>/ with curve.csv, timings.csv,\n"
    "manifest.json, log.txt (a worker's messages) and a checkpoint (with --save-windows also\n"
    "window-<k>.csv, the transitions update k learned from); a run started again resumes from its checkpoint. Ends with a summary table\n"
    "(final reward and area under the curve, mean ± std over seeds). Exit code 1 if any run\n"
    "failed (the failure is in its manifest.json), 2 on bad input, 4 when the system refused\n"
    "a file (disk full, no permission, read-only file system: the message names the file and\n"
    "the reason; the run is not recorded as failed and resumes when started again).\n\n"
    "examples:\n"
    "  srl run experiments/pendulum_state.srl\n"
    "  srl run experiments/pendulum.srl --set experiment.seeds=1 --set experiment.iterations=5\n"
    "  srl run experiments/fig4_encoders.srl --only /pca5/ --out /tmp/fig4\n\n";

std::vector<FlagSpec> BatchFlags() {
  return {
      {"out", "DIR", "results folder (default: results)"},
      {"jobs", "N", "run N worker processes at a time (default 1)", 'j'},
      {"dry-run", "", "list every job as fresh, stale (why) or missing, with a cost estimate"},
      {"shard", "K/N|auto", "execute only shard K of N of the runs; no tables or figures"},
      {"emit", "slurm", "print a Slurm job-array script for the batch instead of running it"},
      {"only", "TEXT", "execute only the runs whose name contains TEXT (repeatable)"},
      {"retry-failed", "", "run again the runs whose manifest records a failure"},
      {"no-runs", "", "execute no run: tables and figures from the runs already done"},
      {"quick", "", "a small profile to try the batch in minutes: 1 seed, 1 update, 10 "
                    "evaluation roll-outs per run, into results-quick/ by default"},
      {"quiet", "", "print only failures"},
      IncludeDirFlag(),
  };
}

constexpr const char* kBatchHelp =
    "usage: srl batch DIR|FILE... [--out DIR] [-j N] [--dry-run] [--shard K/N|auto]\n"
    "                 [--emit slurm] [--only TEXT]... [--retry-failed] [--no-runs] [--quick]\n"
    "                 [--quiet] [--include-dir DIR]...\n\n"
    "Regenerates every result of the experiments in DIR (its *.srl files that declare an\n"
    "experiment) or in the files given: each run into OUT/runs/<run name>/ as a separate\n"
    "worker process, then each experiment's tables, figures and claims into\n"
    "OUT/<experiment>/, then OUT/claims.md and OUT/README.md. Only jobs whose inputs changed\n"
    "are executed (configuration, seed, algorithm or srl version for runs; the runs read for\n"
    "tables, figures and claims); a run that failed stays failed until --retry-failed. Exit\n"
    "code 1 if any run failed, 2 on bad input (nothing runs), 4 when the system stopped a job\n"
    "(a file it could not write, a worker killed by a signal or unable to start: not recorded\n"
    "as failed, the next batch executes it again), 130 when interrupted; a shard exits 0 when\n"
    "its runs failed.\n"
    "With --no-runs the tables and figures show what is done so far: runs not yet done are\n"
    "counted (\"m ± s (3 of 5 runs)\", \"n/a (not run yet)\") and left out of curves.\n"
    "--quick runs every experiment with 1 seed, 1 update and 10 evaluation roll-outs into\n"
    "results-quick/: the whole batch in minutes, to try it; its numbers are not results.\n"
    "Workers and the tasks of --emit slurm get the same --include-dir folders.\n\n"
    "examples:\n"
    "  srl batch experiments/ -j 2\n"
    "  srl batch experiments/ --dry-run\n"
    "  srl batch experiments/fig4_encoders.srl --shard 2/4 --out /shared/results\n"
    "  srl batch experiments/ --emit slurm > batch.sh && bash batch.sh\n\n";

std::vector<FlagSpec> CheckFlags() {
  return {
      {"set", "KEY=VALUE", "override a value, checked like the file's own (repeatable)"},
      {"list", "", "print the expanded runs (name and seed), one per line"},
      IncludeDirFlag(),
  };
}

constexpr const char* kCheckHelp =
    "usage: srl check FILE... [--set KEY=VALUE]... [--list] [--include-dir DIR]...\n\n"
    "Checks experiment files: syntax, keys, units, references, variants and sweeps, and the\n"
    "sizes of the compiled component graph. Prints every diagnostic; exit code 2 if any\n"
    "file has an error, 0 otherwise (warnings do not fail).\n\n"
    "examples:\n"
    "  srl check experiments/*.srl\n"
    "  srl check experiments/fig4_encoders.srl --list\n"
    "  srl check experiments/pendulum.srl --set vae.latent=3\n\n";

std::vector<FlagSpec> FmtFlags() {
  return {
      {"check", "", "print nothing; list files not in canonical layout and exit 1 if any"},
      {"write", "", "rewrite files in place (atomically) instead of printing them"},
      // Taken so one set of options serves every command; fmt reads only the files named.
      IncludeDirFlag(),
  };
}

constexpr const char* kFmtHelp =
    "usage: srl fmt FILE... [--check | --write]\n\n"
    "Prints each file in the canonical layout (docs/grammar.md): one entry per line, two\n"
    "spaces of indentation, comments kept. Files with syntax errors are reported and left\n"
    "alone (exit code 2). Includes are not followed: each file is formatted on its own.\n\n"
    "examples:\n"
    "  srl fmt experiments/pendulum.srl\n"
    "  srl fmt --check experiments/*.srl\n"
    "  srl fmt --write experiments/*.srl\n\n";

std::vector<FlagSpec> GraphFlags() {
  return {
      {"set", "KEY=VALUE", "override a value (repeatable)"},
      {"run", "NAME", "the run to draw (see srl check --list); default: the first"},
      IncludeDirFlag(),
  };
}

constexpr const char* kGraphHelp =
    "usage: srl graph FILE [--run NAME] [--set KEY=VALUE]... [--include-dir DIR]...\n\n"
    "Prints the component graph of one run (world -> sensor -> encoder -> learner -> world,\n"
    "plus evaluation) with the size of every port, as Graphviz DOT.\n\n"
    "examples:\n"
    "  srl graph experiments/pendulum.srl | dot -Tsvg > pendulum.svg\n"
    "  srl graph experiments/fig4_encoders.srl --run fig4_encoders/pca5/seed-0\n\n";

std::vector<FlagSpec> SimulateFlags() {
  return {
      {"set", "KEY=VALUE", "override a value (repeatable)"},
      {"policy", "NAME", "zero, constant, random (default) or sine"},
      {"steps", "N", "control steps in all, across resets (default 200)"},
      {"amplitude", "X", "pendulum: torque scale in N*m (default 30); tactile: fraction of "
                         "max_increment (default 1)"},
      {"frequency", "HZ", "frequency of the sine policy (default 0.5)"},
      {"seed", "N", "seed of the streams (default 0)"},
      {"out", "DIR", "output folder (default: simulate/<experiment>)"},
      {"upscale", "N", "pixel size of the upscaled frames (default 10)"},
      IncludeDirFlag(),
  };
}

constexpr const char* kSimulateHelp =
    "usage: srl simulate FILE [--policy zero|constant|random|sine] [--steps N] [--out DIR]\n\n"
    "Runs the experiment's world and sensor under a simple policy, starting a new roll-out\n"
    "after each reset, and writes trajectory.csv (time, state, action, reward, end reason;\n"
    "pendulum: also the torque applied after clipping and control noise) and pictures.\n"
    "Pendulum: frames/frame-NNNN.png (upscaled camera frames), frames-native/\n"
    "(sensor resolution), contact_sheet.png and difference_sheet.png. Tactile: frames/ (the\n"
    "scene from the side and the front, with the contact force) and electrodes.png (the\n"
    "readings over time; the sine policy moves the finger on a circle).\n\n"
    "examples:\n"
    "  srl simulate experiments/pendulum.srl --policy random --steps 200\n"
    "  srl simulate experiments/pendulum.srl --policy sine --amplitude 30 --frequency 0.6\n"
    "  srl simulate experiments/tactile.srl --policy sine --steps 90\n\n";

}  // namespace

std::span<const Command> Commands() {
  // name, summary, help, flags, files, files_error, help_after_files_error, run
  static const Command kCommands[] = {
      {"run", "train and evaluate the runs of an experiment, print a summary table",
       kRunHelp, RunFlags(), Files::kExactlyOne,
       "expected exactly one experiment file", true, RunRun},
      {"batch", "rerun what changed and regenerate every table and figure",
       kBatchHelp, BatchFlags(), Files::kAtLeastOne,
       "no experiment folder or file given", false, RunBatch},
      {"check", "check experiment files and print diagnostics; nothing runs",
       kCheckHelp, CheckFlags(), Files::kAtLeastOne,
       "no experiment file given", true, RunCheck},
      {"fmt", "print experiment files in the canonical layout",
       kFmtHelp, FmtFlags(), Files::kAtLeastOne,
       "no file given", true, RunFmt},
      {"graph", "print the compiled component graph as Graphviz DOT",
       kGraphHelp, GraphFlags(), Files::kExactlyOne,
       "expected exactly one experiment file", true, RunGraph},
      {"simulate", "run a world and its sensors under a simple policy; write frames",
       kSimulateHelp, SimulateFlags(), Files::kExactlyOne,
       "expected exactly one experiment file", true, RunSimulate},
  };
  return kCommands;
}

int RunCommand(const Command& command, const Invocation& in) {
  const std::string prefix = std::string("srl ") + command.name + ": error: ";
  std::string error;
  const std::optional<ParsedFlags> flags = ParseFlags(in.args, command.flags, &error);
  if (!flags) {
    in.err << prefix << error << "\n";
    return kExitBadInput;
  }
  if (flags->Has("help")) {
    in.out << command.help << FlagsHelp(command.flags);
    return kExitOk;
  }
  const size_t files = flags->positional.size();
  if (command.files == Files::kExactlyOne ? files != 1 : files == 0) {
    in.err << prefix << command.files_error << "\n";
    if (command.help_after_files_error) in.err << command.help;
    return kExitBadInput;
  }
  return command.run(in, *flags);
}

}  // namespace srl::cli
