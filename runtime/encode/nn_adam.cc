#include "runtime/encode/nn_adam.h"

#include <algorithm>
#include <cmath>

namespace srl::runtime::encode {

template <typename S>
Adam<S>::Adam(Eigen::Index parameter_count, const AdamOptions& options)
    : options_(options),
      first_(Vec<S>::Zero(parameter_count)),
      second_(Vec<S>::Zero(parameter_count)) {}

template <typename S>
bool Adam<S>::Step(const Vec<S>& gradient, Vec<S>& params) {
  ++steps_;
  const S beta1 = static_cast<S>(options_.beta1);
  const S beta2 = static_cast<S>(options_.beta2);
  // Bias corrections folded into the step size and epsilon (Kingma & Ba, end of section 2).
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  const S step = static_cast<S>(options_.learning_rate * std::sqrt(correction2) / correction1);
  const S epsilon = static_cast<S>(options_.epsilon * std::sqrt(correction2));
  // In blocks that stay in L1 (4 arrays of kBlock): one pass over memory instead of three.
  constexpr Eigen::Index kBlock = 1024;
  const Eigen::Index n = params.size();
  // g * 0 is 0 for every finite g and NaN otherwise: a vectorised finiteness check.
  S probe = 0;
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index len = std::min(kBlock, n - start);
    auto g = gradient.segment(start, len).array();
    auto m = first_.segment(start, len).array();
    auto v = second_.segment(start, len).array();
    probe += (g * S(0)).sum();
    m = beta1 * m + (S(1) - beta1) * g;
    v = beta2 * v + (S(1) - beta2) * g.square();
    params.segment(start, len).array() -= step * m / (v.sqrt() + epsilon);
  }
  return probe == S(0);
}

template class Adam<float>;
template class Adam<double>;

}  // namespace srl::runtime::encode
