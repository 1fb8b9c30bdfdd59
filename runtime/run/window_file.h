// The learner's data window as a file: what one NP-REPS update learned from, written with
// `srl run --save-windows` (window-<iteration>.csv in the run's folder) so that an update can
// be replayed, inspected or timed outside the run (bench/learn: the converged-window dual).
#pragma once

#include <optional>
#include <string>

#include "runtime/learn/npreps.h"

namespace srl::runtime {

/// Header `rollout,x1..xd,next_x1..next_xd,action1..actionk,sampled_action1..sampled_actionk,
/// reward`, then one row per transition, numbers by FormatDouble (read back bit-exactly).
/// gamma and the feature layout are the run's configuration, not written.
std::string WindowCsv(const learn::SampleBatch& batch);

/// The batch of a WindowCsv text (x, x_next, actions, sampled_actions, rewards, rollout_id;
/// gamma and layout left at their defaults); nullopt with `error` set ("line 3: 7 cells, the
/// header has 8") for anything else.
std::optional<learn::SampleBatch> ParseWindowCsv(const std::string& text, std::string* error);

}  // namespace srl::runtime
