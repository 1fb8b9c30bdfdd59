// Front-end cost on a generated 10,000-line experiment file: the base world, camera and
// learner, then 1,247 variants of 8 lines each (a replaced encoder block and overrides), so
// the checker also expands 1,247 runs. Cost model: every phase is linear in the input; the
// expansion copies each run's resolved components (~60 fields), ~1e5 field copies in all.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lang/diagnostics.h"
#include "lang/frontend.h"
#include "lang/parser.h"
#include "lang/source.h"
#include "runtime/kinds/catalog.h"

namespace {

std::string GeneratedExperiment(int variants) {
  std::string text =
      "experiment big {\n  seeds = 1\n  iterations = 20\n}\n\n"
      "world pendulum {\n  length = 0.5 m\n  mass = 10 kg\n  dt = 50 ms\n}\n\n"
      "sensor camera {\n  sees = pendulum\n  resolution = 20 x 20\n  blur = 20 %\n}\n\n"
      "encoder enc : vae {\n  input = camera\n  latent = 5\n}\n\n"
      "learner npreps {\n  features = enc\n  epsilon = 0.5\n}\n\n";
  for (int v = 0; v < variants; ++v) {
    const std::string latent = std::to_string(2 + v % 8);
    text += "variant v" + std::to_string(v) + " {\n  encoder enc : vae {\n    input = camera\n" +
            "    latent = " + latent + "\n    hidden = [" + std::to_string(64 + v % 448) +
            "]\n  }\n  npreps.epsilon = 0." + std::to_string(1 + v % 9) + "\n}\n";
  }
  return text;
}

int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

void BM_LexAndParse10kLines(benchmark::State& state) {
  const std::string text = GeneratedExperiment(1247);
  const srl::lang::SourceFile file = srl::lang::SourceFile::FromString("big.srl", text);
  for (auto _ : state) {
    srl::lang::DiagnosticSink sink;
    auto tree = srl::lang::ParseFile(file, sink);
    benchmark::DoNotOptimize(tree);
    if (!tree) state.SkipWithError("parse failed");
  }
  state.counters["lines"] = CountLines(text);
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_LexAndParse10kLines)->Unit(benchmark::kMillisecond);

void BM_Check10kLines(benchmark::State& state) {
  const std::string text = GeneratedExperiment(1247);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "srl-bench-big.srl";
  std::ofstream(path) << text;
  for (auto _ : state) {
    srl::lang::SourceSet sources;
    srl::lang::DiagnosticSink sink;
    auto experiment = srl::lang::LoadExperiment(path.string(), {}, sources, sink);
    if (!experiment) {
      state.SkipWithError(srl::lang::RenderAll(sink).c_str());
      break;
    }
    state.counters["runs"] = static_cast<double>(experiment->runs.size());
    benchmark::DoNotOptimize(experiment);
  }
  state.counters["lines"] = CountLines(text);
  std::filesystem::remove(path);
}
BENCHMARK(BM_Check10kLines)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  srl::runtime::InstallComponentKinds();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
