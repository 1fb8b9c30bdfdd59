// The language's one entry point for the command line: load a file and its includes, parse,
// apply command-line overrides, check and expand into runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/graph_spec.h"
#include "lang/include_root.h"
#include "lang/source.h"

namespace srl::lang {

/// Includes nest at most this deep.
inline constexpr int kMaxIncludeDepth = 32;

/// Loads `path` (diagnostics name it as given), resolves `include "x.srl"` relative to the
/// including file (each file once; cycles and missing files are errors), parses every file,
/// parses each of `overrides` (`encoder.latent=3`) as a file named `<command line>`, and
/// checks. Includes must stay inside the experiment root or an include folder of `includes`
/// (include_root.h); any other is refused at its include line and never opened. Every
/// SourceFile goes into `sources`, which must outlive the result (its ranges point into it).
/// Returns nullopt if any error was reported.
std::optional<CheckedExperiment> LoadExperiment(const std::string& path,
                                                const std::vector<std::string>& overrides,
                                                const IncludeOptions& includes,
                                                SourceSet& sources, DiagnosticSink& sink);
/// The same with no include folders besides the root.
std::optional<CheckedExperiment> LoadExperiment(const std::string& path,
                                                const std::vector<std::string>& overrides,
                                                SourceSet& sources, DiagnosticSink& sink);

/// True if the file at `path` itself (includes not followed) has a top-level experiment
/// block; files without one, like experiments/base.srl, exist to be included. False also
/// when the file cannot be read or parsed (LoadExperiment then reports why).
bool DeclaresExperiment(const std::string& path);

/// `srl check --list`: one line per run, "<run name> <seed>".
std::string RenderRunList(const CheckedExperiment& experiment);

/// The resolved configuration of one run: name, seed and config hash as `#` lines, then the
/// canonical configuration text.
std::string RenderRunConfig(const RunSpec& run);

}  // namespace srl::lang
