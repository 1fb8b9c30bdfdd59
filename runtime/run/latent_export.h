// What a run with a learned encoder leaves for a person to look at: the latent codes of its
// last data window beside the true states (latent.csv and its scatter, as in Fig. 5 and 6) and a
// few observations next to their reconstructions (reconstructions.png).
#pragma once

#include <string>
#include <vector>

#include "runtime/run/feature_stage.h"
#include "runtime/run/rollout.h"
#include "runtime/run/run_setup.h"

namespace srl::runtime {

/// The world's state columns written beside the latent codes: its first two (the pendulum's
/// theta and thetadot, the platform's roll alpha and pitch beta).
inline constexpr int kLatentStateColumns = 2;
/// Observations shown in reconstructions.png, spread evenly over the window.
inline constexpr int kReconstructionCount = 10;

/// Writes `folder`/latent.csv, its scatter latent.svg and latent.png (the first three latent
/// dimensions, one panel per state column) and `folder`/reconstructions.png for the
/// observations of
/// `rollouts` (every step's observation before the step). No-op without an encoder; no
/// picture when the observation is not an image the sensor can lay out.
/// @throws std::runtime_error when a file cannot be written.
void WriteLatentOutputs(const RunSetup& setup, const FeatureStage& features,
                        const std::vector<const Rollout*>& rollouts, const std::string& folder);

}  // namespace srl::runtime
