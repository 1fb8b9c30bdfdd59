// `srl fmt FILE...`: the canonical layout (comments kept; formatting twice changes nothing).
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "lang/diagnostics.h"
#include "lang/formatter.h"
#include "lang/source.h"
#include "runtime/core/atomic_file.h"

namespace srl::cli {
namespace {

const std::vector<FlagSpec>& FmtFlags() {
  static const std::vector<FlagSpec> flags = {
      {"check", "", "print nothing; list files not in canonical layout and exit 1 if any"},
      {"write", "", "rewrite files in place (atomically) instead of printing them"},
      // Taken so one set of options serves every command; fmt reads only the files named.
      IncludeDirFlag(),
  };
  return flags;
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

}  // namespace

int RunFmt(const Invocation& in) {
  std::string error;
  const auto flags = ParseFlags(in.args, FmtFlags(), &error);
  if (!flags) {
    in.err << "srl fmt: error: " << error << "\n";
    return kExitBadInput;
  }
  if (flags->Has("help")) {
    in.out << kFmtHelp << FlagsHelp(FmtFlags());
    return kExitOk;
  }
  if (flags->positional.empty()) {
    in.err << "srl fmt: error: no file given\n" << kFmtHelp;
    return kExitBadInput;
  }
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(*flags, "fmt", &includes, in.err)) return kExitBadInput;
  const bool check = flags->Has("check"), write = flags->Has("write");
  if (check && write) {
    in.err << "srl fmt: error: --check and --write exclude each other\n";
    return kExitBadInput;
  }
  bool bad_input = false, unformatted = false;
  for (const std::string& path : flags->positional) {
    std::string load_error;
    std::optional<lang::SourceFile> file = lang::SourceFile::Load(path, &load_error);
    if (!file) {
      in.err << "srl: error: " << load_error << "\n";
      bad_input = true;
      continue;
    }
    lang::DiagnosticSink sink;
    std::optional<std::string> formatted = lang::FormatSource(*file, sink);
    in.err << lang::RenderAll(sink);
    if (!formatted) {
      bad_input = true;
      continue;
    }
    const bool same = *formatted == file->text();
    if (check) {
      if (!same) {
        in.out << path << "\n";
        unformatted = true;
      }
    } else if (write) {
      if (!same) runtime::WriteFileAtomically(path, *formatted);
    } else {
      in.out << *formatted;
    }
  }
  if (bad_input) return kExitBadInput;
  return unformatted ? kExitRunFailed : kExitOk;
}

}  // namespace srl::cli
