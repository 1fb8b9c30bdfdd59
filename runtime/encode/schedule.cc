#include "runtime/encode/schedule.h"

#include <stdexcept>
#include <string>

namespace srl::runtime::encode {

std::string_view ToString(RetrainSchedule schedule) { return EnumName(schedule); }

std::optional<RetrainSchedule> ParseRetrainSchedule(std::string_view text) {
  return EnumFromName<RetrainSchedule>(text);
}

bool ShouldTrain(const ScheduleConfig& config, int iteration) {
  return config.schedule != RetrainSchedule::kOnce || iteration == 0;
}

namespace {

double WeightOf(const ScheduleConfig& config, int age) {
  if (config.schedule != RetrainSchedule::kAllData) return 1.0;
  const auto& weights = config.recency_weights;
  return weights[std::min<size_t>(static_cast<size_t>(age), weights.size() - 1)];
}

bool Selected(const ScheduleConfig& config, int age) {
  if (age < 0) return false;  // collected after the current iteration
  switch (config.schedule) {
    case RetrainSchedule::kOnce:
      return true;  // filtered to iteration 0 by the caller
    case RetrainSchedule::kEachIteration:
      return age < config.window_iterations;
    case RetrainSchedule::kAllData:
      return true;
  }
  return false;
}

}  // namespace

TrainingSelection SelectTrainingSamples(const ScheduleConfig& config,
                                        std::span<const int> sample_iteration,
                                        int current_iteration) {
  if (config.window_iterations <= 0) {
    throw std::invalid_argument("encode.schedule: window must be at least 1 iteration");
  }
  if (config.schedule == RetrainSchedule::kAllData) {
    if (config.recency_weights.empty()) {
      throw std::invalid_argument("encode.schedule: recency_weights must not be empty");
    }
    for (double w : config.recency_weights) {
      if (!(w >= 0.0)) throw std::invalid_argument("encode.schedule: weights must be >= 0");
    }
  }
  // kOnce trains on the initial roll-outs whatever the current iteration.
  const int reference = config.schedule == RetrainSchedule::kOnce ? 0 : current_iteration;
  TrainingSelection selection;
  std::vector<double> weights;
  for (size_t i = 0; i < sample_iteration.size(); ++i) {
    const int age = reference - sample_iteration[i];
    if (config.schedule == RetrainSchedule::kOnce && age != 0) continue;
    if (!Selected(config, age)) continue;
    selection.rows.push_back(static_cast<Eigen::Index>(i));
    weights.push_back(WeightOf(config, age));
  }
  if (selection.rows.empty()) {
    throw std::invalid_argument("encode.schedule: no samples to train on at iteration " +
                                std::to_string(current_iteration));
  }
  selection.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), weights.size());
  return selection;
}

TransitionData BuildTrainingSet(const TransitionData& all, const TrainingSelection& selection) {
  TransitionData out;
  out.obs = all.obs(selection.rows, Eigen::all);
  if (all.actions.size() > 0) out.actions = all.actions(selection.rows, Eigen::all);
  if (all.next_obs.size() > 0) out.next_obs = all.next_obs(selection.rows, Eigen::all);
  out.weights = selection.weights;
  if (all.weights.size() > 0) out.weights.array() *= all.weights(selection.rows).array();
  return out;
}

}  // namespace srl::runtime::encode
