// The rows of the claims files (results/<experiment>/claims.md and .csv, results/claims.*):
// per claim and compared variant, the seed-paired differences of a metric, two tests and a
// verdict by a fixed rule (docs/batch.md, "Claims").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runtime/report/iteration_record.h"
#include "runtime/report/paired_tests.h"

namespace srl::runtime {

/// What a claim compares per seed (the language's `claim { metric = ...  after = ... }`).
struct ClaimMetric {
  enum class Kind { kFinal, kArea, kAfter };
  Kind kind = Kind::kFinal;
  int after_rollouts = 0;  // kAfter: the roll-outs at which the curves are read
};
/// "final", "area", "after" (reading at `after_rollouts`) -> the metric; nullopt otherwise.
std::optional<ClaimMetric> ParseClaimMetric(const std::string& text, int after_rollouts);
/// "final", "area", "after 100 rollouts".
std::string ClaimMetricText(const ClaimMetric& metric);
/// The metric of one run's curve: FinalReward, AreaUnderCurve or RewardAfterRollouts of
/// summary_table.h; nullopt when the curve has no value for it.
std::optional<double> ClaimMetricValue(const std::vector<IterationRecord>& records,
                                       const ClaimMetric& metric);

/// One run of a compared variant.
struct ClaimRun {
  int seed_index = 0;
  uint64_t seed = 0;
  bool completed = false;  // only completed runs are paired (not failed, not missing)
  std::vector<IterationRecord> records;
};

/// The verdicts, by the fixed rule of ClaimVerdict.
inline constexpr const char* kTooFewSeeds = "too few seeds";
inline constexpr const char* kNoDifference = "no difference";
inline constexpr const char* kReproduced = "reproduced";
inline constexpr const char* kSameDirection = "same direction, not significant";
inline constexpr const char* kContradicted = "contradicted";
inline constexpr const char* kOppositeDirection = "opposite direction, not significant";
/// The smallest number of pairs a verdict is given on.
inline constexpr int kMinClaimPairs = 3;
/// The significance level of the paired t-test.
inline constexpr double kClaimAlpha = 0.05;

/// Fewer than kMinClaimPairs pairs: too few seeds; mean difference exactly 0: no difference;
/// mean > 0 (the paper's direction): reproduced when the paired t-test's p < kClaimAlpha,
/// else same direction, not significant; mean < 0: contradicted when p < kClaimAlpha, else
/// opposite direction, not significant. The Wilcoxon p is reported, not used.
std::string ClaimVerdict(const PairedTest& test);

/// A claim's better variant against one other.
struct ClaimComparison {
  int planned = 0;         // seeds that both variants run
  std::vector<int> seeds;  // the seed indices paired, ascending
  PairedTest test;         // of better - other
  std::string verdict;
};
/// Pairs the runs by seed (RunSpec seed; only completed runs with a value of the metric in
/// both) and compares better - other.
/// @throws std::invalid_argument when a metric value is not finite.
ClaimComparison CompareClaimRuns(const ClaimMetric& metric, const std::vector<ClaimRun>& better,
                                 const std::vector<ClaimRun>& other);

struct ClaimRow {
  std::string experiment, claim, title, paper, better, other;
  std::string metric;  // ClaimMetricText
  ClaimComparison comparison;
};

/// One section per claim (rows of a claim are consecutive): a heading with its name and
/// title, the paper's statement, and a table with a row per compared variant.
std::string ClaimsMarkdownSections(const std::vector<ClaimRow>& rows);
/// One table over every row, with experiment and claim columns, then the verdicts counted
/// and each claim's statement of the paper.
std::string ClaimsMarkdownOverview(const std::vector<ClaimRow>& rows);
/// Header `experiment,claim,title,paper,better,other,metric,n,planned,seeds,mean_difference,
/// std,t_p,wilcoxon_p,verdict`; seeds space-separated; mean and std "%.6f", p "%.6g"; empty
/// cells where a statistic is undefined (std and t_p for n < 2, all for n = 0).
std::string ClaimsCsv(const std::vector<ClaimRow>& rows);

}  // namespace srl::runtime
