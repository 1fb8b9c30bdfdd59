// Loading experiment files for the subcommands: front end plus graph compilation, with
// diagnostics rendered to the error stream.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "lang/diagnostics.h"
#include "lang/graph_spec.h"
#include "lang/include_root.h"
#include "lang/source.h"

namespace srl::cli {

struct LoadResult {
  std::optional<lang::CheckedExperiment> experiment;  // nullopt when any error was reported
  int warnings = 0;
};

/// `--include-dir DIR` (repeatable), taken by every command that reads experiment files.
FlagSpec IncludeDirFlag();

/// The include folders of `flags`; false, with "srl COMMAND: error: ..." on `err`, when one
/// is not a folder.
bool ReadIncludeOptions(const ParsedFlags& flags, const std::string& command,
                        lang::IncludeOptions* options, std::ostream& err);

/// Loads, checks and expands `path` with `overrides` (`key=value`), includes confined to the
/// experiment root and `includes`, then compiles the graph of every distinct run
/// configuration so port mismatches are reported too. All diagnostics go to `err`, rendered
/// once, sorted.
LoadResult LoadAndCompile(const std::string& path, const std::vector<std::string>& overrides,
                          const lang::IncludeOptions& includes, lang::SourceSet& sources,
                          std::ostream& err);

/// Whether `path` loads and parses without error (for files that declare no experiment and
/// are only included); diagnostics go to `err`, a load failure as "<prefix>: error: ...".
bool ParsesCleanly(const std::string& path, const std::string& prefix, std::ostream& err);

}  // namespace srl::cli
