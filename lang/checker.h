// The checker: syntax trees of an experiment (main file and its includes) -> a checked,
// fully expanded experiment. Names, kinds, keys, types, units, ranges, references,
// variants, sweeps and limits; every error of a pass is reported, not just the first.
#pragma once

#include <optional>
#include <vector>

#include "lang/ast.h"
#include "lang/diagnostics.h"
#include "lang/graph_spec.h"
#include "lang/schema.h"

namespace srl::lang {

/// Runs of one experiment file may not exceed this (an error, not a hang).
inline constexpr int64_t kMaxRuns = 10000;

struct CheckInput {
  /// Every file once, included files before the files including them; the main file last.
  std::vector<const ast::File*> files;
  /// Command-line overrides (`encoder.latent=3`), each a file holding dotted entries only.
  /// They apply after the variants, to every run.
  std::vector<const ast::File*> overrides;
};

/// Checks and expands. Returns nullopt if any error was reported (warnings allow a result).
std::optional<CheckedExperiment> Check(const CheckInput& input, DiagnosticSink& sink,
                                       const std::vector<BlockSchema>& schemas = Schemas());

}  // namespace srl::lang
