// Claims: each names variants of the experiment (`better` and those in `than`) and a metric.
// Checked once the variants are known, and after expansion for sweeps: a claim compares
// one configuration with another, seed by seed.
#include <algorithm>

#include "lang/checker_internal.h"
#include "lang/str_cat.h"

namespace srl::lang::check {
namespace {

// The setting of `key` when it holds one usable value (not bad, not a sweep), else nullptr.
const Setting* Usable(const Instance& claim, const std::string& key) {
  const auto it = claim.settings.find(key);
  if (it == claim.settings.end() || it->second.bad || it->second.sweep) return nullptr;
  return &it->second;
}

// The names of a reference or a reference list, with where each was written.
std::vector<std::string> NamesOf(const Setting& setting) {
  const FieldValue& value = setting.options.front();
  if (const auto* reference = std::get_if<Reference>(&value.value)) return {reference->name};
  return std::get<std::vector<std::string>>(value.value);
}

// Required keys are written, nothing is swept, every value converted.
bool KeysComplete(const Instance& claim, Context& context) {
  bool ok = true;
  for (const auto& [key, setting] : claim.settings) {
    if (setting.sweep) context.Error(setting.range, StrCat("a claim cannot sweep '", key, "'"));
    if (setting.sweep || setting.bad) ok = false;
  }
  for (const FieldSchema& field : claim.schema->fields) {
    if (!field.required() || claim.settings.count(field.name) > 0) continue;
    context.Error(claim.name_range, StrCat("claim '", claim.name, "' needs '", field.name, "' (",
                                           field.ExpectedText(), ")"));
    ok = false;
  }
  return ok;
}


// `than`: variants, each once, none of them `better` (a variant is not compared with itself).
bool CheckThan(const Setting& than, const Setting* better, const std::vector<std::string>& variants,
               Context& context) {
  const std::vector<std::string> names = NamesOf(than);
  const std::vector<SourceRange> ranges = NameRanges(than, names.size());
  if (names.empty()) context.Error(than.range, "'than' names no variant");
  bool ok = !names.empty();
  const std::string better_name = better ? NamesOf(*better).front() : "";
  for (size_t i = 0; i < names.size(); ++i) {
    const auto first = std::find(names.begin(), names.end(), names[i]) - names.begin();
    if (better && names[i] == better_name) {
      Diagnostic* d = context.Error(
          ranges[i], StrCat("variant '", names[i], "' is both 'better' and in 'than'"));
      if (d) d->notes.push_back({better->range, "'better' names it here"});
      ok = false;
    } else if (static_cast<size_t>(first) != i) {
      Diagnostic* d = context.Error(ranges[i], StrCat("'", names[i], "' is listed twice"));
      if (d) d->notes.push_back({ranges[first], "first listed here"});
      ok = false;
    } else {
      ok = IsVariant(names[i], ranges[i], variants, context) && ok;
    }
  }
  return ok;
}

// `after` is given exactly when the metric is `after`.
bool CheckMetric(const Instance& claim, Context& context) {
  const auto metric = claim.settings.find("metric");
  if (metric != claim.settings.end() && (metric->second.bad || metric->second.sweep)) return false;
  const std::string value = metric == claim.settings.end()
                                ? std::string("final")
                                : std::get<std::string>(metric->second.options.front().value);
  const auto after = claim.settings.find("after");
  if (value == "after" && after == claim.settings.end()) {
    context.Error(metric->second.range,
                  "'metric = after' needs the roll-out count: add e.g. 'after = 100 rollouts'");
    return false;
  }
  if (value != "after" && after != claim.settings.end()) {
    context.Error(after->second.key_range,
                  StrCat("'after' applies only to 'metric = after' (the metric is '", value, "')"));
    return false;
  }
  return true;
}

// The swept keys of a variant's runs ("'components'"), "" when it runs one configuration.
std::string SweptKeys(const std::vector<RunSpec>& runs, const std::string& variant) {
  for (const RunSpec& run : runs) {
    if (run.variant != variant || run.sweep.empty()) continue;
    std::string keys;
    for (const std::string& point : run.sweep) {
      keys += StrCat(keys.empty() ? "'" : ", '", point.substr(0, point.find('=')), "'");
    }
    return keys;
  }
  return "";
}

}  // namespace

std::vector<SourceRange> NameRanges(const Setting& setting, size_t count) {
  if (setting.item_ranges.size() == count) return setting.item_ranges;
  return std::vector<SourceRange>(count, setting.range);  // one name, written without brackets
}

bool IsVariant(const std::string& name, SourceRange range, const std::vector<std::string>& variants,
               Context& context) {
  if (std::find(variants.begin(), variants.end(), name) != variants.end()) return true;
  Diagnostic* d = context.Error(range, StrCat("no variant named '", name, "'"));
  SuggestNote(d, range, name, variants);
  return false;
}

std::vector<ComponentSpec> CheckClaims(const Collected& collected,
                                       const CheckedExperiment& experiment, Context& context) {
  std::vector<ComponentSpec> specs;
  if (collected.claims.empty()) return specs;
  for (const Instance& table : collected.tables) {
    if (table.name != "claims") continue;
    context.Error(table.name_range,
                  "a table named 'claims' would write the files of the claims (claims.md, "
                  "claims.csv); rename it");
  }
  for (const Instance& claim : collected.claims) {
    bool ok = KeysComplete(claim, context);
    if (experiment.variants.empty()) {
      Diagnostic* d = context.Error(
          claim.name_range,
          StrCat("a claim compares variants, and experiment '", experiment.name, "' has none"));
      if (d) {
        d->notes.push_back({SourceRange{},
                            "declare each configuration as a variant; 'variant base {}' runs the "
                            "experiment as the file sets it"});
      }
      continue;
    }
    const Setting* better = Usable(claim, "better");
    if (better) {
      const std::string name = NamesOf(*better).front();
      ok = IsVariant(name, better->range, experiment.variants, context) && ok;
    }
    if (const Setting* than = Usable(claim, "than")) {
      ok = CheckThan(*than, better, experiment.variants, context) && ok;
    }
    ok = CheckMetric(claim, context) && ok;
    if (ok) specs.push_back(MakeComponent(claim));
  }
  return specs;
}

void CheckClaimedVariantsDoNotSweep(const Collected& collected, const CheckedExperiment& experiment,
                                    Context& context) {
  for (const Instance& claim : collected.claims) {
    for (const char* key : {"better", "than"}) {
      const Setting* setting = Usable(claim, key);
      if (!setting) continue;
      const std::vector<std::string> names = NamesOf(*setting);
      const std::vector<SourceRange> ranges = NameRanges(*setting, names.size());
      for (size_t i = 0; i < names.size(); ++i) {
        const std::string swept = SweptKeys(experiment.runs, names[i]);
        if (swept.empty()) continue;
        context.Error(ranges[i], StrCat("variant '", names[i], "' sweeps ", swept,
                                        "; a claim compares variants of one configuration each"));
      }
    }
  }
}

}  // namespace srl::lang::check
