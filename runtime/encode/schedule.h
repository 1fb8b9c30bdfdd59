// When an encoder is (re)trained during a run and on which samples, with which loss weights
// (paper II-A.5 and III-A: trained once, retrained on the recent window, or on all data with
// recency weights).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/encode/encoder.h"

namespace srl::runtime::encode {

enum class RetrainSchedule {
  kOnce,           // trained on the initial roll-outs (iteration 0), then frozen
  kEachIteration,  // retrained every iteration on the last `window_iterations`, warm-started
  kAllData,        // retrained every iteration on all data, recent iterations weighted higher
};
constexpr std::array<Spelling<RetrainSchedule>, 3> Spellings(RetrainSchedule) {
  return {{{RetrainSchedule::kOnce, "once"},
           {RetrainSchedule::kEachIteration, "each_iteration"},
           {RetrainSchedule::kAllData, "all_data"}}};
}

std::string_view ToString(RetrainSchedule schedule);
std::optional<RetrainSchedule> ParseRetrainSchedule(std::string_view text);

/// When and on what a network encoder is retrained (its language keys: TrainingKeys).
struct ScheduleConfig {
  RetrainSchedule schedule = RetrainSchedule::kOnce;
  int window_iterations = 3;
  /// kAllData: weight of the latest iteration's samples, then the one before, ...; the last
  /// entry applies to all older iterations.
  std::vector<double> recency_weights = {3.0, 2.0, 1.0};
};

/// Whether to train when the latest collected batch of roll-outs is number `iteration`
/// (0 = the initial roll-outs, i.e. before the first policy update).
bool ShouldTrain(const ScheduleConfig& config, int iteration);

/// The samples to train on and their loss weights.
struct TrainingSelection {
  std::vector<Eigen::Index> rows;  // indices into the stored samples, ascending
  Eigen::VectorXd weights;         // one per row
};

/// Selects from samples collected at `sample_iteration[i]` (0 = initial roll-outs) when the
/// latest collected iteration is `current_iteration`. kOnce: iteration 0 only; kEachIteration:
/// iterations > current - window, weight 1 (whole iterations: with 30 initial and 10 new
/// roll-outs per iteration the first windows hold 30, 40, 50, then 30 roll-outs); kAllData:
/// every iteration <= current, weighted by recency.
/// @throws std::invalid_argument on an empty window or selection, or bad weights.
TrainingSelection SelectTrainingSamples(const ScheduleConfig& config,
                                        std::span<const int> sample_iteration,
                                        int current_iteration);

/// The selected rows of `all` (actions / next_obs copied when present) with the weights.
TransitionData BuildTrainingSet(const TransitionData& all, const TrainingSelection& selection);

}  // namespace srl::runtime::encode
