// `srl check FILE...`: the front end only; nothing runs.
#include <optional>
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "lang/frontend.h"

namespace srl::cli {
namespace {

const std::vector<FlagSpec>& CheckFlags() {
  static const std::vector<FlagSpec> flags = {
      {"set", "KEY=VALUE", "override a value, checked like the file's own (repeatable)"},
      {"list", "", "print the expanded runs (name and seed), one per line"},
      IncludeDirFlag(),
  };
  return flags;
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

}  // namespace

int RunCheck(const Invocation& in) {
  std::string error;
  const auto flags = ParseFlags(in.args, CheckFlags(), &error);
  if (!flags) {
    in.err << "srl check: error: " << error << "\n";
    return kExitBadInput;
  }
  if (flags->Has("help")) {
    in.out << kCheckHelp << FlagsHelp(CheckFlags());
    return kExitOk;
  }
  if (flags->positional.empty()) {
    in.err << "srl check: error: no experiment file given\n" << kCheckHelp;
    return kExitBadInput;
  }
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(*flags, "check", &includes, in.err)) return kExitBadInput;
  bool failed = false;
  for (const std::string& path : flags->positional) {
    if (!lang::DeclaresExperiment(path)) {
      // A file without an experiment block (like experiments/base.srl) exists to be
      // included: its syntax is checked here, its meaning where it is included.
      if (!ParsesCleanly(path, "srl", in.err)) failed = true;
      continue;
    }
    lang::SourceSet sources;
    LoadResult loaded = LoadAndCompile(path, flags->Values("set"), includes, sources, in.err);
    if (!loaded.experiment) {
      failed = true;
      continue;
    }
    if (flags->Has("list")) {
      for (const lang::RunSpec& run : loaded.experiment->runs)
        in.out << run.name << "  seed " << run.seed << "\n";
    }
  }
  return failed ? kExitBadInput : kExitOk;
}

}  // namespace srl::cli
