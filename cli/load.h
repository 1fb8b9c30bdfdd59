// Loading experiment files for the subcommands: front end plus graph compilation, with
// diagnostics rendered to the error stream.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/graph_spec.h"
#include "lang/source.h"

namespace srl::cli {

struct LoadResult {
  std::optional<lang::CheckedExperiment> experiment;  // nullopt when any error was reported
  int warnings = 0;
};

/// Loads, checks and expands `path` with `overrides` (`key=value`), then compiles the graph
/// of every distinct run configuration so port mismatches are reported too. All diagnostics
/// go to `err`, rendered once, sorted.
LoadResult LoadAndCompile(const std::string& path, const std::vector<std::string>& overrides,
                          lang::SourceSet& sources, std::ostream& err);

/// Whether `path` loads and parses without error (for files that declare no experiment and
/// are only included); diagnostics go to `err`, a load failure as "<prefix>: error: ...".
bool ParsesCleanly(const std::string& path, const std::string& prefix, std::ostream& err);

}  // namespace srl::cli
