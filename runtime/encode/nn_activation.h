// Element-wise transfer functions of the networks and their derivatives.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "runtime/encode/nn_dense.h"

namespace srl::runtime::encode {

/// ReLU max(0, a); sigmoid 1 / (1 + e^-a); square a^2 (the VAE's sigma head); identity a.
enum class Activation { kIdentity, kRelu, kSigmoid, kSquare };

inline std::string_view ToString(Activation activation) {
  switch (activation) {
    case Activation::kIdentity:
      return "identity";
    case Activation::kRelu:
      return "relu";
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kSquare:
      return "square";
  }
  return "?";
}

/// out = f(pre), element-wise; `out` is resized.
template <typename S>
void ApplyActivation(Activation activation, const Mat<S>& pre, Mat<S>& out) {
  switch (activation) {
    case Activation::kIdentity:
      out = pre;
      return;
    case Activation::kRelu:
      out = pre.cwiseMax(S(0));
      return;
    case Activation::kSigmoid:
      out = (S(1) + (-pre.array()).exp()).inverse().matrix();
      return;
    case Activation::kSquare:
      out = pre.array().square().matrix();
      return;
  }
}

/// Turns grad = dL/d out into dL/d pre in place, given pre and out = f(pre).
template <typename S>
void ActivationBackward(Activation activation, const Mat<S>& pre, const Mat<S>& out, Mat<S>& grad) {
  switch (activation) {
    case Activation::kIdentity:
      return;
    case Activation::kRelu:
      grad.array() *= (pre.array() > S(0)).template cast<S>();
      return;
    case Activation::kSigmoid:
      grad.array() *= out.array() * (S(1) - out.array());
      return;
    case Activation::kSquare:
      grad.array() *= S(2) * pre.array();
      return;
  }
}

}  // namespace srl::runtime::encode
