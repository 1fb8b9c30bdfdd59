#include "lang/frontend.h"

#include <deque>
#include <filesystem>
#include <set>

#include "lang/checker.h"
#include "lang/parser.h"
#include "lang/str_cat.h"

namespace srl::lang {
namespace {

namespace fs = std::filesystem;

// Loads files depth first so that included files come before the files including them.
class Loader {
 public:
  Loader(SourceSet& sources, DiagnosticSink& sink) : sources_(sources), sink_(sink) {}

  void Load(const std::string& name, SourceRange include_range, int depth) {
    const std::string id = Identity(name);
    for (size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i].first != id) continue;
      std::string cycle;
      for (size_t j = i; j < stack_.size(); ++j) cycle += StrCat(stack_[j].second, " -> ");
      sink_.Error(include_range, StrCat("include cycle: ", cycle, name));
      return;
    }
    if (done_.count(id)) return;
    if (depth > kMaxIncludeDepth) {
      sink_.Error(include_range,
                  StrCat("includes nest deeper than ", std::to_string(kMaxIncludeDepth), " files"));
      return;
    }
    std::string error;
    std::optional<SourceFile> file = SourceFile::Load(name, &error);
    if (!file) {
      sink_.Error(include_range, error);  // names the resolved path
      return;
    }
    const SourceFile& source = sources_.Add(std::move(*file));
    std::optional<ast::File> tree = ParseFile(source, sink_);
    if (!tree) return;
    stack_.emplace_back(id, name);
    for (const ast::Include& include : tree->includes) {
      Load(Resolve(name, include.path.value), include.path.range, depth + 1);
    }
    stack_.pop_back();
    done_.insert(id);
    trees_.push_back(std::move(*tree));
    order_.push_back(&trees_.back());
  }

  void LoadOverride(const std::string& text) {
    const SourceFile& source = sources_.Add(SourceFile::FromString("<command line>", text));
    std::optional<ast::File> tree = ParseFile(source, sink_);
    if (!tree) return;
    trees_.push_back(std::move(*tree));
    overrides_.push_back(&trees_.back());
  }

  const std::vector<const ast::File*>& order() const { return order_; }
  const std::vector<const ast::File*>& overrides() const { return overrides_; }

 private:
  static std::string Resolve(const std::string& including, const std::string& included) {
    const fs::path path(included);
    if (path.is_absolute()) return path.lexically_normal().string();
    return (fs::path(including).parent_path() / path).lexically_normal().string();
  }

  // Two spellings of one file are one file.
  static std::string Identity(const std::string& name) {
    std::error_code error;
    fs::path canonical = fs::weakly_canonical(name, error);
    return error ? name : canonical.string();
  }

  SourceSet& sources_;
  DiagnosticSink& sink_;
  std::deque<ast::File> trees_;  // stable addresses for the pointers below
  std::vector<const ast::File*> order_, overrides_;
  std::vector<std::pair<std::string, std::string>> stack_;  // (identity, name) being loaded
  std::set<std::string> done_;
};

}  // namespace

std::optional<CheckedExperiment> LoadExperiment(const std::string& path,
                                                const std::vector<std::string>& overrides,
                                                SourceSet& sources, DiagnosticSink& sink) {
  const int errors_before = sink.error_count();
  Loader loader(sources, sink);
  loader.Load(path, SourceRange{}, 0);
  for (const std::string& text : overrides) loader.LoadOverride(text);
  if (sink.error_count() > errors_before || loader.order().empty()) return std::nullopt;
  CheckInput input;
  input.files = loader.order();
  input.overrides = loader.overrides();
  return Check(input, sink);
}

bool DeclaresExperiment(const std::string& path) {
  std::string error;
  std::optional<SourceFile> file = SourceFile::Load(path, &error);
  if (!file) return false;
  DiagnosticSink sink;
  std::optional<ast::File> tree = ParseFile(*file, sink);
  if (!tree) return false;
  for (const ast::Block& block : tree->blocks) {
    if (block.keyword.text == "experiment") return true;
  }
  return false;
}

std::string RenderRunList(const CheckedExperiment& experiment) {
  std::string text;
  for (const RunSpec& run : experiment.runs) {
    text += StrCat(run.name, " ", std::to_string(run.seed), "\n");
  }
  return text;
}

std::string RenderRunConfig(const RunSpec& run) {
  return StrCat("# run ", run.name, "\n# seed ", std::to_string(run.seed), "\n# config ",
                HashHex(Fnv1a64(run.canonical_config)), "\n", run.canonical_config);
}

}  // namespace srl::lang
