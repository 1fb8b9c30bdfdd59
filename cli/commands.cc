#include "cli/command.h"

namespace srl::cli {

std::span<const Command> Commands() {
  static const Command kCommands[] = {
      {"run", "train and evaluate the runs of an experiment, print a summary table", RunRun},
      {"batch", "rerun what changed and regenerate every table and figure", RunBatch},
      {"check", "check experiment files and print diagnostics; nothing runs", RunCheck},
      {"fmt", "print experiment files in the canonical layout", RunFmt},
      {"graph", "print the compiled component graph as Graphviz DOT", RunGraph},
      {"simulate", "run a world and its sensors under a simple policy; write frames", RunSimulate},
  };
  return kCommands;
}

}  // namespace srl::cli
