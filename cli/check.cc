// `srl check FILE...`: the front end only; nothing runs.
#include <optional>
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "lang/frontend.h"

namespace srl::cli {
int RunCheck(const Invocation& in, const ParsedFlags& flags) {
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "check", &includes, in.err)) return kExitBadInput;
  bool failed = false;
  for (const std::string& path : flags.positional) {
    if (!lang::DeclaresExperiment(path)) {
      // A file without an experiment block (like experiments/base.srl) exists to be
      // included: its syntax is checked here, its meaning where it is included.
      if (!ParsesCleanly(path, "srl", in.err)) failed = true;
      continue;
    }
    lang::SourceSet sources;
    LoadResult loaded = LoadAndCompile(path, flags.Values("set"), includes, sources, in.err);
    if (!loaded.experiment) {
      failed = true;
      continue;
    }
    if (flags.Has("list")) {
      for (const lang::RunSpec& run : loaded.experiment->runs)
        in.out << run.name << "  seed " << run.seed << "\n";
    }
  }
  return failed ? kExitBadInput : kExitOk;
}

}  // namespace srl::cli
