// First pass: every block of every file is classified (keyword, kind, name), its keys are
// checked against the schema, and variants and dotted overrides are collected.
#include <algorithm>

#include "lang/checker_internal.h"
#include "lang/spelling.h"
#include "lang/str_cat.h"

namespace srl::lang::check {

Diagnostic* Context::Add(bool error, SourceRange range, const std::string& message) {
  auto key = std::make_tuple(range.file, range.begin, range.end, error, message);
  if (!seen_.insert(key).second) return nullptr;
  if (error) {
    ++errors_;
    return &sink_.Error(range, message);
  }
  return &sink_.Warning(range, message);
}

Diagnostic* Context::Error(SourceRange range, const std::string& message) {
  return Add(true, range, message);
}

Diagnostic* Context::Warning(SourceRange range, const std::string& message) {
  return Add(false, range, message);
}

void Context::Forward(const DiagnosticSink& scratch) {
  for (const Diagnostic& d : scratch.diagnostics()) {
    Diagnostic* copy = Add(d.severity == Severity::kError, d.range, d.message);
    if (copy) copy->notes = d.notes;
  }
}

void SuggestNote(Diagnostic* diagnostic, SourceRange range, const std::string& word,
                 const std::vector<std::string>& candidates) {
  if (!diagnostic) return;
  if (std::optional<std::string> match = ClosestMatch(word, candidates)) {
    diagnostic->notes.push_back({range, StrCat("did you mean '", *match, "'?")});
  }
}

std::string SourceText(SourceRange range) {
  if (!range.valid() || range.end < range.begin) return "";
  return std::string(range.file->text().substr(range.begin, range.end - range.begin));
}

namespace {

bool AllowedInVariant(const std::string& keyword) {
  return keyword != "experiment" && keyword != "table" && keyword != "figure" &&
         keyword != "claim" && keyword != "variant";
}

std::string Article(const std::string& word) {
  const bool vowel = !word.empty() && std::string("aeiou").find(word[0]) != std::string::npos;
  return StrCat(vowel ? "an " : "a ", word);
}

// Keyword, kind and name of a block; nullopt (after reporting) if its kind is unknown.
std::optional<Instance> Classify(const ast::Block& block, Context& context) {
  Instance instance;
  instance.keyword = block.keyword.text;
  instance.range = block.range;
  instance.name_range = block.name ? block.name->range : block.keyword.range;
  instance.id = context.NextId();
  const std::string& keyword = instance.keyword;
  if (KeywordHasType(keyword, context.schemas())) {
    const std::vector<std::string> types = TypesOf(keyword, context.schemas());
    if (!block.name) {
      std::string kinds;
      for (const std::string& t : types) kinds += StrCat(kinds.empty() ? "" : ", ", t);
      context.Error(block.keyword.range,
                    StrCat(Article(keyword), " block needs a kind (", kinds, ")"));
      return std::nullopt;
    }
    instance.name = block.name->text;
    const ast::Identifier& type = block.type ? *block.type : *block.name;
    instance.type = type.text;
    instance.schema = FindSchema(keyword, instance.type, context.schemas());
    if (!instance.schema) {
      Diagnostic* d =
          context.Error(type.range, StrCat("unknown ", keyword, " kind '", type.text, "'"));
      SuggestNote(d, type.range, type.text, types);
      return std::nullopt;
    }
    return instance;
  }
  instance.schema = FindSchema(keyword, "", context.schemas());
  if (!instance.schema) {
    // Top-level blocks are screened before; blocks nested in a variant arrive here.
    const std::vector<std::string> keywords = BlockKeywords(context.schemas());
    Diagnostic* d =
        context.Error(block.keyword.range, StrCat("unknown block keyword '", keyword, "'"));
    SuggestNote(d, block.keyword.range, keyword, keywords);
    return std::nullopt;
  }
  if (block.type) {
    context.Error(block.type->range, StrCat(keyword, " blocks have no kind"));
  }
  if (keyword == "evaluate") {
    if (block.name) context.Error(block.name->range, "an evaluate block has no name");
    instance.name = "evaluate";
  } else if (!block.name) {
    context.Error(block.keyword.range, StrCat(Article(keyword), " block needs a name"));
    return std::nullopt;
  } else {
    instance.name = block.name->text;
  }
  return instance;
}

void CollectEntries(const ast::Block& block, Instance& instance, Context& context) {
  for (const ast::Entry& entry : block.entries) {
    if (entry.path.size() != 1) {
      context.Error(entry.path.front().range,
                    StrCat("dotted key '", entry.DottedPath(),
                           "' is only allowed in a variant or at the top level"));
      continue;
    }
    const ast::Identifier& key = entry.path.front();
    const FieldSchema* field = instance.schema->Find(key.text);
    if (!field) {
      Diagnostic* d = context.Error(
          key.range, StrCat("unknown key '", key.text, "' in ", instance.schema->Title()));
      SuggestNote(d, key.range, key.text, instance.schema->FieldNames());
      continue;
    }
    auto previous = instance.settings.find(key.text);
    if (previous != instance.settings.end()) {
      Diagnostic* d = context.Error(key.range, StrCat("duplicate key '", key.text, "'"));
      if (d) d->notes.push_back({previous->second.key_range, "first set here"});
      continue;
    }
    Setting setting = ConvertSetting(entry.value, *field, context);
    setting.key_range = key.range;
    setting.sequence = context.NextSequence();
    instance.settings.emplace(key.text, std::move(setting));
  }
  for (const ast::Block& nested : block.blocks) {
    context.Error(nested.keyword.range,
                  StrCat("blocks cannot be nested inside ", Article(instance.keyword), " block"));
  }
}

std::optional<Instance> ClassifyOrDrop(const ast::Block& block, Context& context) {
  std::optional<Instance> instance = Classify(block, context);
  if (!instance) context.NoteDropped(block.keyword.text, block.name ? block.name->text : "");
  return instance;
}

std::optional<Instance> MakeInstance(const ast::Block& block, Context& context) {
  std::optional<Instance> instance = ClassifyOrDrop(block, context);
  if (instance) CollectEntries(block, *instance, context);
  return instance;
}

// Names must be unique within a namespace; the note points at the first definition.
bool ClaimName(std::map<std::string, SourceRange>& names, const Instance& instance,
               Context& context) {
  auto [it, inserted] = names.emplace(instance.name, instance.name_range);
  if (inserted) return true;
  Diagnostic* d =
      context.Error(instance.name_range, StrCat("duplicate block name '", instance.name, "'"));
  if (d) d->notes.push_back({it->second, "first defined here"});
  return false;
}

void CollectVariant(const ast::Block& block, Collected& out,
                    std::map<std::string, SourceRange>& variant_names, Context& context) {
  std::optional<Instance> header = Classify(block, context);
  if (!header) return;
  if (!ClaimName(variant_names, *header, context)) return;
  Variant variant;
  variant.name = header->name;
  variant.name_range = header->name_range;
  std::map<std::string, SourceRange> paths;
  for (const ast::Entry& entry : block.entries) {
    if (entry.path.size() < 2) {
      context.Error(entry.path.front().range,
                    StrCat("an entry of a variant overrides a block: write 'block.",
                           entry.path.front().text, " = ...'"));
      continue;
    }
    auto [it, inserted] = paths.emplace(entry.DottedPath(), entry.path.front().range);
    if (!inserted) {
      Diagnostic* d = context.Error(entry.path.front().range,
                                    StrCat("duplicate key '", entry.DottedPath(), "'"));
      if (d) d->notes.push_back({it->second, "first set here"});
      continue;
    }
    variant.overrides.push_back(&entry);
  }
  std::map<std::string, SourceRange> block_names;
  for (const ast::Block& nested : block.blocks) {
    if (!AllowedInVariant(nested.keyword.text) &&
        FindSchema(nested.keyword.text, "", context.schemas())) {
      context.Error(nested.keyword.range,
                    StrCat(Article(nested.keyword.text), " block cannot appear inside a variant"));
      continue;
    }
    std::optional<Instance> instance = ClassifyOrDrop(nested, context);
    if (!instance) continue;
    CollectEntries(nested, *instance, context);
    if (ClaimName(block_names, *instance, context)) variant.blocks.push_back(std::move(*instance));
  }
  out.variants.push_back(std::move(variant));
}

// The dotted entries outside any block, each path once per file.
void CollectTopLevelEntries(const ast::File& file, Collected& out, Context& context) {
  std::map<std::string, SourceRange> paths;
  for (const ast::Entry& entry : file.entries) {
    auto [it, inserted] = paths.emplace(entry.DottedPath(), entry.path.front().range);
    if (!inserted) {
      Diagnostic* d = context.Error(entry.path.front().range,
                                    StrCat("duplicate key '", entry.DottedPath(), "'"));
      if (d) d->notes.push_back({it->second, "first set here"});
      continue;
    }
    out.top_level.push_back(&entry);
  }
}

}  // namespace

Collected Collect(const CheckInput& input, Context& context) {
  Collected out;
  std::map<std::string, SourceRange> names, variant_names, output_names, claim_names;
  std::optional<SourceRange> experiment_range;
  const std::vector<std::string> keywords = BlockKeywords(context.schemas());
  for (const ast::File* file : input.files) {
    for (const ast::Block& block : file->blocks) {
      const std::string& keyword = block.keyword.text;
      if (std::find(keywords.begin(), keywords.end(), keyword) == keywords.end()) {
        Diagnostic* d =
            context.Error(block.keyword.range, StrCat("unknown block keyword '", keyword, "'"));
        SuggestNote(d, block.keyword.range, keyword, keywords);
        continue;
      }
      if (keyword == "variant") {
        CollectVariant(block, out, variant_names, context);
        continue;
      }
      std::optional<Instance> instance = MakeInstance(block, context);
      if (!instance) continue;
      if (keyword == "experiment") {
        if (experiment_range) {
          Diagnostic* d =
              context.Error(instance->name_range, "a file has exactly one experiment block");
          if (d) d->notes.push_back({*experiment_range, "first experiment block here"});
          continue;
        }
        experiment_range = instance->name_range;
        out.has_experiment = true;
        out.base.push_back(std::move(*instance));  // its name is in a namespace of its own
        continue;
      }
      if (keyword == "table" || keyword == "figure") {
        if (ClaimName(output_names, *instance, context)) {
          (keyword == "table" ? out.tables : out.figures).push_back(std::move(*instance));
        }
        continue;
      }
      if (keyword == "claim") {
        if (ClaimName(claim_names, *instance, context)) out.claims.push_back(std::move(*instance));
        continue;
      }
      if (ClaimName(names, *instance, context)) out.base.push_back(std::move(*instance));
    }
    CollectTopLevelEntries(*file, out, context);
  }
  return out;
}

bool ApplyOverride(const ast::Entry& entry, std::vector<Instance>& blocks, Context& context,
                   bool absent_ok) {
  if (entry.path.size() != 2) {
    context.Error(entry.range, StrCat("an override names a block and a key, e.g. "
                                      "'encoder.latent', not '",
                                      entry.DottedPath(), "'"));
    return true;
  }
  const ast::Identifier& target = entry.path[0];
  const ast::Identifier& key = entry.path[1];
  Instance* found = nullptr;
  int keyword_matches = 0;
  std::vector<std::string> candidates;
  for (Instance& block : blocks) {
    if (block.name == target.text && (!found || found->keyword == "experiment")) found = &block;
    candidates.push_back(block.name);
    candidates.push_back(block.keyword);
  }
  if (!found) {
    for (Instance& block : blocks) {
      if (block.keyword != target.text) continue;
      ++keyword_matches;
      found = &block;
    }
  }
  if (!found) {
    if (absent_ok) return false;
    Diagnostic* d =
        context.Error(target.range, StrCat("no block named '", target.text, "' to override"));
    SuggestNote(d, target.range, target.text, candidates);
    return false;
  }
  if (keyword_matches > 1) {
    context.Error(target.range, StrCat("'", target.text, "' is ambiguous: there are ",
                                       std::to_string(keyword_matches), " ", target.text,
                                       " blocks; name one of them"));
    return true;
  }
  const FieldSchema* field = found->schema->Find(key.text);
  if (!field) {
    Diagnostic* d = context.Error(
        key.range, StrCat("unknown key '", key.text, "' in ", found->schema->Title()));
    SuggestNote(d, key.range, key.text, found->schema->FieldNames());
    return true;
  }
  Setting setting = ConvertSetting(entry.value, *field, context);
  setting.key_range = key.range;
  setting.sequence = context.NextSequence();
  found->settings[key.text] = std::move(setting);
  return true;
}

}  // namespace srl::lang::check
