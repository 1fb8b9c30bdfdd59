// `srl graph FILE`: the compiled component graph of one run as Graphviz DOT.
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "runtime/graph/component_graph.h"

namespace srl::cli {
int RunGraph(const Invocation& in, const ParsedFlags& flags) {
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(flags, "graph", &includes, in.err)) return kExitBadInput;
  lang::SourceSet sources;
  LoadResult loaded =
      LoadAndCompile(flags.positional[0], flags.Values("set"), includes, sources, in.err);
  if (!loaded.experiment) return kExitBadInput;
  const lang::RunSpec* chosen = nullptr;
  const std::optional<std::string> wanted = flags.Value("run");
  for (const lang::RunSpec& run : loaded.experiment->runs) {
    if (!wanted || run.name == *wanted) {
      chosen = &run;
      break;
    }
  }
  if (chosen == nullptr) {
    in.err << "srl graph: error: no run named '" << *wanted << "' (see srl check --list)\n";
    return kExitBadInput;
  }
  lang::DiagnosticSink sink;
  const auto graph = runtime::CompileGraph(*chosen, sink);
  in.err << lang::RenderAll(sink);
  if (!graph) return kExitBadInput;
  in.out << runtime::GraphToDot(*graph);
  return kExitOk;
}

}  // namespace srl::cli
