// final_policy.csv: how close each evaluation roll-out of a run's final mean policy came to
// the task's goal (the pendulum upright, the tactile pole at the centre). Written once at the
// end of a run, read back by goal tables (docs/batch.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace srl::runtime {

/// One roll-out. Distances are the world's goal distance in degrees
/// (Environment::GoalDistance).
struct GoalRolloutRecord {
  int rollout = 0;
  int steps = 0;
  std::string end;  // "reset" or "step_limit"
  double start_deg = 0;
  double final_deg = 0;  // after the last step
  double min_deg = 0;    // over the start and every step
  double reward_per_step = 0;
};

/// Header `rollout,steps,end,start_deg,final_deg,min_deg,reward_per_step`, then one row per
/// record, numbers by FormatDouble (read back bit-exactly).
/// @throws std::invalid_argument for an `end` that is empty or holds ',' or a newline.
std::string GoalCsv(const std::vector<GoalRolloutRecord>& records);
/// Parses GoalCsv output; nullopt with *error ("line K: ...") on a wrong header, a wrong
/// number of cells or a cell that is not a number.
std::optional<std::vector<GoalRolloutRecord>> ParseGoalCsv(const std::string& text,
                                                           std::string* error);

}  // namespace srl::runtime
