#include "runtime/run/final_policy.h"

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
    // One distance per state: the start (row 0), every step, and the final state (row T).
    Eigen::VectorXd distance(r.steps() + 1);
    for (int t = 0; t <= r.steps(); ++t) {
      distance[t] = kDegrees * env.GoalDistance(r.states.row(t).transpose());
    }
    record.start_deg = distance[0];
    record.final_deg = distance[r.steps()];
    record.min_deg = distance.minCoeff();
    record.reward_per_step = r.rewards.mean();
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace srl::runtime
