// The final-policy record of a run (final_policy.csv): the goal distances of the final
// mean policy's evaluation roll-outs, for goal tables (docs/batch.md).
#pragma once

#include <vector>

#include "runtime/core/component.h"
#include "runtime/report/goal_record.h"
#include "runtime/run/rollout.h"

namespace srl::runtime {

/// One record per roll-out, distances from env.GoalDistance in degrees.
/// @throws std::invalid_argument for a roll-out without steps.
std::vector<GoalRolloutRecord> GoalRecordsOf(const Environment& env,
                                             const std::vector<Rollout>& rollouts);

}  // namespace srl::runtime
