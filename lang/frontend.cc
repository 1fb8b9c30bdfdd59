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
  Loader(const IncludeResolver& resolver, SourceSet& sources, DiagnosticSink& sink)
      : resolver_(resolver), sources_(sources), sink_(sink) {}

  // `name` is what diagnostics show, `real` the path opened (canonical for includes).
  void Load(const std::string& name, const std::string& real, SourceRange include_range,
            int depth) {
    const std::string id = Identity(real);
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
    std::optional<SourceFile> file = SourceFile::LoadAs(real, name, &error);
    if (!file) {
      sink_.Error(include_range, error);  // names the resolved path
      return;
    }
    const SourceFile& source = sources_.Add(std::move(*file));
    std::optional<ast::File> tree = ParseFile(source, sink_);
    if (!tree) return;
    stack_.emplace_back(id, name);
    for (const ast::Include& include : tree->includes) {
      // Every step of a chain is checked: an included file's includes are confined too.
      const IncludeTarget target = resolver_.Resolve(name, real, include.path.value);
      if (target.refusal != IncludeRefusal::kNone) {
        Refuse(target.refusal, include.path.value, include.path.range);
        continue;
      }
      Load(target.name, target.real_path, include.path.range, depth + 1);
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
  // Two spellings of one file are one file.
  static std::string Identity(const std::string& name) {
    std::error_code error;
    fs::path canonical = fs::weakly_canonical(name, error);
    return error ? name : canonical.string();
  }

  void Refuse(IncludeRefusal refusal, const std::string& written, SourceRange range) {
    const std::string root = resolver_.RootDisplay();
    std::string message;
    switch (refusal) {
      case IncludeRefusal::kAbsolute:
        message = StrCat("include path '", written, "' is absolute; includes are relative to ",
                         "the including file");
        break;
      case IncludeRefusal::kSymlinkLeavesRoot:
        message = StrCat("include path '", written, "' leads outside the experiment root '", root,
                         "' through a symbolic link");
        break;
      case IncludeRefusal::kUnresolvable:
        message = StrCat("include path '", written, "' cannot be resolved (a symbolic link ",
                         "loop or a folder that cannot be searched)");
        break;
      case IncludeRefusal::kBadCharacter:
        message = "include path contains a NUL character";
        break;
      default:
        message =
            StrCat("include path '", written, "' leads outside the experiment root '", root, "'");
    }
    sink_.Error(range, std::move(message)).notes.push_back({range, resolver_.RuleNote()});
  }

  const IncludeResolver& resolver_;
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
  return LoadExperiment(path, overrides, IncludeOptions{}, sources, sink);
}

std::optional<CheckedExperiment> LoadExperiment(const std::string& path,
                                                const std::vector<std::string>& overrides,
                                                const IncludeOptions& includes, SourceSet& sources,
                                                DiagnosticSink& sink) {
  const int errors_before = sink.error_count();
  for (const std::string& dir : includes.include_dirs)
    if (auto error = IncludeDirError(dir)) sink.Error(SourceRange{}, *error);
  if (sink.error_count() > errors_before) return std::nullopt;
  const IncludeResolver resolver(path, includes);
  Loader loader(resolver, sources, sink);
  loader.Load(path, path, SourceRange{}, 0);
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
