#include "runtime/run/final_policy.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

namespace srl::runtime {

std::vector<GoalRolloutRecord> GoalRecordsOf(const Environment& env,
                                             const std::vector<Rollout>& rollouts) {
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  std::vector<GoalRolloutRecord> records;
  records.reserve(rollouts.size());
  for (const Rollout& r : rollouts) {
    if (r.steps() == 0) {
      throw std::invalid_argument("final policy: roll-out " + std::to_string(r.index) +
                                  " has no steps");
    }
    GoalRolloutRecord record;
    record.rollout = static_cast<int>(r.index);
    record.steps = r.steps();
    record.end = std::string(ToString(r.end_reason));
    record.start_deg = kDegrees * env.GoalDistance(r.states.row(0).transpose());
    record.final_deg = kDegrees * env.GoalDistance(r.states.row(r.steps()).transpose());
    record.min_deg = record.start_deg;
    for (int t = 1; t <= r.steps(); ++t) {
      record.min_deg = std::min(record.min_deg, kDegrees * env.GoalDistance(r.states.row(t).transpose()));
    }
    record.reward_per_step = r.rewards.mean();
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace srl::runtime
