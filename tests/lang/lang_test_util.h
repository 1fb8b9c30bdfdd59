// Helpers shared by the language tests: golden files and running the front end on a file.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/frontend.h"
#include "lang/graph_spec.h"
#include "lang/source.h"

namespace srl::lang::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline bool UpdateGolden() {
  const char* value = std::getenv("SRL_UPDATE_GOLDEN");
  return value != nullptr && std::string(value) == "1";
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The front end on `path` (relative to the repository root, where tests run).
struct FrontendResult {
  std::unique_ptr<SourceSet> sources;  // the experiment's ranges point into it
  std::optional<CheckedExperiment> experiment;
  std::string diagnostics;  // rendered, sorted
  bool has_errors = false;
  int diagnostic_count = 0;
};

inline FrontendResult RunFrontend(const std::string& path,
                                  const std::vector<std::string>& overrides = {}) {
  DiagnosticSink sink;
  FrontendResult result;
  result.sources = std::make_unique<SourceSet>();
  result.experiment = LoadExperiment(path, overrides, *result.sources, sink);
  result.diagnostics = RenderAll(sink);
  result.has_errors = sink.has_errors();
  result.diagnostic_count = static_cast<int>(sink.diagnostics().size());
  return result;
}

/// Files of `dir` whose names start with `prefix` and end with `suffix`, sorted.
inline std::vector<std::string> ListFiles(const std::string& dir, const std::string& prefix,
                                          const std::string& suffix) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      paths.push_back(dir + "/" + name);
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace srl::lang::testing
