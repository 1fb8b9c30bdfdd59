// `srl graph FILE`: the compiled component graph of one run as Graphviz DOT.
#include <ostream>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/load.h"
#include "runtime/graph/component_graph.h"

namespace srl::cli {
namespace {

const std::vector<FlagSpec>& GraphFlags() {
  static const std::vector<FlagSpec> flags = {
      {"set", "KEY=VALUE", "override a value (repeatable)"},
      {"run", "NAME", "the run to draw (see srl check --list); default: the first"},
      IncludeDirFlag(),
  };
  return flags;
}

constexpr const char* kGraphHelp =
    "usage: srl graph FILE [--run NAME] [--set KEY=VALUE]... [--include-dir DIR]...\n\n"
    "Prints the component graph of one run (world -> sensor -> encoder -> learner -> world,\n"
    "plus evaluation) with the size of every port, as Graphviz DOT.\n\n"
    "examples:\n"
    "  srl graph experiments/pendulum.srl | dot -Tsvg > pendulum.svg\n"
    "  srl graph experiments/fig4_encoders.srl --run fig4_encoders/pca5/seed-0\n\n";

}  // namespace

int RunGraph(const Invocation& in) {
  std::string error;
  const auto flags = ParseFlags(in.args, GraphFlags(), &error);
  if (!flags) {
    in.err << "srl graph: error: " << error << "\n";
    return kExitBadInput;
  }
  if (flags->Has("help")) {
    in.out << kGraphHelp << FlagsHelp(GraphFlags());
    return kExitOk;
  }
  if (flags->positional.size() != 1) {
    in.err << "srl graph: error: expected exactly one experiment file\n" << kGraphHelp;
    return kExitBadInput;
  }
  lang::IncludeOptions includes;
  if (!ReadIncludeOptions(*flags, "graph", &includes, in.err)) return kExitBadInput;
  lang::SourceSet sources;
  LoadResult loaded =
      LoadAndCompile(flags->positional[0], flags->Values("set"), includes, sources, in.err);
  if (!loaded.experiment) return kExitBadInput;
  const lang::RunSpec* chosen = nullptr;
  const std::optional<std::string> wanted = flags->Value("run");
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
