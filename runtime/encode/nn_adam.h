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

/// Keeps the first and second moment estimates; one Step per minibatch.
template <typename S>
class Adam {
 public:
  Adam(Eigen::Index parameter_count, const AdamOptions& options);
  /// params -= lr * m_hat / (sqrt(v_hat) + eps), with bias-corrected moments. Returns false
  /// when `gradient` has an entry that is not finite (checked in the same pass).
  bool Step(const Vec<S>& gradient, Vec<S>& params);
  long steps() const { return steps_; }

 private:
  AdamOptions options_;
  Vec<S> first_;
  Vec<S> second_;
  long steps_ = 0;
};

}  // namespace srl::runtime::encode
