// Shared pieces of the checker's passes (checker_*.cc); not part of the public API.
#pragma once

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "lang/ast.h"
#include "lang/checker.h"
#include "lang/diagnostics.h"
#include "lang/graph_spec.h"
#include "lang/schema.h"

namespace srl::lang::check {

/// One key's value as written: a single value, or the options of a sweep.
struct Setting {
  std::vector<FieldValue> options;
  std::vector<std::string> labels;  // compact text of each option, for run names
  bool sweep = false;
  bool bad = false;  // conversion failed (already reported): skip later checks
  SourceRange range;
  SourceRange key_range;
  /// Where each item of a list value was written (a list key, not a sweep): for checks of one
  /// item against other blocks, such as a figure's seed indices against the seed count.
  std::vector<SourceRange> item_ranges;
  int sequence = 0;  // order of application, orders the sweeps
};

/// A block of the experiment, its schema and the keys set so far.
struct Instance {
  std::string keyword, type, name;
  const BlockSchema* schema = nullptr;
  SourceRange range;
  SourceRange name_range;  // name, or keyword when the block has none
  std::map<std::string, Setting> settings;
  int id = 0;  // identity across variant copies (unused-block warnings)
};

struct Variant {
  std::string name;
  SourceRange name_range;
  std::vector<Instance> blocks;
  std::vector<const ast::Entry*> overrides;
};

/// Everything collected from the files before variants are applied.
struct Collected {
  std::vector<Instance> base;  // experiment first, then components in order of definition
  std::vector<Variant> variants;
  std::vector<Instance> tables, figures, claims;
  std::vector<const ast::Entry*> top_level;  // dotted entries outside any block
  bool has_experiment = false;
};

/// Shared state of one check: the sink with de-duplication (variants re-check the same
/// source several times), the schemas and counters.
class Context {
 public:
  Context(DiagnosticSink& sink, const std::vector<BlockSchema>& schemas)
      : sink_(sink), schemas_(schemas) {}
  /// nullptr if the same message at the same place was reported before.
  Diagnostic* Error(SourceRange range, const std::string& message);
  Diagnostic* Warning(SourceRange range, const std::string& message);
  /// Moves diagnostics of a scratch sink into this one, de-duplicated.
  void Forward(const DiagnosticSink& scratch);
  /// A block left out after an error (unknown kind, no name): references to its name and
  /// counts of its keyword are not reported again.
  void NoteDropped(const std::string& keyword, const std::string& name) {
    dropped_keywords_.insert(keyword);
    if (!name.empty()) dropped_names_.insert(name);
  }
  bool WasDropped(const std::string& name) const { return dropped_names_.count(name) > 0; }
  bool KeywordDropped(const std::string& keyword) const {
    return dropped_keywords_.count(keyword) > 0;
  }
  int NextSequence() { return ++sequence_; }
  int NextId() { return ++id_; }
  int errors() const { return errors_; }
  const std::vector<BlockSchema>& schemas() const { return schemas_; }

 private:
  Diagnostic* Add(bool error, SourceRange range, const std::string& message);
  DiagnosticSink& sink_;
  const std::vector<BlockSchema>& schemas_;
  std::set<std::tuple<const SourceFile*, uint32_t, uint32_t, bool, std::string>> seen_;
  std::set<std::string> dropped_names_, dropped_keywords_;
  int sequence_ = 0;
  int id_ = 0;
  int errors_ = 0;
};

/// "did you mean 'x'?" note, when a close candidate exists.
/// Where each of `count` names of a reference (list) setting was written: its items' ranges,
/// or the setting's range for each when it was written without brackets.
std::vector<SourceRange> NameRanges(const Setting& setting, size_t count);
/// True when `name` is one of `variants`; otherwise an error at `range` with a suggestion.
bool IsVariant(const std::string& name, SourceRange range, const std::vector<std::string>& variants,
               Context& context);
void SuggestNote(Diagnostic* diagnostic, SourceRange range, const std::string& word,
                 const std::vector<std::string>& candidates);
/// The source text of a range (empty for invalid ranges).
std::string SourceText(SourceRange range);

// checker_values.cc: a value against its field's schema (types, units, ranges, sweeps).
Setting ConvertSetting(const ast::Value& value, const FieldSchema& field, Context& context);

// checker_collect.cc: blocks, kinds, names, keys of every file; variants.
Collected Collect(const CheckInput& input, Context& context);
/// Applies `block.key = value` to the block set (by name, or by keyword when unique).
/// Returns false if no block of the set matches; that is reported unless `absent_ok`
/// (command-line overrides may concern blocks that only some variants have).
bool ApplyOverride(const ast::Entry& entry, std::vector<Instance>& blocks, Context& context,
                   bool absent_ok = false);

// checker_expand.cc: one variant's block set -> validation, then runs.
struct RunPlan {
  std::string variant;  // empty without variants
  std::vector<Instance> blocks;
  bool valid = false;
  int64_t run_count = 0;
};
/// Required keys, references, one world and one learner; sets plan.valid and run_count.
void ValidatePlan(RunPlan& plan, Context& context);
/// Expands a valid plan into runs; records the ids of the blocks used.
void ExpandPlan(const RunPlan& plan, const std::string& experiment, std::vector<RunSpec>& runs,
                std::set<int>& used_ids);
/// Fills a ComponentSpec from an instance with the given option per swept key.
ComponentSpec MakeComponent(const Instance& instance,
                            const std::map<std::string, size_t>& chosen = {});

// checker_claims.cc: claim blocks against the experiment's variants.
/// The specs of the claims that check (keys, variant names, metric); errors are reported,
/// and so is a table named 'claims' beside claims (its files would be the claims' files).
std::vector<ComponentSpec> CheckClaims(const Collected& collected,
                                       const CheckedExperiment& experiment, Context& context);
/// After expansion: a variant a claim names runs one configuration (no sweep point).
void CheckClaimedVariantsDoNotSweep(const Collected& collected, const CheckedExperiment& experiment,
                                    Context& context);

}  // namespace srl::lang::check
