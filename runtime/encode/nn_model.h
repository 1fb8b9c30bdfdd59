// The contract between a network (DAE, VAE, with or without latent dynamics) and the trainer:
// a loss that is a deterministic function of the parameters once a batch's noise is drawn.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "runtime/encode/nn_dense.h"

namespace srl::runtime::encode {

/// One minibatch, one sample per row, with its randomness drawn in advance.
template <typename S>
struct Batch {
  Mat<S> input;    // x_t
  Mat<S> actions;  // a_t; only read by networks with latent dynamics
  Mat<S> target;   // x_t, or x_{t+1} with latent dynamics
  Vec<S> weights;  // per-sample loss weights
  Mat<S> mask;     // corruption: input entries multiplied by this (0 or 1); empty = none
  Mat<S> noise;    // reparameterisation noise eps ~ N(0, I), rows x latent; empty = z = mean
};

/// The buffers of one forward and backward pass (activations, gradients by them), kept from
/// one call of Loss to the next so that a training loop allocates them once per batch size.
class NetworkWorkspace {
 public:
  virtual ~NetworkWorkspace() = default;
};

/// Told by Loss when a block of the gradient is final and the pass reads that block's parameters
/// no more: an optimiser may then update them in place while both are still in cache.
class GradientSink {
 public:
  virtual ~GradientSink() = default;
  virtual void BlockReady(Eigen::Index offset, Eigen::Index count) = 0;
};

/// Hands a dense layer's block (weights, then its bias) or a free block to `sink`, if any.
inline void BlockReady(GradientSink* sink, const DenseBlock& block) {
  if (sink != nullptr) {
    sink->BlockReady(block.weight_offset,
                     static_cast<Eigen::Index>(block.in) * block.out + block.out);
  }
}
inline void BlockReady(GradientSink* sink, Eigen::Index offset, Eigen::Index count) {
  if (sink != nullptr) sink->BlockReady(offset, count);
}

/// A network with its parameters held outside it, in one flat vector.
template <typename S>
class NetworkModel {
 public:
  virtual ~NetworkModel() = default;
  virtual const ParameterLayout& layout() const = 0;
  virtual int input_size() const = 0;
  virtual int latent_size() const = 0;
  virtual int action_size() const = 0;  // 0 without latent dynamics
  virtual bool corrupts_input() const = 0;
  virtual bool samples_latent() const = 0;
  /// Random weights to start from (biases set to the network's neutral values).
  virtual Vec<S> InitialParameters(Rng& rng) const = 0;
  /// Empty buffers for Loss; they grow to the first batch's size and are reused after.
  virtual std::unique_ptr<NetworkWorkspace> MakeWorkspace() const = 0;
  /// (1 / rows) sum_i w_i loss_i. Adds d loss / d params to *gradient when it is not null, and
  /// then tells `sink` (if not null) of each block as it is finished, every parameter once.
  /// `workspace` comes from this model's MakeWorkspace (@throws std::invalid_argument if not).
  virtual double Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
                      NetworkWorkspace& workspace, GradientSink* sink) const = 0;
  double Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
              NetworkWorkspace& workspace) const {
    return Loss(params, batch, gradient, workspace, nullptr);
  }
  /// The same with buffers of its own.
  double Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient) const {
    const std::unique_ptr<NetworkWorkspace> workspace = MakeWorkspace();
    return Loss(params, batch, gradient, *workspace, nullptr);
  }
  /// The encoder's mean code of each input row.
  virtual Mat<S> Encode(const Vec<S>& params, const Mat<S>& input) const = 0;
  /// The decoder's mean output for the mean code (through the dynamics layer if any).
  virtual Mat<S> Decode(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions) const = 0;
};

}  // namespace srl::runtime::encode
