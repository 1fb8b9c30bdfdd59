// Adam (Kingma & Ba 2015) on a flat parameter vector.
#pragma once

#include <Eigen/Core>

#include "runtime/encode/nn_dense.h"

namespace srl::runtime::encode {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

/// Keeps the first and second moment estimates; one step per minibatch, either whole (Step) or
/// block by block while the backward pass runs (Begin, Update for every parameter once, End).
/// The two agree to rounding (a block's ragged ends take Eigen's scalar path); each is
/// reproducible bit for bit.
template <typename S>
class Adam {
 public:
  Adam(Eigen::Index parameter_count, const AdamOptions& options);
  /// params -= lr * m_hat / (sqrt(v_hat) + eps), with bias-corrected moments. Returns false
  /// when `gradient` has an entry that is not finite (checked in the same pass).
  bool Step(const Vec<S>& gradient, Vec<S>& params);
  /// Starts a step taken in parts.
  void Begin();
  /// The step for params[offset, offset + count), which then zeroes that part of `gradient`
  /// (ready to accumulate the next minibatch's).
  void Update(Eigen::Index offset, Eigen::Index count, Vec<S>& gradient, Vec<S>& params);
  /// Ends it; returns false when a gradient entry was not finite.
  /// @throws std::logic_error unless the parts covered every parameter exactly once.
  bool End();
  long steps() const { return steps_; }

 private:
  // Sets step_ and epsilon_ for step number steps_.
  void PrepareStep();
  // The update of [offset, offset + count); accumulates the finiteness probe.
  void UpdateRange(Eigen::Index offset, Eigen::Index count, const Vec<S>& gradient, Vec<S>& params);

  AdamOptions options_;
  Vec<S> first_;
  Vec<S> second_;
  long steps_ = 0;
  S step_ = 0, epsilon_ = 0;
  S probe_ = 0;               // g * 0 summed: 0 while every g seen is finite
  Eigen::Index updated_ = 0;  // parameters updated in the current step
};

}  // namespace srl::runtime::encode
