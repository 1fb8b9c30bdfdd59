// What a run has done so far: every roll-out collected (tagged with the iteration whose
// policy collected it) and the records of completed iterations. A checkpoint is this state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/report/iteration_record.h"
#include "runtime/run/rollout.h"

namespace srl::runtime {

struct StoredRollout {
  Rollout data;
  int iteration = 0;         // 0 = the initial exploration policy; k = the policy of update k
  uint64_t stream_seed = 0;  // RolloutStreams::For(stream_seed, data.index) collected it
};

struct RunState {
  int completed_iterations = -1;  // -1: nothing yet; 0: initial roll-outs evaluated
  std::vector<StoredRollout> rollouts;
  std::vector<IterationRecord> records;
  std::vector<StageTimes> times;
  std::string encoder_file;  // weights of the encoder after the last completed iteration
  // Optima of the last update's hyper-parameter searches (learn::SearchOptimum), where the
  // next update starts them with warm_start = on; empty before the first update.
  Eigen::VectorXd cv_theta;
  Eigen::VectorXd policy_theta;
};

/// Binary checkpoint of a run state, tagged with the run's configuration hash. Observations
/// are not stored: they are re-observed from the states with each roll-out's own sensor
/// stream, which gives exactly the values collected. The search optima are stored bit for bit,
/// so that a resumed run starts its next warm search exactly where the uninterrupted one does.
std::string SerializeRunState(const RunState& state, uint64_t config_hash);

/// Reads a checkpoint; false with *error set when it is corrupt, truncated, of another
/// format version or of another configuration. Format 2 (before the search optima and the
/// evaluation counts) reads with both empty and the counts 0. `sensor` re-creates the observations.
bool DeserializeRunState(const std::string& bytes, uint64_t config_hash, const Sensor& sensor,
                         RunState* state, std::string* error);

/// The observations of a roll-out's states, as its collection drew them.
Eigen::MatrixXd ReplayObservations(const Sensor& sensor, const Eigen::MatrixXd& states,
                                   uint64_t stream_seed, uint64_t index);

}  // namespace srl::runtime
