#include "cli/load.h"

#include <ostream>
#include <set>

#include "lang/frontend.h"
#include "lang/parser.h"
#include "runtime/graph/component_graph.h"

namespace srl::cli {

FlagSpec IncludeDirFlag() {
  return {"include-dir", "DIR",
          "let includes also read files in DIR, searched after the including file's folder "
          "(repeatable)"};
}

bool ReadIncludeOptions(const ParsedFlags& flags, const std::string& command,
                        lang::IncludeOptions* options, std::ostream& err) {
  options->include_dirs = flags.Values("include-dir");
  for (const std::string& dir : options->include_dirs) {
    if (auto error = lang::IncludeDirError(dir)) {
      err << "srl " << command << ": error: " << *error << "\n";
      return false;
    }
  }
  return true;
}

LoadResult LoadAndCompile(const std::string& path, const std::vector<std::string>& overrides,
                          const lang::IncludeOptions& includes, lang::SourceSet& sources,
                          std::ostream& err) {
  lang::DiagnosticSink sink;
  LoadResult result;
  std::optional<lang::CheckedExperiment> experiment =
      lang::LoadExperiment(path, overrides, includes, sources, sink);
  if (experiment) {
    // Seeds share a configuration: compile each distinct one once.
    std::set<std::string> compiled;
    for (const lang::RunSpec& run : experiment->runs) {
      if (!compiled.insert(run.canonical_config).second) continue;
      runtime::CompileGraph(run, sink);
    }
  }
  err << lang::RenderAll(sink);
  for (const lang::Diagnostic& d : sink.diagnostics())
    if (d.severity == lang::Severity::kWarning) ++result.warnings;
  if (!sink.has_errors()) result.experiment = std::move(experiment);
  return result;
}

bool ParsesCleanly(const std::string& path, const std::string& prefix, std::ostream& err) {
  std::string error;
  std::optional<lang::SourceFile> file = lang::SourceFile::Load(path, &error);
  if (!file) {
    err << prefix << ": error: " << error << "\n";
    return false;
  }
  lang::DiagnosticSink sink;
  const bool parsed = lang::ParseFile(*file, sink).has_value();
  err << lang::RenderAll(sink);
  return parsed && !sink.has_errors();
}

}  // namespace srl::cli
