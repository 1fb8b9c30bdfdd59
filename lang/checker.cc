// Check(): collect the blocks, apply top-level, variant and command-line overrides, validate
// every variant, bound the expansion, check tables, figures and claims, expand, and warn
// about blocks no run uses.
#include "lang/checker.h"

#include <algorithm>
#include <map>
#include <set>

#include "lang/checker_internal.h"
#include "lang/str_cat.h"

namespace srl::lang {
namespace {

using check::Context;
using check::Instance;
using check::RunPlan;
using check::Setting;

// A variant's copy of the base: blocks replaced by name (same keyword) or added, then its
// dotted overrides, then the command line.
RunPlan MakePlan(const std::vector<Instance>& base, const check::Variant* variant,
                 const std::vector<const ast::Entry*>& command_line,
                 std::set<const ast::Entry*>& applied, Context& context) {
  RunPlan plan;
  plan.blocks = base;
  if (variant) {
    plan.variant = variant->name;
    for (const Instance& block : variant->blocks) {
      Instance* existing = nullptr;
      for (Instance& b : plan.blocks) {
        if (b.name == block.name) existing = &b;
      }
      if (!existing) {
        plan.blocks.push_back(block);
      } else if (existing->keyword != block.keyword) {
        Diagnostic* d =
            context.Error(block.name_range, StrCat("'", block.name, "' is a ", existing->keyword,
                                                   "; a variant can only replace it with another ",
                                                   existing->keyword));
        if (d) d->notes.push_back({existing->name_range, "defined here"});
      } else {
        *existing = block;
      }
    }
    for (const ast::Entry* entry : variant->overrides) {
      check::ApplyOverride(*entry, plan.blocks, context);
    }
  }
  for (const ast::Entry* entry : command_line) {
    if (check::ApplyOverride(*entry, plan.blocks, context, /*absent_ok=*/true)) {
      applied.insert(entry);
    }
  }
  return plan;
}

// Variants of fig4 may each add another encoder: a command-line override is an error only
// if no variant has its block.
std::vector<RunPlan> MakePlans(check::Collected& collected, const CheckInput& input,
                               Context& context) {
  std::vector<const ast::Entry*> command_line;
  for (const ast::File* file : input.overrides) {
    for (const ast::Entry& entry : file->entries) command_line.push_back(&entry);
  }
  std::set<const ast::Entry*> applied;
  std::vector<RunPlan> plans;
  if (collected.variants.empty()) {
    plans.push_back(MakePlan(collected.base, nullptr, command_line, applied, context));
  }
  for (const check::Variant& variant : collected.variants) {
    plans.push_back(MakePlan(collected.base, &variant, command_line, applied, context));
  }
  for (const ast::Entry* entry : command_line) {
    if (applied.count(entry)) continue;
    std::vector<Instance> blocks = collected.base;
    check::ApplyOverride(*entry, blocks, context);
  }
  return plans;
}

void CheckOverrideFiles(const CheckInput& input, Context& context) {
  for (const ast::File* file : input.overrides) {
    for (const ast::Block& block : file->blocks) {
      context.Error(block.range, "an override is written 'block.key=value'");
    }
    for (const ast::Include& include : file->includes) {
      context.Error(include.range, "an override is written 'block.key=value'");
    }
  }
}

// A figure's variant reference (`latent_of`, `diagnostics_of`): a variant of the experiment,
// and given when the figure's kind needs it. Returns the variant named, "" when none is.
std::string CheckVariantReference(const Instance& instance, const ComponentSpec& spec,
                                  const std::string& key, const std::string& kind,
                                  const std::vector<std::string>& variants, Context& context) {
  const FieldValue& reference = spec.fields.at(key);
  const std::string& name = std::get<Reference>(reference.value).name;
  if (!name.empty() && std::find(variants.begin(), variants.end(), name) == variants.end()) {
    Diagnostic* d = context.Error(reference.range, StrCat("no variant named '", name, "'"));
    check::SuggestNote(d, reference.range, name, variants);
    return "";
  }
  // Without variants a diagnostics figure shows the experiment's own runs.
  const bool optional = kind == "diagnostics" && variants.empty();
  if (spec.Symbol("kind") == kind && name.empty() && !optional) {
    context.Error(instance.name_range, StrCat("a figure of kind '", kind, "' needs '", key, "'"));
  }
  return name;
}

// The `seeds` of a diagnostics figure: each a seed of its variant, and each once.
void CheckFigureSeeds(const Instance& figure, const std::string& variant, int64_t seed_count,
                      Context& context) {
  const auto it = figure.settings.find("seeds");
  if (it == figure.settings.end() || it->second.bad || it->second.sweep) return;
  const Setting& setting = it->second;
  const auto& seeds = std::get<std::vector<int64_t>>(setting.options.front().value);
  if (setting.item_ranges.size() != seeds.size()) return;
  const std::string count = seed_count == 1 ? "1 seed (0)"
                                            : StrCat(std::to_string(seed_count), " seeds (0 to ",
                                                     std::to_string(seed_count - 1), ")");
  for (size_t i = 0; i < seeds.size(); ++i) {
    const std::string seed = std::to_string(seeds[i]);
    if (seeds[i] >= seed_count) {
      context.Error(setting.item_ranges[i],
                    StrCat("seed ", seed, " is out of range: ",
                           variant.empty() ? std::string("the experiment")
                                           : StrCat("variant '", variant, "'"),
                           " has ", count));
      continue;
    }
    const size_t first =
        static_cast<size_t>(std::find(seeds.begin(), seeds.end(), seeds[i]) - seeds.begin());
    if (first == i) continue;
    Diagnostic* d =
        context.Error(setting.item_ranges[i], StrCat("seed ", seed, " is listed twice"));
    if (d) d->notes.push_back({setting.item_ranges[first], "first listed here"});
  }
}

// The `variants` of a curves figure: each a variant of the experiment, each once, and no
// more than 3 (a variant draws two series, its stochastic and its mean policy).
void CheckFigureVariants(const Instance& figure, const ComponentSpec& spec,
                         const std::vector<std::string>& variants, Context& context) {
  const auto it = figure.settings.find("variants");
  if (it == figure.settings.end() || it->second.bad || it->second.sweep) return;
  const Setting& setting = it->second;
  if (spec.Symbol("kind") != "curves") {
    context.Error(setting.range, "'variants' selects the curves of a figure of kind 'curves'");
    return;
  }
  const auto& names = std::get<std::vector<std::string>>(setting.options.front().value);
  const std::vector<SourceRange> ranges = check::NameRanges(setting, names.size());
  if (names.empty()) context.Error(setting.range, "'variants' names no variant");
  constexpr size_t kMaxCurveVariants = 3;
  if (names.size() > kMaxCurveVariants) {
    context.Error(setting.range,
                  StrCat("a curves figure draws at most ", std::to_string(kMaxCurveVariants),
                         " variants (6 series), not ", std::to_string(names.size()),
                         ": split it into several figures"));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    const auto first = std::find(names.begin(), names.end(), names[i]) - names.begin();
    if (static_cast<size_t>(first) != i) {
      Diagnostic* d = context.Error(ranges[i], StrCat("'", names[i], "' is listed twice"));
      if (d) d->notes.push_back({ranges[first], "first listed here"});
    } else {
      check::IsVariant(names[i], ranges[i], variants, context);
    }
  }
}

// A table or figure block; `variant_seeds` is the seed count of every variant.
ComponentSpec MakeOutput(const Instance& instance, const std::vector<std::string>& variants,
                         const std::map<std::string, int64_t>& variant_seeds, Context& context) {
  for (const auto& [key, setting] : instance.settings) {
    if (setting.sweep) {
      context.Error(setting.range, StrCat("a ", instance.keyword, " cannot sweep '", key, "'"));
    }
  }
  ComponentSpec spec = check::MakeComponent(instance);
  if (instance.keyword != "figure") return spec;
  CheckVariantReference(instance, spec, "latent_of", "latent", variants, context);
  CheckFigureVariants(instance, spec, variants, context);
  const std::string diagnosed =
      CheckVariantReference(instance, spec, "diagnostics_of", "diagnostics", variants, context);
  // Only an experiment without variants has an entry for "" (a missing reference is
  // diagnosed above).
  const auto seeds = variant_seeds.find(diagnosed);
  if (spec.Symbol("kind") == "diagnostics" && seeds != variant_seeds.end()) {
    CheckFigureSeeds(instance, diagnosed, seeds->second, context);
  }
  return spec;
}

// Only blocks of the main file: an included file is a library, not every part of it is used.
void WarnUnused(const check::Collected& collected, const std::set<int>& used,
                const SourceFile* main_file, Context& context) {
  auto warn = [&](const Instance& block) {
    if (block.keyword != "sensor" && block.keyword != "encoder") return;
    if (block.range.file != main_file) return;
    if (used.count(block.id)) return;
    context.Warning(block.name_range,
                    StrCat(block.keyword, " '", block.name, "' is not used by any run"));
  };
  for (const Instance& block : collected.base) warn(block);
  for (const check::Variant& variant : collected.variants) {
    for (const Instance& block : variant.blocks) warn(block);
  }
}

const Instance* FindKeyword(const std::vector<Instance>& blocks, const std::string& keyword) {
  for (const Instance& block : blocks) {
    if (block.keyword == keyword) return &block;
  }
  return nullptr;
}

// The seed count of every variant as the files set it. The seeds a figure lists are checked
// against it, not against a command line's count: one that cuts the seeds (`srl batch
// --quick`) leaves the seeds beyond its count out of the figure (runtime/batch/plan.cc).
std::map<std::string, int64_t> SeedCountsOfTheFiles(const check::Collected& collected,
                                                    Context& context) {
  std::map<std::string, int64_t> counts;
  std::set<const ast::Entry*> applied;
  auto count = [&](const check::Variant* variant) {
    const RunPlan plan = MakePlan(collected.base, variant, {}, applied, context);
    counts[plan.variant] =
        check::MakeComponent(*FindKeyword(plan.blocks, "experiment")).Integer("seeds");
  };
  if (collected.variants.empty()) count(nullptr);
  for (const check::Variant& variant : collected.variants) count(&variant);
  return counts;
}

}  // namespace

std::optional<CheckedExperiment> Check(const CheckInput& input, DiagnosticSink& sink,
                                       const std::vector<BlockSchema>& schemas) {
  Context context(sink, schemas);
  check::Collected collected = check::Collect(input, context);
  CheckOverrideFiles(input, context);
  const SourceFile* main_file = input.files.empty() ? nullptr : input.files.back()->source;
  if (!collected.has_experiment) {
    context.Error(SourceRange{main_file, 0, 0}, "no experiment block");
    return std::nullopt;
  }
  if (!FindKeyword(collected.base, "evaluate")) {
    Instance evaluate;
    evaluate.keyword = evaluate.name = "evaluate";
    evaluate.schema = FindSchema("evaluate", "", schemas);
    evaluate.id = context.NextId();
    collected.base.push_back(std::move(evaluate));
  }
  for (const ast::Entry* entry : collected.top_level) {
    check::ApplyOverride(*entry, collected.base, context);
  }
  std::vector<RunPlan> plans = MakePlans(collected, input, context);
  int64_t total = 0;
  for (RunPlan& plan : plans) {
    check::ValidatePlan(plan, context);
    total = std::min<int64_t>(total + plan.run_count, kMaxRuns * 1000);
  }
  const Instance& experiment = *FindKeyword(collected.base, "experiment");
  if (total > kMaxRuns) {
    context.Error(experiment.name_range,
                  StrCat("experiment '", experiment.name, "' expands into ",
                         total >= kMaxRuns * 1000 ? "more than 10000000" : std::to_string(total),
                         " runs; the limit is ", std::to_string(kMaxRuns)));
  }
  CheckedExperiment result;
  result.name = experiment.name;
  result.file = main_file ? main_file->name() : "";
  result.description = check::MakeComponent(experiment).Symbol("description");
  for (const check::Variant& variant : collected.variants) result.variants.push_back(variant.name);
  // Only a diagnostics figure lists seeds; the plans are built again only if there is one.
  const bool lists_seeds =
      std::any_of(collected.figures.begin(), collected.figures.end(), [](const Instance& figure) {
        return check::MakeComponent(figure).Symbol("kind") == "diagnostics";
      });
  const std::map<std::string, int64_t> variant_seeds =
      lists_seeds ? SeedCountsOfTheFiles(collected, context) : std::map<std::string, int64_t>{};
  for (const Instance& table : collected.tables) {
    result.tables.push_back(MakeOutput(table, result.variants, variant_seeds, context));
  }
  for (const Instance& figure : collected.figures) {
    result.figures.push_back(MakeOutput(figure, result.variants, variant_seeds, context));
  }
  result.claims = check::CheckClaims(collected, result, context);
  if (context.errors() > 0) return std::nullopt;
  std::set<int> used;
  for (const RunPlan& plan : plans) check::ExpandPlan(plan, result.name, result.runs, used);
  WarnUnused(collected, used, main_file, context);
  check::CheckClaimedVariantsDoNotSweep(collected, result, context);
  if (context.errors() > 0) return std::nullopt;
  return result;
}

}  // namespace srl::lang
