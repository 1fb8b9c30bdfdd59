// The learner's view of observations: the sensor's output itself, or an encoder's mean,
// refit on the schedule its block asks for (once, each iteration, all data with recency).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "runtime/encode/encoder.h"
#include "runtime/run/rollout.h"
#include "runtime/run/run_setup.h"
#include "runtime/run/run_state.h"

namespace srl::runtime {

class FeatureStage {
 public:
  /// Without an encoder in `setup`, features are the observations.
  explicit FeatureStage(const RunSetup& setup);

  /// Observations (one per row) -> features.
  Featurizer featurizer() const;
  Eigen::MatrixXd Features(const Eigen::MatrixXd& observations) const;

  /// Retrains before update `iteration` (1-based) if the schedule says so, on the data the
  /// schedule selects from `state`. Returns the training summary when it trained.
  /// @throws NumericalError from training (loss or weights not finite).
  std::optional<encode::TrainSummary> Refit(const RunState& state, int iteration);

  /// Weights to and from a file (for checkpoints); no-ops without a trained encoder.
  void Save(const std::string& path) const;
  void Load(const std::string& path);
  bool has_encoder() const { return encoder_ != nullptr; }
  /// The trained encoder, or nullptr (raw features, or not trained yet).
  const encode::Encoder* encoder() const { return encoder_.get(); }

 private:
  encode::TransitionData SharedExplorationData() const;

  const RunSetup& setup_;
  std::unique_ptr<encode::Encoder> encoder_;
};

/// Transitions of `rollouts` as encoder training data (x_t, a_t, x_{t+1}), with the
/// iteration that collected each.
encode::TransitionData TransitionsOf(const std::vector<const Rollout*>& rollouts);

}  // namespace srl::runtime
