#include "runtime/encode/nn_adam.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace srl::runtime::encode {

template <typename S>
Adam<S>::Adam(Eigen::Index parameter_count, const AdamOptions& options)
    : options_(options),
      first_(Vec<S>::Zero(parameter_count)),
      second_(Vec<S>::Zero(parameter_count)) {}

template <typename S>
void Adam<S>::PrepareStep() {
  // Bias corrections folded into the step size and epsilon (Kingma & Ba, end of section 2).
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  step_ = static_cast<S>(options_.learning_rate * std::sqrt(correction2) / correction1);
  epsilon_ = static_cast<S>(options_.epsilon * std::sqrt(correction2));
  probe_ = 0;
  updated_ = 0;
}

template <typename S>
void Adam<S>::UpdateRange(Eigen::Index offset, Eigen::Index count, const Vec<S>& gradient,
                          Vec<S>& params) {
  const S beta1 = static_cast<S>(options_.beta1);
  const S beta2 = static_cast<S>(options_.beta2);
  // In blocks that stay in L1 (4 arrays of kBlock): one pass over memory instead of three.
  constexpr Eigen::Index kBlock = 1024;
  const Eigen::Index end = offset + count;
  for (Eigen::Index start = offset; start < end; start += kBlock) {
    const Eigen::Index len = std::min(kBlock, end - start);
    auto g = gradient.segment(start, len).array();
    auto m = first_.segment(start, len).array();
    auto v = second_.segment(start, len).array();
    // g * 0 is 0 for every finite g and NaN otherwise: a vectorised finiteness check.
    probe_ += (g * S(0)).sum();
    m = beta1 * m + (S(1) - beta1) * g;
    v = beta2 * v + (S(1) - beta2) * g.square();
    params.segment(start, len).array() -= step_ * m / (v.sqrt() + epsilon_);
  }
  updated_ += count;
}

template <typename S>
bool Adam<S>::Step(const Vec<S>& gradient, Vec<S>& params) {
  ++steps_;
  PrepareStep();
  UpdateRange(0, params.size(), gradient, params);
  return probe_ == S(0);
}

template <typename S>
void Adam<S>::Begin() {
  ++steps_;
  PrepareStep();
}

template <typename S>
void Adam<S>::Update(Eigen::Index offset, Eigen::Index count, Vec<S>& gradient, Vec<S>& params) {
  if (offset < 0 || count < 0 || offset + count > params.size()) {
    throw std::logic_error("Adam: block outside the parameter vector");
  }
  UpdateRange(offset, count, gradient, params);
  gradient.segment(offset, count).setZero();
}

template <typename S>
bool Adam<S>::End() {
  if (updated_ != first_.size()) {
    throw std::logic_error("Adam: a step updated " + std::to_string(updated_) + " of " +
                           std::to_string(first_.size()) + " parameters");
  }
  return probe_ == S(0);
}

template class Adam<float>;
template class Adam<double>;

}  // namespace srl::runtime::encode
