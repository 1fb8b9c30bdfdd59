// Minibatch training of a network model with Adam and early stopping on a held-out split.
#pragma once

#include <string>

#include "runtime/core/random.h"
#include "runtime/encode/encoder.h"
#include "runtime/encode/nn_adam.h"
#include "runtime/encode/nn_model.h"

namespace srl::runtime::encode {

/// Trains `params` in place (warm start) and returns the summary; the kept weights are those of
/// the epoch with the lowest held-out loss. `corruption` is used only by models that corrupt
/// their input. Randomness, in order: split, then per epoch the minibatch order and per
/// minibatch its corruption mask or noise.
/// @throws NumericalError(stage, ...) naming the epoch when the loss or weights are not finite.
template <typename S>
TrainSummary TrainNetwork(const NetworkModel<S>& model, const TransitionData& data,
                          const TrainOptions& options, double corruption, const std::string& stage,
                          Rng& rng, Vec<S>& params);

/// A permutation of 0..n-1 by Fisher-Yates on `rng`.
std::vector<Eigen::Index> RandomPermutation(Eigen::Index n, Rng& rng);

/// Normalised copy of `weights` (mean 1); empty -> n ones. @throws std::invalid_argument.
Eigen::VectorXd NormalisedWeights(const Eigen::VectorXd& weights, Eigen::Index n);

}  // namespace srl::runtime::encode
