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
int RunFmt(const Invocation& in, const ParsedFlags& flags) {
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "fmt", &includes, in.err)) return kExitBadInput;
  const bool check = flags.Has("check"), write = flags.Has("write");
  if (check && write) {
    in.err << "srl fmt: error: --check and --write exclude each other\n";
    return kExitBadInput;
  }
  bool bad_input = false, unformatted = false;
  for (const std::string& path : flags.positional) {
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
